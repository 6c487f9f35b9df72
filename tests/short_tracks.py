"""Short verification tracks shared by the dynamics tests (imported as ``short_tracks``)."""

from railtrack.model.typed import parse_model


def track_only(model: dict | None = None):
    """The parsed model of a track-only mapping; a short track (under 22 bays) gets a wheel path and an
    evaluated zone spanning it, so that the model validates (the exact-track tests use only ``track``)."""
    model = dict(model or {})
    n = (model.get("track") or {}).get("n_bays", 25)
    if "wheel" not in model and "evaluation" not in model and n < 22:
        model["wheel"] = {"entry_bay": 0.0, "exit_bay": float(n)}
        model["evaluation"] = {"first_sleeper": 1, "last_sleeper": n}
    return parse_model(model)


def with_settings(model: dict, settings: dict) -> dict:
    """``model`` with ``settings`` as ``section__key=value`` (``track__pad__stiffness=1e8``) set in place."""
    for key, value in settings.items():
        *parents, leaf = key.split("__")
        node = model
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return model


# Wide (1.5 m), stiff supports at 200 km/h: the sleeper-passing excitation throws the wheel
# off the rail five times per run (no irregularity needed).
LOSS_OF_CONTACT = dict(
    track__n_bays=10,
    wheel__entry_bay=2,
    wheel__exit_bay=8,
    evaluation__first_sleeper=4,
    evaluation__last_sleeper=7,
    wheel__speed=200 / 3.6,
    track__sleeper_spacing=1.5,
    track__pad__stiffness=1e9,
    track__ballast__stiffness_end=4e8,
    track__ballast__stiffness_centre=4e8,
    solver__n_modes=60,
)
