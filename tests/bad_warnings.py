"""Hostile-suite cases that must run and warn by name (outcome ``("warn", [words])``: exit 0, the words on
stderr): keys written in a model file that the model ignores, and runs the a-posteriori checks catch (a vehicle's
step, a truncated mode band). Merged into :data:`bad_inputs.CASES` (same case format)."""

from __future__ import annotations

import yaml
from small_models import CHECK, SIM, SMALL, small

INERT = "inert keys in a model file"
POSTERIORI = "a-posteriori checks"

#: two wheels 1 m apart on the small track, a short dip in the zone (tests/dynamics/test_accuracy_vehicle.py)
_BOGIE = {
    "track__n_bays": 14,
    "wheel__exit_bay": 12,
    "vehicle__wheels": [{"offset": 0.0}, {"offset": 1.0}],
    "vehicle__bogie__enabled": True,
    "irregularity": {"kind": "sinusoidal", "amplitude": 3e-4, "wavelength": 0.15, "start": 3.4},
}


def _written(**changes) -> str:
    """The small model as railtrack writes a model (its header, every key with its default filled in)."""
    from railtrack.io.modelfile import MODEL_HEADER
    from railtrack.model.typed import parse_model

    full = parse_model(yaml.safe_load(small(**changes))).to_dict()
    return MODEL_HEADER + "\n" + yaml.safe_dump(full, sort_keys=False)


WARNING_CASES = {
    # ---- keys written in a model file that its own options ignore: a warning naming each key and why
    "bogie key without a vehicle": (
        INERT,
        {"m.yaml": small(vehicle__bogie__primary_stiffness=2.0e6)},
        CHECK,
        ("warn", ["vehicle.bogie.primary_stiffness", "no vehicle", "RailtrackInertKeyWarning"]),
    ),
    "bogie key with the bogie off": (
        INERT,
        {"m.yaml": small(**{**_BOGIE, "vehicle__bogie__enabled": False, "vehicle__bogie__frame_mass": 3000.0})},
        CHECK,
        ("warn", ["vehicle.bogie.frame_mass", "vehicle.bogie.enabled is false"]),
    ),
    "pad width of point pads": (
        INERT,
        {"m.yaml": small(track__pad__model="point", track__pad__width=0.2)},
        CHECK,
        ("warn", ["track.pad.width", "point pad has no width"]),
    ),
    "contact stiffness with Hertz contact": (
        INERT,
        {"m.yaml": small(wheel__contact="hertz", wheel__contact_stiffness=1.0e9)},
        CHECK,
        ("warn", ["wheel.contact_stiffness", "only the linear contact"]),
    ),
    "Hertz constant with linear contact": (
        INERT,
        {"m.yaml": small(wheel__contact="linear", wheel__hertz_constant=8.0e10)},
        CHECK,
        ("warn", ["wheel.hertz_constant", "only the Hertz contact"]),
    ),
    "time step of the periodic solver": (
        INERT,
        {"m.yaml": small(solver__method="periodic", solver__time_step=1.0e-5)},
        CHECK,
        ("warn", ["solver.time_step", "no time stepping"]),
    ),
    "LSODA tolerance with the exponential integrator": (
        INERT,
        {"m.yaml": small(solver__rtol=1.0e-4)},
        CHECK,
        ("warn", ["solver.rtol", "only LSODA"]),
    ),
    "mode count of the direct solver": (
        INERT,
        {"m.yaml": small(solver__method="direct")},
        CHECK,
        ("warn", ["solver.n_modes", "only the modal method"]),
    ),
    "mode count under max_frequency": (
        INERT,
        {"m.yaml": small(solver__max_frequency=600.0)},
        CHECK,
        ("warn", ["solver.n_modes", "max_frequency is set"]),
    ),
    "periodic samples of the modal solver": (
        INERT,
        {"m.yaml": small(solver__periodic_samples=128)},
        CHECK,
        ("warn", ["solver.periodic_samples", "only the periodic method"]),
    ),
    "ramp length without the ramp": (
        INERT,
        {"m.yaml": small(solver__ramp_length=4.0)},
        CHECK,
        ("warn", ["solver.ramp_length", "only the load ramp"]),
    ),
    "sleeper elements of a rigid sleeper": (
        INERT,
        {"m.yaml": small(track__sleeper__model="rigid", track__sleeper__elements_per_segment=3)},
        CHECK,
        ("warn", ["track.sleeper.elements_per_segment", "rigid sleeper"]),
    ),
    "wavelength of a random irregularity": (
        INERT,
        {"m.yaml": small(irregularity={"kind": "random", "wavelength": 0.5})},
        CHECK,
        ("warn", ["irregularity.wavelength", "only kind sinusoidal"]),
    ),
    "two inert keys named in one warning": (
        INERT,
        {"m.yaml": small(track__pad__model="point", track__pad__width=0.2, solver__atol=1e-10)},
        CHECK,
        ("warn", ["track.pad.width", "solver.atol"]),
    ),
    "railtrack-written file, inert default": (
        INERT,
        {"m.yaml": _written(track__pad__model="point")},
        CHECK,
        ("ok", []),
    ),
    "railtrack-written file, inert key changed": (
        INERT,
        {"m.yaml": _written(track__pad__model="point", track__pad__width=0.3)},
        CHECK,
        ("warn", ["track.pad.width", "point pad"]),
    ),
    # ---- the a-posteriori checks after the run
    "bogie step too coarse": (
        POSTERIORI,
        {"m.yaml": small(**_BOGIE, solver__time_step=3.0e-4)},
        SIM,
        ("warn", ["step error", "solver.time_step"]),
    ),
    "bogie step too coarse, direct solver": (
        POSTERIORI,
        {"m.yaml": small(**_BOGIE, solver__time_step=3.0e-4, solver__method="direct")},
        SIM,
        ("warn", ["solver.time_step"]),
    ),
    "mode band too narrow": (
        POSTERIORI,
        {"m.yaml": small(solver__n_modes=15, solver__time_step=1.0e-4)},
        SIM,
        ("warn", ["mode band", "solver.n_modes (now 15 pairs; use 23)"]),
    ),
    "mode band too narrow, given as a frequency": (
        POSTERIORI,
        {"m.yaml": small(solver__max_frequency=200.0, solver__time_step=1.0e-4)},
        SIM,
        ("warn", ["mode band", "solver.max_frequency (now 200 Hz; use 300)"]),
    ),
}

assert SMALL["solver"]["start"] == "rest"  # the bogie cases start at rest on the short track
