"""The typed, immutable model: one frozen dataclass per section of the model specification.

:func:`parse_model` is the one place where a model mapping (a YAML model file, ``--set``
overrides applied) becomes a :class:`Model`: it validates the mapping once
(:func:`railtrack.model.parameters.validate_model`: every error names the key, the value and
what is allowed) and builds the typed sections from it. The physics reads typed fields
(``model.track.pad.stiffness``) and never validates again. :meth:`Model.to_dict` gives back
the complete plain mapping (defaults filled), exactly as :func:`validate_model` returns it:
the repr-stable form of Snakemake params and of the NetCDF ``railtrack_model`` attribute.

The field names are the keys of :data:`railtrack.model.parameters.MODEL_SPEC`, which holds
their unit, default, allowed range and meaning (tests check that both list the same keys).
Units are SI as listed there (``railtrack describe``).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, fields
from typing import Mapping

from railtrack.model.parameters import validate_model, vehicle_wheels
from railtrack.model.sections import RailSection, SleeperSegment, rail_from_spec


@dataclass(frozen=True)
class Rail:
    """``track.rail``: the rail beam. ``section`` is the resolved cross-section (catalogue
    rail, interpolation between two, or explicit properties)."""

    section: RailSection
    youngs_modulus: float
    shear_modulus: float
    shear_coefficient: float
    theory: str
    left_end: str
    right_end: str
    elements_per_bay: int


@dataclass(frozen=True)
class Pad:
    """``track.pad``: the rail pads (point spring-dampers or a distributed layer)."""

    stiffness: float
    damping: float
    model: str
    width: float


@dataclass(frozen=True)
class Sleeper:
    """``track.sleeper``: the half sleeper; ``segments`` as given (before scaling to ``mean_area``)."""

    model: str
    mean_area: float
    area_scaling: str
    segments: tuple[SleeperSegment, ...]
    rail_seat: float
    centre_portion: float
    youngs_modulus: float
    poisson_ratio: float
    density: float
    shear_coefficient: float
    elements_per_segment: int
    rigid_mass: float | None


@dataclass(frozen=True)
class Ballast:
    """``track.ballast``: the damped Winkler bed (or discrete supports of rigid sleepers)."""

    stiffness_centre: float
    stiffness_end: float
    damping: float
    follows_sleeper_width: bool
    end_sleeper_stiffness_factor: float
    rigid_stiffness: float | None
    rigid_damping: float | None


@dataclass(frozen=True)
class Track:
    """``track``: the half track."""

    n_bays: int
    sleeper_spacing: float
    rail: Rail
    pad: Pad
    sleeper: Sleeper
    ballast: Ballast

    @property
    def length(self) -> float:
        """Rail length n_bays * sleeper_spacing [m]."""
        return self.n_bays * self.sleeper_spacing


@dataclass(frozen=True)
class Wheel:
    """``wheel``: the (reference) wheel, its speed, contact law and path."""

    mass: float
    static_load: float
    speed: float
    contact: str
    contact_stiffness: float
    hertz_constant: float
    radius: float
    flat_length: float
    flat_start: float
    entry_bay: float
    exit_bay: float


@dataclass(frozen=True)
class VehicleWheel:
    """One wheel of ``vehicle.wheels``, keys not given there taken from the wheel section."""

    offset: float
    mass: float
    static_load: float
    radius: float
    flat_length: float
    flat_start: float


@dataclass(frozen=True)
class Bogie:
    """``vehicle.bogie``: one rigid frame (bounce and pitch) on primary springs and dampers."""

    enabled: bool
    frame_mass: float
    frame_pitch_inertia: float
    centre: float | None
    primary_stiffness: float
    primary_damping: float


@dataclass(frozen=True)
class Vehicle:
    """``vehicle``: several wheels in one run (``wheels`` None: the one wheel of the wheel section)."""

    wheels: tuple[VehicleWheel, ...] | None
    bogie: Bogie


@dataclass(frozen=True)
class Irregularity:
    """``irregularity``: the vertical rail-top irregularity."""

    kind: str
    amplitude: float
    wavelength: float
    n_wavelengths: int
    start: float
    spectrum: str
    min_wavelength: float
    max_wavelength: float
    seed: int
    file: str | None


@dataclass(frozen=True)
class Solver:
    """``solver``: method, modal basis and time stepping."""

    method: str
    n_modes: int
    max_frequency: float | None
    eigensolver: str
    residual: bool
    residual_interaction: bool
    integrator: str
    start: str
    ramp_length: float
    time_step: float
    rtol: float
    atol: float


@dataclass(frozen=True)
class Evaluation:
    """``evaluation``: the evaluated zone, the steadiness check and the stored histories."""

    first_sleeper: int
    last_sleeper: int
    steady_tolerance: float
    output_time_step: float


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
        from railtrack.model.parameters import set_value

        m = self.to_dict()
        for key, value in values.items():
            m = set_value(m, key, value)
        return parse_model(m)


#: the sections of a model (and of the track) and their classes
SECTION_CLASSES = {
    "track": Track,
    "wheel": Wheel,
    "vehicle": Vehicle,
    "irregularity": Irregularity,
    "solver": Solver,
    "evaluation": Evaluation,
    "rail": Rail,
    "pad": Pad,
    "sleeper": Sleeper,
    "ballast": Ballast,
    "bogie": Bogie,
}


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
