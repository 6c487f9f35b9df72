"""Every physical input and solver setting of one track model, with unit, default and check.

A model file is a nested mapping with the sections ``track``, ``wheel``, ``vehicle``,
``irregularity``, ``solver`` and ``evaluation`` (the layout of the YAML model files in
``config/models/``). :func:`validate_model` fills defaults and rejects bad input with a
message that names the key, the value and what is allowed;
:func:`railtrack.model.typed.parse_model` turns the result into the typed, immutable
:class:`~railtrack.model.typed.Model` the physics reads. :data:`MODEL_SPEC` is the single
source of the keys (unit, default, allowed range, meaning): :mod:`railtrack.model.spec`
generates ``railtrack describe``, the JSON schema of a model and the docs table of the
keys from it, and its units land in NetCDF attributes.
"""

from __future__ import annotations

import copy
import difflib
import json
import math
from dataclasses import dataclass
from typing import Any

from railtrack.errors import ModelError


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
_SEGMENTS_DEFAULT = [  # the Sh1 sleeper's trapezoidal sections (docs/sleeper-and-pads.md)
    {"length": 0.35, "top_width": 0.170, "bottom_width": 0.250, "height": 0.145},
    {"length": 0.25, "top_width": 0.175, "bottom_width": 0.275, "height": 0.170},
    {"length": 0.40, "top_width": 0.190, "bottom_width": 0.300, "height": 0.193},
    {"length": 0.20, "top_width": 0.190, "bottom_width": 0.300, "height": 0.190},
    {"length": 0.15, "top_width": 0.170, "bottom_width": 0.300, "height": 0.175},
]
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
        "file": P("path", None, "", "CSV profile x [m], dip [m] downwards positive (kind: profile)", nullable=True),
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
        "residual_interaction": P(
            "bool",
            True,
            "",
            "with solver.residual: use the residual flexibility in the wheel-rail interaction too; false is the paper's "
            "hybrid (interaction from the kept modes only, residual terms in the stresses only: x_a/x_stat below 1)",
        ),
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


def _reads_as_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _allowed(p: Param) -> str:
    """What a key takes, in words (for the message about an empty value)."""
    if p.kind == "choice":
        return f"one of {', '.join(p.choices)}"
    if p.kind in ("number", "integer"):
        bound = "" if p.minimum is None else f" {'>' if p.exclusive_minimum else '>='} {p.minimum:g}"
        return f"{'a whole number' if p.kind == 'integer' else 'a number'}{bound} [{p.unit}]"
    return {"bool": "true or false", "path": "a file path"}.get(p.kind, f"a value of kind {p.kind}")


def _check_leaf(key: str, p: Param, value):
    if value is None:
        if p.nullable:
            return None
        raise ModelError(f"{key} must not be empty: it takes {_allowed(p)} (default {json.dumps(p.default)})")
    if p.kind in ("number", "integer"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            hint = (
                " (write exponents with a sign, e.g. 4.0e+6: YAML reads 4.0e6 as a string)"
                if isinstance(value, str) and _reads_as_float(value)
                else ""
            )
            raise ModelError(f"{key} must be a number [{p.unit}], got {value!r}{hint}")
        if not math.isfinite(value):
            raise ModelError(f"{key} must be finite, got {value!r}")
        if p.kind == "integer":
            if float(value) != int(value):
                raise ModelError(f"{key} must be a whole number, got {value!r}")
            value = int(value)
        else:
            value = float(value)
        if p.minimum is not None:
            bad = value <= p.minimum if p.exclusive_minimum else value < p.minimum
            if bad:
                op = ">" if p.exclusive_minimum else ">="
                raise ModelError(f"{key} must be {op} {p.minimum:g} [{p.unit}], got {value!r}")
        if p.maximum is not None and value > p.maximum:
            raise ModelError(f"{key} must be <= {p.maximum:g} [{p.unit}], got {value!r}")
        return value
    if p.kind == "choice":
        if value not in p.choices:
            raise ModelError(f"{key} must be one of {', '.join(p.choices)}, got {value!r}")
        return value
    if p.kind == "bool":
        if not isinstance(value, bool):
            raise ModelError(f"{key} must be true or false, got {value!r}")
        return value
    if p.kind == "path":
        if not isinstance(value, str) or not value:
            raise ModelError(f"{key} must be a file path, got {value!r}")
        return value
    if p.kind == "rail":
        from railtrack.model.sections import rail_from_spec

        try:
            rail_from_spec(value)  # raises ModelError naming the problem
        except ModelError as exc:  # name the model key too (the sections messages may not)
            if str(exc).startswith(key):
                raise
            raise ModelError(f"{key}: {exc}") from None
        return value
    if p.kind == "segments":
        if not isinstance(value, list) or len(value) != 5:
            raise ModelError(
                f"{key} must be a list of five segments {{length, top_width, bottom_width, height}} or {{length, width, height}}, got {value!r}"
            )
        out = []
        for i, seg in enumerate(value):
            if not isinstance(seg, dict) or set(seg) not in _SEGMENT_KEYS:
                raise ModelError(
                    f"{key}[{i}] must have exactly the keys length, top_width, bottom_width, height (trapezoid) or length, width, height (rectangle), got {seg!r}"
                )
            out.append(
                {
                    k: _check_leaf(
                        f"{key}[{i}].{k}", Param("number", None, "m", "", minimum=0, exclusive_minimum=True), seg[k]
                    )
                    for k in seg
                }
            )
        return out
    if p.kind == "wheels":
        return _check_wheels(key, value)
    raise AssertionError(p.kind)


#: the keys of one wheel of ``vehicle.wheels`` and their specification (the wheel section's where shared)
_VEHICLE_WHEEL_KEYS = ("offset", "mass", "static_load", "radius", "flat_length", "flat_start")


def _check_wheels(key, value):
    if not isinstance(value, list) or not value:
        raise ModelError(f"{key} must be a non-empty list of wheels {{offset, mass, static_load, ...}}, got {value!r}")
    wheel_spec = MODEL_SPEC["wheel"]
    offset = Param("number", None, "m", "", minimum=0)
    out = []
    for i, item in enumerate(value):
        if not isinstance(item, dict) or "offset" not in item or set(item) - set(_VEHICLE_WHEEL_KEYS):
            raise ModelError(
                f"{key}[{i}] must be a mapping with offset and optionally {', '.join(_VEHICLE_WHEEL_KEYS[1:])}, got {item!r}"
            )
        out.append(
            {k: _check_leaf(f"{key}[{i}].{k}", offset if k == "offset" else wheel_spec[k], item[k]) for k in item}
        )
    return out


def vehicle_wheels(m: dict) -> list[dict]:
    """The wheels of a validated model, each with offset, mass, static_load, radius, flat_length, flat_start.

    ``vehicle.wheels`` empty: the one wheel of the wheel section at offset 0.
    """
    w = m["wheel"]
    base = {"offset": 0.0, **{k: w[k] for k in _VEHICLE_WHEEL_KEYS[1:]}}
    listed = m.get("vehicle", {}).get("wheels")
    return [base] if listed is None else [{**base, **item} for item in listed]


def _check_vehicle(m: dict) -> None:
    """Every wheel of the vehicle on the track, over the whole evaluated zone, and the wheels apart."""
    listed = m["vehicle"]["wheels"]
    if listed is None:
        if m["vehicle"]["bogie"]["enabled"]:
            raise ModelError("vehicle.bogie.enabled = true needs vehicle.wheels (the wheels the bogie frame rests on)")
        return
    if not m["solver"]["residual_interaction"]:
        raise ModelError(
            "solver.residual_interaction = false (the paper's hybrid) is for one wheel: leave vehicle.wheels out"
        )
    t, w, e = m["track"], m["wheel"], m["evaluation"]
    S, n = t["sleeper_spacing"], t["n_bays"]
    wheels = vehicle_wheels(m)
    offsets = sorted(wh["offset"] for wh in wheels)
    length = offsets[-1] - offsets[0]
    gaps = [b - a for a, b in zip(offsets, offsets[1:])]
    if gaps and min(gaps) < S:
        raise ModelError(
            f"vehicle.wheels: offsets {offsets} m put two wheels {min(gaps):g} m apart, closer than one sleeper "
            f"spacing ({S:g} m); the contacts are coupled through the track, not within one rail element"
        )
    for wh in wheels:
        if wh["flat_length"] >= 2 * math.pi * wh["radius"]:
            raise ModelError(
                f"vehicle.wheels: flat_length = {wh['flat_length']} m must be shorter than the wheel circumference "
                f"{2 * math.pi * wh['radius']:.3f} m"
            )
    if m["vehicle"]["bogie"]["enabled"] and len(wheels) < 2:
        raise ModelError(
            f"vehicle.bogie.enabled = true needs at least two wheels in vehicle.wheels (got {len(wheels)}): "
            "one axle cannot hold the frame's pitch"
        )
    rear_entry = w["entry_bay"] - offsets[-1] / S
    rear_exit = w["exit_bay"] - offsets[-1] / S
    lead_entry = w["entry_bay"] - offsets[0] / S
    if rear_entry < 0.0 or rear_exit < e["last_sleeper"] or lead_entry > e["first_sleeper"] - 1:
        need = e["last_sleeper"] + offsets[-1] / S
        raise ModelError(
            f"the vehicle ({len(wheels)} wheels over {length:g} m, offsets {offsets[0]:g}..{offsets[-1]:g} m) does not fit "
            f"the track: every wheel must run from x >= 0 over the whole evaluated zone (bays {e['first_sleeper'] - 1}.."
            f"{e['last_sleeper']}); the rear wheel runs from bay {rear_entry:.3g} to {rear_exit:.3g} and the leading "
            f"wheel starts at bay {lead_entry:.3g}, for wheel.entry_bay..exit_bay = {w['entry_bay']:g}..{w['exit_bay']:g}: "
            f"use wheel.entry_bay >= {offsets[-1] / S:.3g} and wheel.exit_bay >= {need:.3g} (<= track.n_bays = {n}; "
            f"lengthen the track if needed)"
        )
    if m["solver"]["method"] == "direct" and w["contact"] == "rigid":
        raise ModelError(
            "vehicle.wheels with wheel.contact = rigid needs solver.method = modal (the direct solver's rigid contact "
            "is the acceleration form of one wheel only)"
        )
    if m["solver"]["method"] == "modal" and (m["solver"]["integrator"] != "exponential" or not m["solver"]["residual"]):
        if w["contact"] == "rigid" or m["solver"]["integrator"] != "exponential":
            raise ModelError(
                "vehicle.wheels needs solver.integrator = exponential (LSODA carries one wheel), and with "
                "wheel.contact = rigid solver.residual = true (the displacement form of the constraint)"
            )


def _validate(spec: dict, data, prefix: str) -> dict:
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ModelError(f"{prefix or 'model'} must be a mapping, got {data!r}")
    unknown = sorted(set(data) - set(spec), key=str)
    if unknown:
        where = prefix or "the model"
        close = difflib.get_close_matches(str(unknown[0]), list(spec), n=1)
        hint = f" (did you mean {prefix + '.' if prefix else ''}{close[0]}?)" if close else ""
        raise ModelError(
            f"unknown key {prefix + '.' if prefix else ''}{unknown[0]} in {where}{hint}: allowed keys are {', '.join(spec)}"
        )
    out = {}
    for name, sub in spec.items():
        key = f"{prefix}.{name}" if prefix else name
        if isinstance(sub, dict):
            out[name] = _validate(sub, data.get(name), key)
        else:
            out[name] = _check_leaf(key, sub, copy.deepcopy(data.get(name, sub.default)))
    return out


def validate_model(data: dict | None) -> dict:
    """Validate a model mapping, fill defaults, and check cross-key consistency.

    Raises
    ------
    ModelError
        Naming the key, the bad value and what is allowed.
    """
    m = _validate(MODEL_SPEC, data, "")
    t, w, e = m["track"], m["wheel"], m["evaluation"]
    n = t["n_bays"]
    if t["rail"]["elements_per_bay"] % 2:
        raise ModelError(
            f"track.rail.elements_per_bay must be even (a node midway between sleepers), got {t['rail']['elements_per_bay']}"
        )
    half = sum(s["length"] for s in t["sleeper"]["segments"])
    if not t["sleeper"]["rail_seat"] < half:
        raise ModelError(
            f"track.sleeper.rail_seat = {t['sleeper']['rail_seat']} m must lie inside the half sleeper (length {half:g} m)"
        )
    if not t["sleeper"]["centre_portion"] < half:
        raise ModelError(
            f"track.sleeper.centre_portion = {t['sleeper']['centre_portion']} m must be shorter than the half sleeper ({half:g} m)"
        )
    pad = t["pad"]
    if pad["model"] == "distributed" and pad["width"] > t["sleeper_spacing"]:
        raise ModelError(
            f"track.pad.width = {pad['width']} m must not exceed track.sleeper_spacing = {t['sleeper_spacing']} m (neighbouring distributed pads would overlap)"
        )
    if w["contact"] == "rigid" and m["solver"]["method"] == "modal" and not m["solver"]["residual_interaction"]:
        raise ModelError(
            "wheel.contact = rigid with solver.residual_interaction = false: without the residual flexibility in the "
            "interaction the rigid contact is the acceleration form of eq. 6, which grows without bound at corners of "
            "the paper's design (7 of 33 runs, maxima up to 1e23 Pa); use wheel.contact = hertz for the hybrid"
        )
    if w["contact"] == "rigid" and t["rail"]["theory"] == "timoshenko" and m["solver"]["method"] == "direct":
        raise ModelError(
            "wheel.contact = rigid with track.rail.theory = timoshenko needs solver.method = modal: on the full "
            "finite-element rail a rigid constraint has no compliance at the rail nodes, and after every pad's slope "
            "kink Newmark's average-acceleration rule leaves the contact force oscillating undamped from step to step "
            "(+-8 kN at dt = 5e-5 s, growing as the step shrinks); the modal solver with the residual terms is well posed"
        )
    if (
        w["contact"] == "rigid"
        and t["rail"]["theory"] == "timoshenko"
        and not m["solver"]["residual"]
        and m["solver"]["method"] == "modal"
    ):
        raise ModelError(
            "wheel.contact = rigid with track.rail.theory = timoshenko needs solver.residual = true: without the residual "
            "terms the rigid contact is the acceleration form of eq. 6, which misses the finite force jump Z v dtheta at "
            "every pad's slope kink (dtheta = shear-force jump / kappa G A); with the residual terms the constraint is "
            "solved on displacements and follows the kinks"
        )
    irr = m["irregularity"]
    if w["contact"] == "rigid" and (irr["kind"] != "none" or w["flat_length"] > 0):
        raise ModelError(
            "irregularity.kind / wheel.flat_length need wheel.contact = hertz or linear: a rigid contact can neither follow a dip's curvature jumps nor lose contact"
        )
    if irr["kind"] == "random" and not irr["min_wavelength"] < irr["max_wavelength"]:
        raise ModelError(
            f"irregularity.min_wavelength ({irr['min_wavelength']}) must be < irregularity.max_wavelength ({irr['max_wavelength']})"
        )
    if irr["kind"] == "profile" and irr["file"] is None:
        raise ModelError("irregularity.kind = profile needs irregularity.file (CSV: x [m], dip [m])")
    if w["flat_length"] >= 2 * math.pi * w["radius"]:
        raise ModelError(
            f"wheel.flat_length = {w['flat_length']} m must be shorter than the wheel circumference {2 * math.pi * w['radius']:.3f} m"
        )
    if not w["entry_bay"] < w["exit_bay"] <= n:
        raise ModelError(
            f"wheel.entry_bay ({w['entry_bay']}) must be < wheel.exit_bay ({w['exit_bay']}) <= track.n_bays ({n})"
        )
    if not e["first_sleeper"] < e["last_sleeper"] <= n:
        raise ModelError(
            f"evaluation.first_sleeper ({e['first_sleeper']}) must be < evaluation.last_sleeper ({e['last_sleeper']}) <= track.n_bays ({n}): the zone needs at least one bay for sigma_C"
        )
    if not (w["entry_bay"] <= e["first_sleeper"] - 1 and e["last_sleeper"] <= w["exit_bay"]):
        raise ModelError(
            f"the evaluated zone (bays {e['first_sleeper']}..{e['last_sleeper']}, x = {e['first_sleeper'] - 1}..{e['last_sleeper']} bays) "
            f"must lie on the wheel's path wheel.entry_bay..wheel.exit_bay = {w['entry_bay']}..{w['exit_bay']}"
        )
    _check_vehicle(m)
    _check_conditioning(m)
    return m


#: largest ratio of a support stiffness to the rail element's bending stiffness 12 EI / L^3: beyond it the
#: factorisation of K loses more than 10 of its 16 digits (a pad of 1e30 N/m makes K exactly singular)
MAX_STIFFNESS_RATIO = 1.0e6


def _check_conditioning(m: dict) -> None:
    """Stiffnesses far above the rail's own make the stiffness matrix numerically singular: refuse them."""
    from railtrack.model.sections import rail_from_spec

    t = m["track"]
    rail = rail_from_spec(t["rail"]["section"])
    le = t["sleeper_spacing"] / t["rail"]["elements_per_bay"]
    k_rail = 12.0 * t["rail"]["youngs_modulus"] * rail.second_moment / le**3
    half = sum(s["length"] for s in t["sleeper"]["segments"])
    b = t["ballast"]
    candidates = {
        "track.pad.stiffness": (t["pad"]["stiffness"], "N/m"),
        "track.ballast.stiffness_centre": (b["stiffness_centre"] * half, "N/m per m x 1.35 m"),
        "track.ballast.stiffness_end": (
            b["stiffness_end"] * half * b["end_sleeper_stiffness_factor"],
            "N/m per m x 1.35 m",
        ),
        "track.ballast.rigid_stiffness": (b["rigid_stiffness"] or 0.0, "N/m"),
    }
    for key, (k, unit) in candidates.items():
        if k > MAX_STIFFNESS_RATIO * k_rail:
            raise ModelError(
                f"{key} = {flatten(m)[key]:g} [{unit.split(' x ')[0]}] is {k / k_rail:.3g} times the bending stiffness of a "
                f"rail element (12 EI / L^3 = {k_rail:.3g} N/m); above {MAX_STIFFNESS_RATIO:g} times the stiffness "
                f"matrix is numerically singular: use at most {MAX_STIFFNESS_RATIO * k_rail / (k / flatten(m)[key]):.3g}"
            )


def flatten(model: dict, prefix: str = "") -> dict:
    """Flatten a nested model to ``{"track.pad.stiffness": value, ...}`` (for attributes)."""
    out = {}
    for k, v in model.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict) and not (k == "section"):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def spec_leaf(key: str) -> Param:
    """The :class:`Param` of a dotted key such as ``"track.pad.stiffness"``."""
    node = MODEL_SPEC
    for part in key.split("."):
        node = node[part]
    return node


def set_value(model: dict, key: str, value) -> dict:
    """Return a deep copy of ``model`` with the dotted ``key`` set to ``value``."""
    parts = key.split(".") if isinstance(key, str) else [""]
    if not all(parts):
        raise ModelError(f"model key {key!r} must be dotted names such as track.pad.stiffness")
    if model is not None and not isinstance(model, dict):
        raise ModelError(f"cannot set {key}: the model must be a mapping, got {model!r}")
    out = copy.deepcopy(model) if model is not None else {}
    node = out
    for i, part in enumerate(parts[:-1]):
        node = node.setdefault(part, {})
        if node is None:
            node = _parent_set(out, parts[: i + 1], {})
        if not isinstance(node, dict):
            where = ".".join(parts[: i + 1])
            raise ModelError(f"{key} is not a model key: {where} is a value ({node!r}), not a section")
    node[parts[-1]] = value
    return out


def _parent_set(root: dict, parts, value):
    """Set root[p0][p1]... = value (the sections exist) and return value."""
    node = root
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value
    return value
