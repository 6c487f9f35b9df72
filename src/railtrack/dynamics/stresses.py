"""Bending stresses of the evaluated zone and their maxima (paper section 3 and 7).

sigma_A: bottom fibre of the sleeper at the rail seat; sigma_B: top fibre of the sleeper
at its centre; sigma_C: bottom fibre (foot) of the rail midway between sleepers. Tension
is positive. Each maximum is taken over time and over the sections of the evaluated zone
(sleepers first..last, the bays between them), so the most loaded section carries it.
"""

from __future__ import annotations

import numpy as np

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES, SECTION_RESPONSES
from railtrack.track.assembly import SidedOperator, combine_rail_sides


def zone_sections(model):
    """Sleeper numbers and bay numbers of the evaluated zone of a parsed model (:class:`railtrack.model.typed.Model`).

    Sleeper j stands at x = j S; bay j lies between sleepers j-1 and j (sleeper 0 being
    the clamped rail end).
    """
    e = model.evaluation
    return np.arange(e.first_sleeper, e.last_sleeper + 1), np.arange(e.first_sleeper + 1, e.last_sleeper + 1)


def section_columns(result, kind, sections):
    """Columns of the result's stress arrays holding the given sleeper or bay numbers.

    ``result.sections[kind]`` lists the sections the arrays hold; without it they hold every
    section of the track, column j being section j + 1.
    """
    held = result.sections.get(kind) if result.sections else None
    if held is None:
        return np.asarray(sections) - 1
    cols = np.searchsorted(held, sections)
    if np.any(cols >= len(held)) or np.any(held[np.minimum(cols, len(held) - 1)] != sections):
        raise ValueError(f"{kind}s {sections} are not all among the recovered ones {held}")
    return cols


def zone(result):
    """Sleeper numbers, bay numbers and the time mask of the evaluated zone.

    The time mask keeps the steps with the wheel inside the zone (see :func:`zone_sections`).
    """
    e = result.model.evaluation
    S = result.track.spacing
    sleepers, bays = zone_sections(result.model)
    x = result.wheel_position
    in_zone = (x >= (e.first_sleeper) * S - 1e-12) & (x <= e.last_sleeper * S + 1e-12)
    return sleepers, bays, in_zone


def wheel_zone_maxima(result):
    """Each wheel's largest contact force while it crosses the evaluated zone (a vehicle run), NaN for a wheel
    that never does: (n_wheels,) [N]."""
    ev, S = result.model.evaluation, result.model.track.sleeper_spacing
    x = result.vehicle["wheel_position"]
    inside = (x >= (ev.first_sleeper - 1) * S) & (x <= ev.last_sleeper * S)
    F = np.where(inside, result.vehicle["contact_force"], -np.inf).max(axis=0)
    return np.where(np.isfinite(F), F, np.nan)


def zone_histories(result):
    """Section histories of the zone: ``{name: (section numbers, array (n_t, n_sections))}``."""
    sleepers, bays, _ = zone(result)
    out = {}
    for name in SECTION_RESPONSES:
        arr = result.histories.get(name)
        if arr is None:
            continue
        kind = RESPONSES[name].dimension
        idx = sleepers if kind == "sleeper" else bays
        out[name] = (idx, arr[:, section_columns(result, kind, idx)])
    return out


def maxima(result) -> dict:
    """Maxima of the zone: stresses (value, section, time), contact force, wheel displacement.

    Returns
    -------
    dict
        ``{"sigma_rail_seat": {"value": Pa, "section": sleeper, "time": s, "position": m,
        "static": Pa, "normalised": 1}, ..., "contact_force": {...}, "wheel_displacement": {...}}``
    """
    out = {}
    for name, (idx, arr) in zone_histories(result).items():
        k, j = np.unravel_index(np.argmax(arr), arr.shape)
        static = result.static[name][:, section_columns(result, RESPONSES[name].dimension, idx)].max(axis=0)
        out[name] = {
            "value": float(arr[k, j]),
            "section": int(idx[j]),
            "time": float(result.time[k]),
            "position": float(result.wheel_position[k]),
            "static": float(static[j]),
            "normalised": float(arr[k, j] / static[j]),
        }
    _, _, in_zone = zone(result)
    for name, static in (("contact_force", result.model.wheel.static_load), ("wheel_displacement", None)):
        arr = getattr(result, name)
        k = np.flatnonzero(in_zone)[np.argmax(arr[in_zone])]
        ref = static if static is not None else result.static["wheel_displacement"][k]
        out[name] = {
            "value": float(arr[k]),
            "time": float(result.time[k]),
            "position": float(result.wheel_position[k]),
            "static": float(ref),
            "normalised": float(arr[k] / ref),
        }
    out["min_contact_force"] = {"value": float(result.contact_force[in_zone].min())}
    return out


def section_maxima(result) -> dict:
    """Per-section maxima over the run: ``{name: (section numbers, maxima)}`` for the zone.

    Stresses per sleeper / bay of the zone; the contact force per bay the wheel is in
    (bay j: wheel between sleepers j-1 and j).
    """
    out = {name: (idx, arr.max(axis=0)) for name, (idx, arr) in zone_histories(result).items()}
    _, bays, in_zone = zone(result)
    bay_of_wheel = np.ceil(result.wheel_position / result.track.spacing - 1e-9).astype(int)
    F = result.contact_force
    out["contact_force"] = (bays, np.array([F[in_zone & (bay_of_wheel == j)].max() for j in bays]))
    return out


def steadiness(result) -> dict:
    """Is the zone maximum the steady moving-load response, not a start-up or end effect?

    For each of sigma_A, sigma_B, sigma_C and the contact force, from the per-section
    maxima m_j of the zone (:func:`section_maxima`), relative to the zone maximum:

    - ``half_difference``: |max of the first half of the sections - max of the second
      half|. On a uniform track in steady state every section carries the same maximum
      (to the periodic scatter, ~2e-4 here); a decaying start-up transient makes the
      first half larger, an end effect the second;
    - ``edge_excess``: how much the first or last section's maximum exceeds the largest
      maximum of the interior sections (0 when an interior section carries it).

    A response is flagged (``flags``: ``name:transient`` / ``name:edge``) when either
    exceeds ``evaluation.steady_tolerance``. Returns flat keys for ``result.info``:
    ``steady`` (bool), ``steady_flags`` (comma-separated), ``steady_<name>_half_difference``,
    ``steady_<name>_edge_excess``.
    """
    tol = result.model.evaluation.steady_tolerance
    out, flags = {}, []
    for name, (idx, m) in section_maxima(result).items():
        if name not in MAIN_RESPONSES:
            continue
        top = m.max()
        half = len(m) // 2
        diff = abs(m[:half].max() - m[-half:].max()) / top if half else 0.0
        edge = max(m[0], m[-1]) - m[1:-1].max() if len(m) > 2 else 0.0
        edge = max(edge, 0.0) / top
        out[f"steady_{name}_half_difference"] = float(diff)
        out[f"steady_{name}_edge_excess"] = float(edge)
        if diff > tol:
            flags.append(f"{name}:transient")
        if edge > tol:
            flags.append(f"{name}:edge")
    out["steady_flags"] = ",".join(flags)
    out["steady"] = not flags
    return out


def zone_operators(track, model):
    """Section operators of the evaluated sections only, and the section numbers they hold.

    Every operator the track provides for a section response (``track.section_operators``) is cut
    to the zone's sleepers or bays, keyed by the response name (a sided one as ``name:left`` and
    ``name:right``). Only the zone is recovered (every step): the cost of the recovery then does not
    grow with the track length.
    """
    sleepers, bays = zone_sections(model)
    sections = {"sleeper": sleepers, "bay": bays}
    ops = {}
    for name, op in track.section_operators.items():
        rows = op.rows(sections[RESPONSES[name].dimension] - 1)
        if isinstance(rows, SidedOperator):
            ops[f"{name}:left"], ops[f"{name}:right"] = rows.left, rows.right
        else:
            ops[name] = rows
    return ops, sections


def section_histories(outputs: dict, side) -> dict:
    """Histories keyed by response name from the zone operators' outputs (:func:`zone_operators`):
    a sided output from the side not carrying the wheel (``side``: per step and bay, see
    :func:`railtrack.track.assembly.combine_rail_sides`)."""
    out = {}
    for key, arr in outputs.items():
        name, _, which = key.partition(":")
        if not which:
            out[name] = arr
        elif which == "left":
            out[name] = combine_rail_sides(arr, outputs[f"{name}:right"], side)
    return out
