"""Short verification tracks shared by the dynamics tests (imported as ``short_tracks``)."""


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
