"""The small track model and the small study config the hostile suite (tests/bad_inputs.py,
tests/bad_run_files.py) and a few other tests start from, and the command lines they run them with."""

from __future__ import annotations

import copy

import yaml

SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},  # a short track: no room for the default 16-bay load ramp
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}
STUDY = {
    "design": {"generators": ["C=AB"], "center_points": 0},
    "factors": {
        "A": {"name": "k_pad", "key": "track.pad.stiffness", "low": 1.0e8, "high": 3.0e8},
        "B": {"name": "c_pad", "key": "track.pad.damping", "low": 2.0e4, "high": 6.0e4},
        "C": {"name": "S", "key": "track.sleeper_spacing", "low": 0.42, "high": 0.58},
    },
    "speed_sweep": {"speeds_kmh": [50, 100], "points": ["centre"]},
}
#: an explicit R65-like rail without its second moment (the cases add it, misspelt or not)
RAIL = {"mass_per_length": 64.7, "area": 8.25e-3, "height": 0.18, "neutral_axis_to_foot": 0.081}
SIM = ["simulate", "{d}/m.yaml", "-o", "{d}/out.nc", "-q"]
CHECK = ["check", "{d}/m.yaml"]


def _changed(base: dict, changes: dict) -> str:
    """``base`` as YAML text with changes at keys whose parts are joined by ``__``."""
    m = copy.deepcopy(base)
    for key, value in changes.items():
        node = m
        parts = key.split("__")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return yaml.safe_dump(m, sort_keys=False)


def small(**changes) -> str:
    """The small model as YAML text with dotted-key changes."""
    return _changed(SMALL, changes)


def study(**changes) -> str:
    """The small study config as YAML text with changes."""
    return _changed(STUDY, changes)


def accuracy_run(base: dict, **solver):
    """``simulate`` of a copy of ``base`` with ``solver`` keys changed: (result, the accuracy warnings' texts)."""
    import warnings

    from railtrack.dynamics.guards import RailtrackAccuracyWarning
    from railtrack.dynamics.run import simulate

    m = copy.deepcopy(base)
    m["solver"] = {**m.get("solver", {}), **solver}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(m)
    return result, [str(w.message) for w in caught if issubclass(w.category, RailtrackAccuracyWarning)]
