"""The model keys: every physical input and solver setting of one track model, with unit, default and range.

:data:`MODEL_SPEC` is the single source of the keys (unit, default, allowed range, meaning):
:mod:`railtrack.model.parameters` validates a model mapping against it, :mod:`railtrack.model.spec`
generates ``railtrack describe``, the JSON schema of a model and the docs table of the keys
from it, and its units land in NetCDF attributes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from railtrack.model.sections import DEFAULT_SLEEPER_SEGMENTS


@dataclass(frozen=True)
class Param:
    """One leaf of the model specification.

    ``kind`` is ``"number"``, ``"integer"``, ``"choice"``, ``"bool"``, ``"rail"``
    (name or mapping) or ``"segments"`` (list of sleeper segments).
    """

    kind: str
    default: Any
    unit: str
    doc: str
    minimum: float | None = None
    exclusive_minimum: bool = False
    maximum: float | None = None
    choices: tuple = ()
    nullable: bool = False


P = Param
#: the Sh1 sleeper's trapezoidal sections (railtrack.model.sections.DEFAULT_SLEEPER_SEGMENTS) as key mappings
_SEGMENTS_DEFAULT = [asdict(seg) for seg in DEFAULT_SLEEPER_SEGMENTS]
_SEGMENT_KEYS = ({"length", "width", "height"}, {"length", "top_width", "bottom_width", "height"})

MODEL_SPEC: dict = {
    "track": {
        "n_bays": P("integer", 36, "1", "number of sleeper bays (and sleepers) in the half-track model", minimum=2),
        "sleeper_spacing": P("number", 0.50, "m", "sleeper distance S (factor B)", minimum=0, exclusive_minimum=True),
        "rail": {
            "section": P(
                "rail",
                "R65",
                "",
                "catalogue rail (R65, R75, UIC60), {between: [R65, R75], fraction: f}, or explicit properties (factor C)",
            ),
            "youngs_modulus": P(
                "number", 2.1e11, "Pa", "Young's modulus of rail steel", minimum=0, exclusive_minimum=True
            ),
            "shear_modulus": P(
                "number", 8.1e10, "Pa", "shear modulus of rail steel", minimum=0, exclusive_minimum=True
            ),
            "shear_coefficient": P(
                "number",
                0.4,
                "1",
                "Timoshenko shear coefficient kappa of the rail section",
                minimum=0,
                exclusive_minimum=True,
                maximum=1,
            ),
            "theory": P("choice", "timoshenko", "", "rail beam theory", choices=("timoshenko", "euler-bernoulli")),
            "left_end": P(
                "choice", "clamped", "", "rail condition at x = 0 (paper: fixed)", choices=("clamped", "pinned", "free")
            ),
            "right_end": P(
                "choice",
                "free",
                "",
                "rail condition at x = n_bays*S (paper: free over the last sleeper)",
                choices=("clamped", "pinned", "free"),
            ),
            "elements_per_bay": P(
                "integer",
                4,
                "1",
                "rail elements per sleeper bay (even, so a node lies midway between sleepers)",
                minimum=2,
            ),
        },
        "pad": {
            "stiffness": P(
                "number", 2.0e8, "N/m", "rail pad stiffness k_pad (factor D)", minimum=0, exclusive_minimum=True
            ),
            "damping": P("number", 4.0e4, "N s/m", "rail pad viscous damping c_pad (factor E)", minimum=0),
            "model": P(
                "choice",
                "point",
                "",
                "pad as a discrete spring-damper at the sleeper position (paper), or spread uniformly over track.pad.width along the rail (Winkler layer between the rail and the rail seat; same total stiffness and damping)",
                choices=("point", "distributed"),
            ),
            "width": P(
                "number",
                0.15,
                "m",
                "length along the rail over which a distributed pad acts (pad.model: distributed); at most the sleeper spacing; 4 rail elements per 0.5 m bay give maxima within 1 %, 8 within 0.2 %",
                minimum=0,
                exclusive_minimum=True,
            ),
        },
        "sleeper": {
            "model": P(
                "choice",
                "beam",
                "",
                "half sleeper as a Timoshenko beam on Winkler ballast, or as a rigid mass on a discrete spring-damper",
                choices=("beam", "rigid"),
            ),
            "mean_area": P(
                "number",
                0.0405,
                "m^2",
                "mean cross-sectional area of the half sleeper A_sleeper (factor A); the segments are scaled to it by area_scaling",
                minimum=0,
                exclusive_minimum=True,
            ),
            "area_scaling": P(
                "choice",
                "height",
                "",
                "how the segments are scaled to mean_area: heights (W ~ A^2, I ~ A^3), widths (W, I ~ A; the ballast bed follows the width) or both by the square root (W ~ A^1.5, I ~ A^2)",
                choices=("height", "width", "both"),
            ),
            "segments": P(
                "segments",
                _SEGMENTS_DEFAULT,
                "m",
                "five uniform segments from the sleeper centre outwards, each {length, top_width, bottom_width, height} (trapezoid) or {length, width, height} (rectangle); default the Sh1 sleeper, scaled to mean_area",
            ),
            "rail_seat": P(
                "number",
                0.80,
                "m",
                "distance from the sleeper centre to the rail seat (1520 mm gauge)",
                minimum=0,
                exclusive_minimum=True,
            ),
            "centre_portion": P(
                "number",
                0.35,
                "m",
                "half length of the centre portion under which k_centre acts (0.7 m full)",
                minimum=0,
            ),
            "youngs_modulus": P(
                "number", 3.8e10, "Pa", "Young's modulus of the sleeper concrete", minimum=0, exclusive_minimum=True
            ),
            "poisson_ratio": P(
                "number", 0.2, "1", "Poisson's ratio of the concrete (G = E / (2 (1 + nu)))", minimum=0, maximum=0.5
            ),
            "density": P(
                "number", 2450.0, "kg/m^3", "density of the sleeper concrete", minimum=0, exclusive_minimum=True
            ),
            "shear_coefficient": P(
                "number",
                5.0 / 6.0,
                "1",
                "Timoshenko shear coefficient of the rectangular sleeper section",
                minimum=0,
                exclusive_minimum=True,
                maximum=1,
            ),
            "elements_per_segment": P(
                "integer",
                2,
                "1",
                "beam elements per interval between segment boundaries, centre-portion edge and rail seat",
                minimum=1,
            ),
            "rigid_mass": P(
                "number",
                None,
                "kg",
                "mass of the rigid half sleeper (rigid model); default: the beam sleeper's mass",
                minimum=0,
                exclusive_minimum=True,
                nullable=True,
            ),
        },
        "ballast": {
            "stiffness_centre": P(
                "number",
                2.5e7,
                "N/m per m",
                "ballast bed stiffness under the sleeper centre portion k_centre (factor F)",
                minimum=0,
            ),
            "stiffness_end": P(
                "number",
                6.0e7,
                "N/m per m",
                "ballast bed stiffness under the rail-carrying portion k_end (factor G)",
                minimum=0,
                exclusive_minimum=True,
            ),
            "damping": P(
                "number",
                6.25e4,
                "N s/m per m",
                "ballast viscous damping c_ball over the whole sleeper length (factor H)",
                minimum=0,
            ),
            "follows_sleeper_width": P(
                "bool",
                True,
                "",
                "the per-metre bed stiffness and damping are those of the reference segments; when area_scaling changes the sleeper width they scale with it (bed modulus x bearing width)",
            ),
            "end_sleeper_stiffness_factor": P(
                "number",
                2.0,
                "1",
                "stiffness multiplier for the foundation of the rightmost (free) sleeper",
                minimum=0,
                exclusive_minimum=True,
            ),
            "rigid_stiffness": P(
                "number",
                None,
                "N/m",
                "discrete ballast stiffness per rigid sleeper; default: integral of the bed stiffness",
                minimum=0,
                exclusive_minimum=True,
                nullable=True,
            ),
            "rigid_damping": P(
                "number",
                None,
                "N s/m",
                "discrete ballast damping per rigid sleeper; default: integral of the bed damping",
                minimum=0,
                nullable=True,
            ),
        },
    },
    "wheel": {
        "mass": P(
            "number", 1925.0, "kg", "unsprung wheel mass M_a (half wheel-set)", minimum=0, exclusive_minimum=True
        ),
        "static_load": P(
            "number", 99.0e3, "N", "static wheel load F_0 (half the axle load)", minimum=0, exclusive_minimum=True
        ),
        "speed": P(
            "number",
            100.0 / 3.6,
            "m/s",
            "constant wheel speed v (at most 200 m/s, beyond any railway: the model has no wave radiation)",
            minimum=0,
            exclusive_minimum=True,
            maximum=200.0,
        ),
        "contact": P(
            "choice",
            "hertz",
            "",
            "wheel-rail contact: Hertz spring with loss of contact, linear spring, or the paper's rigid constraint (eqs 5-6)",
            choices=("rigid", "linear", "hertz"),
        ),
        "contact_stiffness": P(
            "number",
            1.2e9,
            "N/m",
            "linear contact spring stiffness (contact: linear)",
            minimum=0,
            exclusive_minimum=True,
        ),
        "hertz_constant": P(
            "number",
            9.0e10,
            "N/m^1.5",
            "Hertz constant C_H in F = C_H d^1.5 (contact: hertz)",
            minimum=0,
            exclusive_minimum=True,
        ),
        "radius": P(
            "number", 0.525, "m", "wheel rolling radius (2M62: 1050 mm new wheel)", minimum=0, exclusive_minimum=True
        ),
        "flat_length": P(
            "number", 0.0, "m", "length of a rounded wheel flat (0: round wheel); depth l^2/(16 R)", minimum=0
        ),
        "flat_start": P(
            "number",
            0.0,
            "m",
            "rolled distance from the entry position at which the flat first reaches the rail",
            minimum=0,
        ),
        "entry_bay": P("number", 2.0, "bays", "wheel start position, in sleeper spacings from the left end", minimum=0),
        "exit_bay": P("number", 29.0, "bays", "wheel end position, in sleeper spacings from the left end", minimum=0),
    },
    "vehicle": {
        "wheels": P(
            "wheels",
            None,
            "",
            "several wheels on the rail in one run: a list of {offset [m] behind the reference position that follows "
            "wheel.entry_bay..wheel.exit_bay, and optionally mass [kg], static_load [N], radius [m], flat_length [m], "
            "flat_start [m]} (missing keys: the wheel section's); speed, contact law and contact constants are the wheel "
            "section's; empty: the one wheel of the wheel section",
            nullable=True,
        ),
        "bogie": {
            "enabled": P(
                "bool",
                False,
                "",
                "carry the wheels of vehicle.wheels on one rigid bogie frame (bounce and pitch) through primary springs "
                "and dampers; the static wheel loads then include the frame's and the body's static share",
            ),
            "frame_mass": P(
                "number",
                2750.0,
                "kg",
                "bogie frame mass per rail (half the frame); M62 estimate, docs/vehicle.md",
                minimum=0,
                exclusive_minimum=True,
            ),
            "frame_pitch_inertia": P(
                "number",
                8250.0,
                "kg m^2",
                "pitch moment of inertia of that half frame about its centre; M62 estimate, docs/vehicle.md",
                minimum=0,
                exclusive_minimum=True,
            ),
            "centre": P(
                "number",
                None,
                "m",
                "offset of the frame centre behind the vehicle's reference position; default: the mean wheel offset",
                nullable=True,
            ),
            "primary_stiffness": P(
                "number",
                1.2e6,
                "N/m",
                "primary spring stiffness per wheel (axle box); M62 estimate, docs/vehicle.md",
                minimum=0,
                exclusive_minimum=True,
            ),
            "primary_damping": P(
                "number",
                20.0e3,
                "N s/m",
                "primary damping per wheel (equivalent viscous); M62 estimate, docs/vehicle.md",
                minimum=0,
            ),
        },
    },
    "irregularity": {
        "kind": P(
            "choice",
            "none",
            "",
            "vertical rail-top irregularity: none, a (1 - cos) dip, a random profile from a spectrum, or a measured profile file",
            choices=("none", "sinusoidal", "random", "profile"),
        ),
        "amplitude": P("number", 0.0, "m", "depth of the (1 - cos) dip (kind: sinusoidal)", minimum=0),
        "wavelength": P(
            "number", 1.0, "m", "wavelength of the dip (kind: sinusoidal)", minimum=0, exclusive_minimum=True
        ),
        "n_wavelengths": P("integer", 1, "1", "number of whole wavelengths of the dip (kind: sinusoidal)", minimum=1),
        "start": P("number", 5.0, "m", "rail position where the dip begins (kind: sinusoidal)", minimum=0),
        "spectrum": P(
            "choice",
            "german_low",
            "",
            "one-sided vertical profile spectrum (kind: random)",
            choices=("german_low", "german_high"),
        ),
        "min_wavelength": P(
            "number", 0.1, "m", "shortest wavelength of the random profile", minimum=0, exclusive_minimum=True
        ),
        "max_wavelength": P(
            "number", 10.0, "m", "longest wavelength of the random profile", minimum=0, exclusive_minimum=True
        ),
        "seed": P("integer", 1, "1", "random seed of the random profile (same seed, same profile)", minimum=0),
        "file": P(
            "path",
            None,
            "",
            "CSV profile x [m], dip [m] downwards positive (kind: profile); relative to the model file",
            nullable=True,
        ),
    },
    "solver": {
        "method": P(
            "choice",
            "modal",
            "",
            "complex modal superposition (paper) or direct Newmark integration of the full FE model",
            choices=("modal", "direct"),
        ),
        "n_modes": P("integer", 80, "1", "number of complex mode pairs kept (modal method)", minimum=1),
        "max_frequency": P(
            "number",
            None,
            "Hz",
            "keep instead every mode up to this undamped frequency (overrides n_modes)",
            minimum=0,
            exclusive_minimum=True,
            nullable=True,
        ),
        "eigensolver": P(
            "choice",
            "krylov_schur",
            "",
            "how the complex modes are found (modal method): krylov_schur (shift-invert Arnoldi on the first-order pencil, restarted by Krylov-Schur with locking: exact to round-off, the modes' backward error at most 1e-10, else ARPACK with a warning), arpack (the same Arnoldi with ARPACK's implicit restarts: 1.0-2.4x slower on the shipped model files, faster only on a few-bay track) or reduced (Rayleigh-Ritz on undamped modes plus their damping correction, meant for a band solver.max_frequency on long tracks: on the default track at 200 Hz and 100 bays the modal analysis is 1.9x faster than krylov_schur (3.3x than arpack), the solver 1.6x; an approximation whose backward error, at most 1e-5, is reported as info_modal_backward_error; heavier damping or a higher band needs more undamped modes, and where 1.3 x the undamped count does not meet the tolerance krylov_schur is used, with a warning, at more than its own cost)",
            choices=("krylov_schur", "arpack", "reduced"),
        ),
        "residual": P("bool", True, "", "add the static residual flexibility of the truncated modes (modal method)"),
        "integrator": P(
            "choice",
            "exponential",
            "",
            "modal time stepping: exact exponential propagation of the modes (fast) or LSODA variable-step Adams/BDF (the paper's)",
            choices=("exponential", "lsoda"),
        ),
        "start": P(
            "choice",
            "ramp",
            "",
            "start of the run: ramp (unloaded track at rest, the wheel load rising smoothly over ramp_length: the steady moving-load response builds up with almost no free vibration), moving (quasi-steady: modes and wheel as under F0 already moving at v along the static deflection line) or rest (static deflection under F0, wheel at rest: the paper's, with a start-up transient)",
            choices=("ramp", "moving", "rest"),
        ),
        "ramp_length": P(
            "number",
            16.0,
            "bays",
            "distance over which the wheel load rises from 0 to F0 (solver.start: ramp), in sleeper spacings",
            minimum=0,
            exclusive_minimum=True,
        ),
        "time_step": P(
            "number",
            5.0e-5,
            "s",
            "time step of the exponential and direct integrators",
            minimum=0,
            exclusive_minimum=True,
        ),
        "rtol": P(
            "number",
            1.0e-6,
            "1",
            "relative tolerance of LSODA (at most 1e-3: looser tolerances give stresses off by orders of magnitude)",
            minimum=0,
            exclusive_minimum=True,
            maximum=1.0e-3,
        ),
        "atol": P(
            "number", 1.0e-12, "m", "absolute tolerance of LSODA on displacements", minimum=0, exclusive_minimum=True
        ),
    },
    "evaluation": {
        "first_sleeper": P(
            "integer", 20, "1", "first sleeper (1-based, counted from the left end) of the evaluated zone", minimum=1
        ),
        "last_sleeper": P(
            "integer",
            27,
            "1",
            "last sleeper of the evaluated zone; the bays between first_sleeper and last_sleeper are evaluated for the rail",
            minimum=1,
        ),
        "steady_tolerance": P(
            "number",
            1.0e-3,
            "1",
            "a run is flagged when the maxima of the zone's first and second half, or of an edge section and the interior, differ by more than this fraction of the zone maximum (start-up transient or end effect)",
            minimum=0,
            exclusive_minimum=True,
        ),
        "output_time_step": P(
            "number",
            2.0e-4,
            "s",
            "time spacing of the stored histories (maxima use every step)",
            minimum=0,
            exclusive_minimum=True,
        ),
    },
}
