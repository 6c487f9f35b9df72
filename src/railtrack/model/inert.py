"""Inputs that cannot act: keys the model's own options ignore, study factors without a physical effect,
and excitations outside the wheel's path.

A value set on a key that the chosen options never read (a bogie key without a bogie, the pad width of point
pads, the contact stiffness of a Hertz contact) changes nothing: a study factor on it has an effect of exactly
0 and an override on it silently does nothing. :func:`inert_reason` says why a key is ignored by a parsed
model; :func:`check_overrides` refuses ``--set`` overrides on such keys, :func:`check_factor_keys` study
factors on them and on numerical settings (the time step, tolerances), and :func:`warn_inert_file_keys` warns
about such keys written in a model file (a warning: a model file may carry a spare key). An irregularity that never reaches the
wheel's path is refused by :func:`railtrack.dynamics.guards.check_excitation_reaches` (it needs the path).
"""

from __future__ import annotations

import warnings

from railtrack.errors import ModelError


class RailtrackInertKeyWarning(UserWarning):
    """A model file sets a key that the model's own options ignore."""


#: numerical settings: a study factor on one measures the discretisation error, not the track
NUMERICAL_KEYS = {
    "solver.time_step": "the integrators' time step",
    "solver.rtol": "LSODA's relative tolerance",
    "solver.atol": "LSODA's absolute tolerance",
    "solver.n_modes": "the number of kept mode pairs",
    "solver.max_frequency": "the top of the kept mode band",
    "evaluation.steady_tolerance": "the steadiness check's tolerance (a flag, not a response)",
    "evaluation.output_time_step": "the output thinning of the histories (the maxima use every step)",
}

_IRREGULARITY_KEYS = {
    "sinusoidal": ("amplitude", "wavelength", "n_wavelengths", "start"),
    "random": ("spectrum", "min_wavelength", "max_wavelength", "seed"),
    "profile": ("file",),
}


def inert_reason(model, key: str) -> str | None:
    """Why the parsed ``model`` ignores ``key`` (dotted), or None if the key can act."""
    t, w, s, v = model.track, model.wheel, model.solver, model.vehicle
    if key.startswith("vehicle.bogie.") and key != "vehicle.bogie.enabled":
        if v.wheels is None:
            return "there is no vehicle (vehicle.wheels is not set), so no bogie"
        if not v.bogie.enabled:
            return "vehicle.bogie.enabled is false"
    if key == "track.pad.width" and t.pad.model == "point":
        return "track.pad.model = point (a point pad has no width)"
    if key == "wheel.contact_stiffness" and w.contact != "linear":
        return f"wheel.contact = {w.contact} (only the linear contact reads it)"
    if key == "wheel.hertz_constant" and w.contact != "hertz":
        return f"wheel.contact = {w.contact} (only the Hertz contact reads it)"
    if key in ("solver.rtol", "solver.atol") and (s.method != "modal" or s.integrator != "lsoda"):
        return f"solver.method = {s.method}, solver.integrator = {s.integrator} (only LSODA reads it)"
    if (
        key in ("solver.n_modes", "solver.max_frequency", "solver.residual", "solver.integrator")
        and s.method != "modal"
    ):
        return f"solver.method = {s.method} (only the modal method reads it)"
    if key == "solver.n_modes" and s.max_frequency is not None:
        return "solver.max_frequency is set and overrides it"
    if key in ("solver.periodic_samples", "solver.periodic_bays") and s.method != "periodic":
        return f"solver.method = {s.method} (only the periodic method reads it)"
    if key in ("solver.time_step", "solver.start", "solver.ramp_length") and s.method == "periodic":
        return "solver.method = periodic (the steady state has no time stepping, start or load ramp)"
    if key == "solver.ramp_length" and s.start != "ramp":
        return f"solver.start = {s.start} (only the load ramp reads it)"
    if key in ("track.rail.elements_per_bay", "track.sleeper.elements_per_segment") and s.method == "periodic":
        return "solver.method = periodic (its rail and sleeper members are exact: no mesh)"
    if key == "track.sleeper.elements_per_segment" and t.sleeper.model != "beam":
        return f"track.sleeper.model = {t.sleeper.model} (a rigid sleeper has no elements)"
    if key.startswith("irregularity.") and key != "irregularity.kind":
        leaf = key.split(".", 1)[1]
        for kind, keys in _IRREGULARITY_KEYS.items():
            if leaf in keys and model.irregularity.kind != kind:
                return f"irregularity.kind = {model.irregularity.kind} (only kind {kind} reads it)"
    return None


def check_overrides(model, keys) -> None:
    """Refuse ``--set`` overrides (dotted keys) that the model's options ignore."""
    bad = [(k, r) for k in keys if (r := inert_reason(model, k))]
    if bad:
        raise ModelError(
            "; ".join(f"--set {k} has no effect: {r}" for k, r in bad)
            + ": change that option too, or drop the override"
        )


def check_factor_keys(model, factors: dict) -> None:
    """Refuse study factors on keys this model ignores or on numerical settings (their effect would be 0 or a
    discretisation error, not a property of the track). ``factors``: letter -> factor mapping with ``key``."""
    for letter, f in factors.items():
        key = f.get("key") if isinstance(f, dict) else None
        if key in NUMERICAL_KEYS:
            raise ModelError(
                f"factors.{letter}.key = {key!r} is {NUMERICAL_KEYS[key]}, a numerical setting: its effect would "
                "measure the discretisation error, not the track; set it in base_model and choose a physical key"
            )
        reason = inert_reason(model, key) if isinstance(key, str) else None
        if reason:
            raise ModelError(
                f"factors.{letter}.key = {key!r} has no effect in this study's models: {reason}; its effect would "
                "come out exactly 0; change that option in base_model or choose another key"
            )


def dotted_keys(data, prefix: str = "") -> dict:
    """``{dotted key: value}`` of the leaves of a nested mapping (lists are leaves)."""
    out = {}
    for k, v in data.items() if isinstance(data, dict) else ():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(dotted_keys(v, key + "."))
        else:
            out[key] = v
    return out


def warn_inert_file_keys(model, data: dict, where: str, only_changed: bool = False) -> list[str]:
    """Warn, naming each key and why, about keys set in a model file (``data``, as read) that ``model`` ignores.

    ``only_changed``: a file railtrack wrote holds every key with its value; warn only about those set away from
    their default there. Returns the keys warned about.
    """
    from railtrack.model.typed import parse_model

    keys = dotted_keys(data)
    if only_changed:
        defaults = dotted_keys(parse_model({}).to_dict())
        keys = {k: v for k, v in keys.items() if k not in defaults or defaults[k] != v}
    bad = [(k, r) for k in keys if (r := inert_reason(model, k))]
    if bad:
        warnings.warn(
            f"{where} sets keys that have no effect in this model: "
            + "; ".join(f"{k} ({r})" for k, r in bad)
            + ": change that option too, or delete the key",
            RailtrackInertKeyWarning,
            stacklevel=3,
        )
    return [k for k, _ in bad]
