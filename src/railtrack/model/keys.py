"""The model keys, each declared once: a field of its section's dataclass with unit, default, range and meaning.

Every physical input and solver setting of one track model is a field of one frozen section
dataclass below (``track.rail`` is :class:`~railtrack.model.track_keys.Rail`, ...), declared with :func:`key`: its kind,
default, unit, meaning and bounds. :data:`MODEL_SPEC` (the nested mapping of those declarations,
in declaration order) is collected from the fields: :mod:`railtrack.model.parameters` validates
a model mapping against it, :mod:`railtrack.model.spec` generates ``railtrack describe``, the
JSON schema of a model and the docs table of the keys from it, and its units land in NetCDF
attributes. :mod:`railtrack.model.typed` builds the sections from a validated mapping.

Adding a key: one field here (and a cross-key rule in ``validate_model`` if it needs one), then
``python -m railtrack.model.spec --write`` (docs/extending.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from railtrack.model.declare import P, Param, key, section, spec_of
from railtrack.model.track_keys import _SEGMENT_KEYS, Ballast, Pad, Rail, Sleeper, Track

if TYPE_CHECKING:
    import numpy as np

__all__ = ["MODEL_SPEC", "Param", "P", "key", "section", "spec_of", "_SEGMENT_KEYS", "SECTION_CLASSES"]


@dataclass(frozen=True)
class Wheel:
    """``wheel``: the (reference) wheel, its speed, contact law and path."""

    mass: float = key(
        "number", 1925.0, "kg", "unsprung wheel mass M_a (half wheel-set)", minimum=0, exclusive_minimum=True
    )
    static_load: float = key(
        "number", 99.0e3, "N", "static wheel load F_0 (half the axle load)", minimum=0, exclusive_minimum=True
    )
    speed: float = key(
        "number",
        100.0 / 3.6,
        "m/s",
        "constant wheel speed v (at most 200 m/s, beyond any railway: the model has no wave radiation)",
        minimum=0,
        exclusive_minimum=True,
        maximum=200.0,
    )
    contact: str = key(
        "choice",
        "hertz",
        "",
        "wheel-rail contact: Hertz spring with loss of contact, linear spring, or the paper's rigid constraint (eqs 5-6)",
        choices=("rigid", "linear", "hertz"),
    )
    contact_stiffness: float = key(
        "number",
        1.2e9,
        "N/m",
        "linear contact spring stiffness (contact: linear)",
        minimum=0,
        exclusive_minimum=True,
    )
    hertz_constant: float = key(
        "number",
        9.0e10,
        "N/m^1.5",
        "Hertz constant C_H in F = C_H d^1.5 (contact: hertz)",
        minimum=0,
        exclusive_minimum=True,
    )
    radius: float = key(
        "number", 0.525, "m", "wheel rolling radius (2M62: 1050 mm new wheel)", minimum=0, exclusive_minimum=True
    )
    flat_length: float = key(
        "number", 0.0, "m", "length of a rounded wheel flat (0: round wheel); depth l^2/(16 R)", minimum=0
    )
    flat_start: float = key(
        "number",
        0.0,
        "m",
        "rolled distance from the entry position at which the flat first reaches the rail",
        minimum=0,
    )
    entry_bay: float = key(
        "number", 2.0, "bays", "wheel start position, in sleeper spacings from the left end", minimum=0
    )
    exit_bay: float = key(
        "number", 29.0, "bays", "wheel end position, in sleeper spacings from the left end", minimum=0
    )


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

    enabled: bool = key(
        "bool",
        False,
        "",
        "carry the wheels of vehicle.wheels on one rigid bogie frame (bounce and pitch) through primary springs "
        "and dampers; the static wheel loads then include the frame's and the body's static share",
    )
    frame_mass: float = key(
        "number",
        2750.0,
        "kg",
        "bogie frame mass per rail (half the frame); M62 estimate, docs/vehicle.md",
        minimum=0,
        exclusive_minimum=True,
    )
    frame_pitch_inertia: float = key(
        "number",
        8250.0,
        "kg m^2",
        "pitch moment of inertia of that half frame about its centre; M62 estimate, docs/vehicle.md",
        minimum=0,
        exclusive_minimum=True,
    )
    centre: float | None = key(
        "number",
        None,
        "m",
        "offset of the frame centre behind the vehicle's reference position; default: the mean wheel offset",
        nullable=True,
    )
    primary_stiffness: float = key(
        "number",
        1.2e6,
        "N/m",
        "primary spring stiffness per wheel (axle box); M62 estimate, docs/vehicle.md",
        minimum=0,
        exclusive_minimum=True,
    )
    primary_damping: float = key(
        "number",
        20.0e3,
        "N s/m",
        "primary damping per wheel (equivalent viscous); M62 estimate, docs/vehicle.md",
        minimum=0,
    )


@dataclass(frozen=True)
class Vehicle:
    """``vehicle``: several wheels in one run (``wheels`` None: the one wheel of the wheel section)."""

    wheels: tuple[VehicleWheel, ...] | None = key(
        "wheels",
        None,
        "",
        "several wheels on the rail in one run: a list of {offset [m] behind the reference position that follows "
        "wheel.entry_bay..wheel.exit_bay, and optionally mass [kg], static_load [N], radius [m], flat_length [m], "
        "flat_start [m]} (missing keys: the wheel section's); speed, contact law and contact constants are the wheel "
        "section's; empty: the one wheel of the wheel section",
        nullable=True,
    )
    bogie: Bogie = section(Bogie)


@dataclass(frozen=True)
class Irregularity:
    """``irregularity``: the vertical rail-top irregularity."""

    kind: str = key(
        "choice",
        "none",
        "",
        "vertical rail-top irregularity: none, a (1 - cos) dip or corrugation (solver.method periodic: its wavelength must "
        "divide the sleeper spacing and it must cover the wheel's path), a random profile from a spectrum, or a measured "
        "profile file",
        choices=("none", "sinusoidal", "random", "profile"),
    )
    amplitude: float = key("number", 0.0, "m", "depth of the (1 - cos) dip (kind: sinusoidal)", minimum=0)
    wavelength: float = key(
        "number", 1.0, "m", "wavelength of the dip (kind: sinusoidal)", minimum=0, exclusive_minimum=True
    )
    n_wavelengths: int = key("integer", 1, "1", "number of whole wavelengths of the dip (kind: sinusoidal)", minimum=1)
    start: float = key("number", 5.0, "m", "rail position where the dip begins (kind: sinusoidal)", minimum=0)
    spectrum: str = key(
        "choice",
        "german_low",
        "",
        "one-sided vertical profile spectrum (kind: random)",
        choices=("german_low", "german_high"),
    )
    min_wavelength: float = key(
        "number", 0.1, "m", "shortest wavelength of the random profile", minimum=0, exclusive_minimum=True
    )
    max_wavelength: float = key(
        "number", 10.0, "m", "longest wavelength of the random profile", minimum=0, exclusive_minimum=True
    )
    seed: int = key("integer", 1, "1", "random seed of the random profile (same seed, same profile)", minimum=0)
    file: str | None = key(
        "path",
        None,
        "",
        "CSV profile x [m], dip [m] downwards positive (kind: profile); relative to the model file",
        nullable=True,
    )
    #: the profile read from ``file`` when the model is parsed: (n, 2) rows x [m], dip [m]; None without a file
    samples: np.ndarray | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class Solver:
    """``solver``: method, modal basis and time stepping."""

    method: str = key(
        "choice",
        "modal",
        "",
        "complex modal superposition (paper), direct Newmark integration of the full FE model, or periodic: the "
        "steady state on the infinite periodic track (Floquet-Bloch, exact members, no modes, mesh or run-in; "
        "docs/periodic.md)",
        choices=("modal", "direct", "periodic"),
    )
    n_modes: int = key("integer", 80, "1", "number of complex mode pairs kept (modal method)", minimum=1)
    max_frequency: float | None = key(
        "number",
        None,
        "Hz",
        "keep instead every mode up to this undamped frequency (overrides n_modes)",
        minimum=0,
        exclusive_minimum=True,
        nullable=True,
    )
    eigensolver: str = key(
        "choice",
        "krylov_schur",
        "",
        "how the complex modes are found (modal method): krylov_schur (shift-invert Arnoldi on the first-order pencil, restarted by Krylov-Schur with locking: exact to round-off, the modes' backward error at most 1e-10, else ARPACK with a warning), arpack (the same Arnoldi with ARPACK's implicit restarts: 1.0-2.4x slower on the shipped model files, faster only on a few-bay track) or reduced (Rayleigh-Ritz on undamped modes plus their damping correction, meant for a band solver.max_frequency on long tracks: on the default track at 200 Hz and 100 bays the modal analysis is 1.9x faster than krylov_schur (3.3x than arpack), the solver 1.6x; an approximation whose backward error, at most 1e-5, is reported as info_modal_backward_error; heavier damping or a higher band needs more undamped modes, and where 1.3 x the undamped count does not meet the tolerance krylov_schur is used, with a warning, at more than its own cost)",
        choices=("krylov_schur", "arpack", "reduced"),
    )
    residual: bool = key("bool", True, "", "add the static residual flexibility of the truncated modes (modal method)")
    residual_interaction: bool = key(
        "bool",
        True,
        "",
        "with solver.residual: use the residual flexibility in the wheel-rail interaction too; false is the paper's "
        "hybrid (interaction from the kept modes only, residual terms in the stresses only: x_a/x_stat below 1)",
    )
    integrator: str = key(
        "choice",
        "exponential",
        "",
        "modal time stepping: exact exponential propagation of the modes (fast) or LSODA variable-step Adams/BDF (the paper's)",
        choices=("exponential", "lsoda"),
    )
    start: str = key(
        "choice",
        "ramp",
        "",
        "start of the run: ramp (unloaded track at rest, the wheel load rising smoothly over ramp_length: the steady moving-load response builds up with almost no free vibration), moving (quasi-steady: modes and wheel as under F0 already moving at v along the static deflection line) or rest (static deflection under F0, wheel at rest: the paper's, with a start-up transient)",
        choices=("ramp", "moving", "rest"),
    )
    ramp_length: float = key(
        "number",
        16.0,
        "bays",
        "distance over which the wheel load rises from 0 to F0 (solver.start: ramp), in sleeper spacings",
        minimum=0,
        exclusive_minimum=True,
    )
    time_step: float = key(
        "number",
        5.0e-5,
        "s",
        "time step of the exponential and direct integrators",
        minimum=0,
        exclusive_minimum=True,
    )
    rtol: float = key(
        "number",
        1.0e-6,
        "1",
        "relative tolerance of LSODA (at most 1e-3: looser tolerances give stresses off by orders of magnitude)",
        minimum=0,
        exclusive_minimum=True,
        maximum=1.0e-3,
    )
    atol: float = key(
        "number", 1.0e-12, "m", "absolute tolerance of LSODA on displacements", minimum=0, exclusive_minimum=True
    )
    periodic_samples: int = key(
        "integer",
        64,
        "1",
        "samples of the wheel per sleeper-passing period, even (periodic method): the band resolved is "
        "periodic_samples v / (2 S); sigma_A, sigma_C and the force are within 0.1 % of 256 at 64; sigma_B converges "
        "slowly (up to 2 % low at 64, up to 0.9 % between 256 and 512 over the default design, docs/periodic.md); "
        "a corrugation needs 10 per wavelength",
        minimum=16,
        maximum=1024,
    )
    periodic_bays: int = key(
        "integer",
        32,
        "1",
        "Bloch phases over the Brillouin zone (periodic method): the bays of the equivalent ring of track, at least; "
        "doubled (up to 3 times) until the ring residue is within 3e-3, and lengthened by the vehicle's length in "
        "bays with vehicle.wheels (docs/periodic.md)",
        minimum=8,
        maximum=1024,
    )


@dataclass(frozen=True)
class Evaluation:
    """``evaluation``: the evaluated zone, the steadiness check and the stored histories."""

    first_sleeper: int = key(
        "integer", 20, "1", "first sleeper (1-based, counted from the left end) of the evaluated zone", minimum=1
    )
    last_sleeper: int = key(
        "integer",
        27,
        "1",
        "last sleeper of the evaluated zone; the bays between first_sleeper and last_sleeper are evaluated for the rail",
        minimum=1,
    )
    steady_tolerance: float = key(
        "number",
        1.0e-3,
        "1",
        "a run is flagged when the maxima of the zone's first and second half, or of an edge section and the interior, differ by more than this fraction of the zone maximum (start-up transient or end effect)",
        minimum=0,
        exclusive_minimum=True,
    )
    output_time_step: float = key(
        "number",
        2.0e-4,
        "s",
        "time spacing of the stored histories (maxima use every step)",
        minimum=0,
        exclusive_minimum=True,
    )


#: the top-level sections of a model file, in order
MODEL_SECTIONS = {
    "track": Track,
    "wheel": Wheel,
    "vehicle": Vehicle,
    "irregularity": Irregularity,
    "solver": Solver,
    "evaluation": Evaluation,
}
#: every section of a model (the top-level ones, the track's and the vehicle's) by name
SECTION_CLASSES = {**MODEL_SECTIONS, "rail": Rail, "pad": Pad, "sleeper": Sleeper, "ballast": Ballast, "bogie": Bogie}
#: every key of a model: section -> (subsection ->) key -> :class:`Param`, collected from the dataclasses
MODEL_SPEC: dict = {name: spec_of(cls) for name, cls in MODEL_SECTIONS.items()}
