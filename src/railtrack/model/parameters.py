"""Every physical input and solver setting of one track model, with unit, default and check.

A model file is a nested mapping with the sections ``track``, ``wheel``, ``vehicle``,
``irregularity``, ``solver`` and ``evaluation`` (the layout of the YAML model files in
``config/models/``). :func:`validate_model` fills defaults and rejects bad input with a
message that names the key, the value and what is allowed;
:func:`railtrack.model.typed.parse_model` turns the result into the typed, immutable
:class:`~railtrack.model.typed.Model` the physics reads. The keys themselves (unit, default,
allowed range, meaning) are declared once in :data:`railtrack.model.keys.MODEL_SPEC`.
"""

from __future__ import annotations

import copy
import difflib
import json
import math

from railtrack.errors import ModelError
from railtrack.model.keys import _SEGMENT_KEYS, MODEL_SPEC, Param
from railtrack.model.sections import rail_from_spec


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
        if isinstance(value, int) and value.bit_length() > 1000:  # math.isfinite would raise OverflowError
            raise ModelError(f"{key} must be finite, got an integer of {value.bit_length() * 0.30103:.0f} digits")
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
    if m["solver"]["periodic_samples"] % 2:
        raise ModelError(
            f"solver.periodic_samples must be even (as many harmonics of the period above as below its middle), got "
            f"{m['solver']['periodic_samples']}; allowed: an even number from 16 to 1024"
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
