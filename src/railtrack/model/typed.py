"""The typed, immutable model: one frozen dataclass per section of the model specification.

:func:`parse_model` is the one place where a model mapping (a YAML model file, ``--set``
overrides applied) becomes a :class:`Model`: it validates the mapping once
(:func:`railtrack.model.parameters.validate_model`: every error names the key, the value and
what is allowed) and builds the typed sections from it. The physics reads typed fields
(``model.track.pad.stiffness``) and never validates again. :meth:`Model.to_dict` gives back
the complete plain mapping (defaults filled), exactly as :func:`validate_model` returns it:
the repr-stable form of Snakemake params and of the NetCDF ``railtrack_model`` attribute.

The section dataclasses, each key declared once with its unit, default, range and meaning,
are in :mod:`railtrack.model.keys`. Units are SI as listed there (``railtrack describe``).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, fields
from typing import Mapping

from railtrack.model.files import load_profile
from railtrack.model.keys import (
    SECTION_CLASSES,
    Ballast,
    Bogie,
    Evaluation,
    Irregularity,
    Pad,
    Rail,
    Sleeper,
    Solver,
    Track,
    Vehicle,
    VehicleWheel,
    Wheel,
)
from railtrack.model.parameters import set_value, validate_model, vehicle_wheels
from railtrack.model.sections import SleeperSegment, rail_from_spec

__all__ = [
    "Ballast",
    "Bogie",
    "Evaluation",
    "Irregularity",
    "Model",
    "Pad",
    "Rail",
    "Sleeper",
    "Solver",
    "Track",
    "Vehicle",
    "VehicleWheel",
    "Wheel",
    "model_from_validated",
    "parse_model",
]


@dataclass(frozen=True)
class Model:
    """One validated track model (immutable). Build it with :func:`parse_model`."""

    track: Track
    wheel: Wheel
    vehicle: Vehicle
    irregularity: Irregularity
    solver: Solver
    evaluation: Evaluation
    #: the complete plain mapping it was parsed from (defaults filled); see :meth:`to_dict`
    _mapping: dict = field(repr=False, compare=False)

    def to_dict(self) -> dict:
        """The complete plain model mapping (a fresh copy), as :func:`validate_model` returns it."""
        return copy.deepcopy(self._mapping)

    @property
    def wheels(self) -> tuple[VehicleWheel, ...]:
        """Every wheel of the run: ``vehicle.wheels``, or the one wheel of the wheel section at offset 0."""
        return self.vehicle.wheels or (_vehicle_wheel(vehicle_wheels(self._mapping)[0]),)

    def with_values(self, values: Mapping[str, object]) -> "Model":
        """A new model with the dotted keys set (``{"wheel.speed": 20.0}``), parsed and validated."""
        m = self.to_dict()
        for key, value in values.items():
            m = set_value(m, key, value)
        return parse_model(m)


def _vehicle_wheel(item: dict) -> VehicleWheel:
    return VehicleWheel(**{f.name: item[f.name] for f in fields(VehicleWheel)})


def _section(cls, data: dict):
    """A section's dataclass from its validated mapping (nested sections recursively)."""
    values = {}
    for f in fields(cls):
        value = data[f.name]
        if f.name in SECTION_CLASSES and isinstance(value, dict):
            value = _section(SECTION_CLASSES[f.name], value)
        values[f.name] = value
    return cls(**values)


def model_from_validated(m: dict) -> Model:
    """The :class:`Model` of a mapping already returned by :func:`validate_model` (not checked again)."""
    track = m["track"]
    resolved = copy.deepcopy(m)
    t = resolved["track"]
    t["rail"]["section"] = rail_from_spec(track["rail"]["section"])
    t["sleeper"]["segments"] = tuple(SleeperSegment.from_spec(s) for s in track["sleeper"]["segments"])
    v = resolved["vehicle"]
    v["wheels"] = None if v["wheels"] is None else tuple(_vehicle_wheel(w) for w in vehicle_wheels(m))
    irr = resolved["irregularity"]
    irr["samples"] = load_profile(irr["file"]) if irr["kind"] == "profile" else None
    return Model(
        **{name: _section(SECTION_CLASSES[name], resolved[name]) for name in resolved}, _mapping=copy.deepcopy(m)
    )


def parse_model(data) -> Model:
    """Validate a model mapping once (defaults filled, errors naming the key, the value and what is
    allowed: :class:`railtrack.errors.ModelError`) and return the typed :class:`Model`.
    A :class:`Model` is returned as it is."""
    if isinstance(data, Model):
        return data
    return model_from_validated(validate_model(data))
