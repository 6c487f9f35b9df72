"""A-posteriori accuracy checks: a cheap second solution of the same run, compared with the first.

The guards of :mod:`railtrack.dynamics.guards` check the regimes they know (step against the contact
resonance, the irregularity, the rail mesh; the mode band; stability). A solver can leave its accuracy
regime in ways no list foresees, so after every modal run a second solution is computed and compared:

- **exponential integrator and direct (Newmark) solver**: the same run at twice the step (every other step of the same path, so
  no new flexibilities: about half the solve's cost). Both integrators are second order, so the error of
  the run at h is estimated as |M_h - M_2h| / 3 (Richardson) for every zone maximum (contact force,
  sigma_A, sigma_B, sigma_C). Above :data:`MAX_STEP_ERROR` of the maximum: a warning naming
  ``solver.time_step``, with the estimate.
- **LSODA**: the exponential integrator on the same time grid (an independent second solver). If a
  zone maximum differs by more than :data:`MAX_SOLVER_DIFFERENCE`: a warning naming ``solver.rtol`` and
  ``solver.atol``.

Before the run, :func:`check_lsoda_tolerances` bounds ``solver.atol`` by the static wheel displacement
and :func:`check_running_gear` refuses a primary suspension the step cannot follow. The figures land in
``result.info`` as ``accuracy_*`` (and so in the NetCDF attributes ``info_accuracy_*``).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time
import warnings

import numpy as np

from railtrack.dynamics.guards import NumericalGuardError, RailtrackAccuracyWarning

#: estimated relative step error of a zone maximum above which the run is warned about
MAX_STEP_ERROR = 0.005
#: relative difference between the run and the run at twice the step beyond which the second is outside the
#: asymptotic (second-order) regime and the Richardson estimate means nothing
MAX_ASYMPTOTIC_DIFFERENCE = 0.1
#: relative difference of a zone maximum between LSODA and the exponential integrator: warn above
MAX_SOLVER_DIFFERENCE = 0.01
#: solver.atol / static wheel displacement: refuse above (LSODA's error test then accepts errors of the
#: size of the deflection itself; measured on the centre-point track in docs/guards.md)
MAX_ATOL_PER_DEFLECTION = 1.0e-3
#: time steps per period of the running gear's fastest mode (wheel on its primary spring, frame on the
#: springs): refuse below the first (the trapezoidal rule maps such a mode to a wrong frequency and the
#: modal and direct solvers disagree), warn below the second
MIN_STEPS_PER_GEAR_PERIOD = (2.0, 8.0)
#: the mode-band check runs again on the modes below this fraction of the band's top frequency
BAND_CHECK_FRACTION = 0.75
#: relative change of a zone maximum when the top of the band is dropped: warn above
MAX_BAND_CHANGE = 0.01


def _warn(message):
    warnings.warn(message, RailtrackAccuracyWarning, stacklevel=4)


def check_lsoda_tolerances(model, x_static: float) -> dict:
    """Refuse an LSODA ``solver.atol`` that is not small against the static wheel displacement ``x_static`` [m]."""
    s = model.solver
    if s.integrator != "lsoda":
        return {}
    ratio = s.atol / max(abs(x_static), 1e-300)
    if ratio > MAX_ATOL_PER_DEFLECTION:
        raise NumericalGuardError(
            f"solver.atol = {s.atol:g} m is {ratio:.3g} times the static wheel displacement ({x_static:.3g} m): "
            f"LSODA then accepts errors of the size of the deflection (measured: atol = rtol = 1e-3 gives sigma_A "
            f"9.2 MPa instead of 2.8 on the centre-point track); use solver.atol <= "
            f"{MAX_ATOL_PER_DEFLECTION * abs(x_static):.3g} m (the default 1e-12 m is safe)"
        )
    return {"accuracy_atol_per_deflection": ratio}


def check_running_gear(model, info: dict, h: float, wheel_masses) -> dict:
    """The running gear's fastest mode against the step: the frame on its primary springs (``info``'s
    ``bogie_*_frequency``) and each wheel on its primary spring with the frame held."""
    b = model.vehicle.bogie
    f_wheel = math.sqrt(b.primary_stiffness / float(np.min(wheel_masses))) / (2 * math.pi)
    f = max([f_wheel] + [v for k, v in info.items() if k.startswith("bogie_") and k.endswith("_frequency")])
    steps = 1.0 / (f * h)
    out = {"accuracy_gear_frequency": f, "accuracy_steps_per_gear_period": steps}
    what = (
        f"vehicle.bogie.primary_stiffness = {b.primary_stiffness:g} N/m makes the running gear vibrate at "
        f"{f:.4g} Hz (a wheel on its primary spring or the frame on the springs), {steps:.3g} steps of "
        f"solver.time_step = {h:.3g} s per period"
    )
    if steps < MIN_STEPS_PER_GEAR_PERIOD[0]:
        raise NumericalGuardError(
            f"{what}: the trapezoidal rule cannot follow that mode (a reported 1e15 N/m case gave 111 kN modal "
            f"against 139-148 kN direct); a real primary suspension is 0.5e6..5e6 N/m "
            f"(docs/vehicle.md): lower vehicle.bogie.primary_stiffness, or solver.time_step below "
            f"{1.0 / (MIN_STEPS_PER_GEAR_PERIOD[1] * f):.3g} s"
        )
    if steps < MIN_STEPS_PER_GEAR_PERIOD[1]:
        _warn(
            f"{what}: its period is resolved by fewer than {MIN_STEPS_PER_GEAR_PERIOD[1]:g} steps; lower solver.time_step"
        )
    return out


def _strided(obj, n_full: int, stride: int):
    """A shallow copy of ``obj`` with every per-step array (leading length ``n_full``) at every ``stride``-th step."""
    new = copy.copy(obj)
    for name, value in vars(obj).items():
        if isinstance(value, np.ndarray) and value.ndim and value.shape[0] == n_full:
            setattr(new, name, value[::stride])
        elif isinstance(value, dict) and value and all(isinstance(v, np.ndarray) for v in value.values()):
            if all(v.ndim and v.shape[0] == n_full for v in value.values()):
                setattr(new, name, {k: v[::stride] for k, v in value.items()})
    return new


def _second_solution(solver, stride: int):
    """The same solver over every ``stride``-th step of its path; LSODA's second solution is the exponential
    integrator on the same grid. The flexibilities and modes are the run's own (no new set-up)."""
    path = solver.path
    n_full = len(path.time)
    comp = _strided(solver, n_full, stride)
    comp.path = _strided(path, n_full, stride)
    comp.path.dt = path.dt * stride
    # a vehicle path holds one wheel path per wheel, each flexibility belongs to its wheel's path
    wheel_paths = getattr(path, "paths", None)
    if wheel_paths is not None:
        comp.path.paths = [_strided(p, n_full, stride) for p in wheel_paths]
        for p in comp.path.paths:
            p.dt = comp.path.dt
    own = comp.path.paths if wheel_paths is not None else [comp.path] * len(solver.flexes)
    comp.flexes = [_strided(f, n_full, stride) for f in solver.flexes]
    for f, p in zip(comp.flexes, own):
        f.path = p
    comp.flex = comp.flexes[0]
    comp.info = {}
    s = solver.model.solver
    if s.method == "modal" and s.integrator == "lsoda":
        comp.model = dataclasses.replace(solver.model, solver=dataclasses.replace(s, integrator="exponential"))
    with warnings.catch_warnings():  # the regime warnings at twice the step are the check's to judge, not the run's
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)
        return comp.run()


def _zone_maxima(result, sections) -> dict:
    from railtrack.dynamics.stresses import zone, zone_histories

    result.sections = sections
    _, _, in_zone = zone(result)
    forces = result.contact_force if result.vehicle is None else result.vehicle["contact_force"]  # every wheel
    out = {"contact_force": float(np.max(forces[in_zone]))}
    for name, (_, arr) in zone_histories(result).items():
        out[name] = float(np.max(arr[in_zone]))
    return out


def check_second_solution(solver, result) -> dict:
    """Compare the run with its second solution (module docstring); warn naming the key to change."""
    t0 = time.perf_counter()
    sections = result.sections
    first = _zone_maxima(result, sections)
    lsoda = solver.model.solver.method == "modal" and solver.model.solver.integrator == "lsoda"
    h = solver.path.dt
    try:
        other = _zone_maxima(_second_solution(solver, 1 if lsoda else 2), sections)
    except NumericalGuardError as exc:  # twice the step is outside a regime the run itself is barely inside
        result.info["accuracy_time"] = time.perf_counter() - t0
        _warn(
            f"the second solution at twice the step was refused ({exc}): the step error of this run cannot be "
            f"estimated; use solver.time_step <= {h / 2:.3g} s"
        )
        return {"accuracy_step_error": math.nan, "accuracy_step_error_response": "refused at twice the step"}
    diff = {k: abs(first[k] - other[k]) / max(abs(first[k]), 1e-300) for k in first}
    worst = max(diff, key=diff.get)
    result.info["accuracy_time"] = time.perf_counter() - t0
    if lsoda:
        info = {"accuracy_lsoda_vs_exponential": diff[worst], "accuracy_lsoda_vs_exponential_response": worst}
        if diff[worst] > MAX_SOLVER_DIFFERENCE or not math.isfinite(diff[worst]):
            _warn(
                f"LSODA and the exponential integrator on the same time grid differ by {100 * diff[worst]:.3g} % "
                f"in the zone maximum of {worst} ({first[worst]:.6g} against {other[worst]:.6g}): LSODA left its "
                f"accuracy regime; tighten solver.rtol (now {solver.model.solver.rtol:g}) and solver.atol (now "
                f"{solver.model.solver.atol:g} m), or use solver.integrator = exponential"
            )
        return info
    err = {k: v / 3.0 for k, v in diff.items()}  # second order: e(h) = |M_h - M_2h| / (2^2 - 1)
    info = {"accuracy_step_error": err[worst], "accuracy_step_error_response": worst}
    if not math.isfinite(err[worst]) or diff[worst] > MAX_ASYMPTOTIC_DIFFERENCE:
        _warn(
            f"the same run at twice the step differs by {100 * diff[worst]:.3g} % in the zone maximum of {worst} "
            f"({other[worst]:.6g} against {first[worst]:.6g}): solver.time_step = {h:.3g} s is near the edge of "
            f"the integrator's accuracy regime and its error cannot be estimated; use solver.time_step <= "
            f"{h / 2:.3g} s and compare"
        )
    elif err[worst] > MAX_STEP_ERROR:
        _warn(
            f"the step error of the zone maximum of {worst} is about {100 * err[worst]:.3g} % (the same run at "
            f"twice the step gives {other[worst]:.6g} against {first[worst]:.6g}; second order): solver.time_step = "
            f"{h:.3g} s is too coarse for this run; use solver.time_step <= {h / 2:.3g} s"
        )
    return info


def _reduced_band(basis, fraction: float):
    """The modes of ``basis`` below ``fraction`` of its top frequency (None if that leaves none or all)."""
    f = basis.frequencies
    keep = f <= fraction * f.max()
    if not keep.any() or keep.all():
        return None
    return dataclasses.replace(
        basis, lam=basis.lam[keep], phi=basis.phi[:, keep], a=basis.a[keep], weight=basis.weight[keep]
    )


def check_mode_band(solver, result) -> dict:
    """The same run on the modes below :data:`BAND_CHECK_FRACTION` of the band's top (their residual terms
    recomputed for the reduced band), compared with the run; warn above :data:`MAX_BAND_CHANGE` naming
    ``solver.n_modes`` / ``solver.max_frequency``.

    The modes of a track converge in clusters (the sleepers' bending modes), not monotonically, so the change is
    an indicator of the band's error, not a Richardson estimate: measured against the direct solver (no
    truncation) on a 12-bay soft-centre track, sigma_B is off by 1.3 % at 30 pairs and 1.0 % at 40, 0.3 % at
    60 (docs/guards.md)."""
    t0 = time.perf_counter()
    s = solver.model.solver
    reduced = _reduced_band(solver.basis, BAND_CHECK_FRACTION)
    if reduced is None:
        return {}
    sections = result.sections
    lsoda = s.integrator == "lsoda"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)
        # LSODA is compared on the exponential integrator at both bands (its own error is the other check's)
        full = _zone_maxima(_second_solution(solver, 1), sections) if lsoda else _zone_maxima(result, sections)
        comp = copy.copy(solver)
        comp.info = {}
        if lsoda:
            comp.model = dataclasses.replace(solver.model, solver=dataclasses.replace(s, integrator="exponential"))
        comp.use_basis(reduced)
        other = _zone_maxima(comp.run(), sections)
    diff = {k: abs(full[k] - other[k]) / max(abs(full[k]), 1e-300) for k in full}
    worst = max(diff, key=diff.get)
    f_top = float(solver.basis.frequencies.max())
    info = {
        "accuracy_band_change": diff[worst],
        "accuracy_band_change_response": worst,
        "accuracy_band_check_frequency": float(reduced.frequencies.max()),
        "accuracy_band_time": time.perf_counter() - t0,
    }
    if diff[worst] > MAX_BAND_CHANGE or not math.isfinite(diff[worst]):
        key = (
            f"solver.max_frequency (now {s.max_frequency:g} Hz; use {1.5 * s.max_frequency:.4g})"
            if s.max_frequency is not None
            else f"solver.n_modes (now {solver.basis.n_pairs:g} pairs; use {math.ceil(1.5 * s.n_modes)})"
        )
        _warn(
            f"the mode band may truncate the response: dropping its top ({info['accuracy_band_check_frequency']:.4g}"
            f" to {f_top:.4g} Hz) changes the zone maximum of {worst} by {100 * diff[worst]:.3g} % ({other[worst]:.6g}"
            f" against {full[worst]:.6g}), more than {100 * MAX_BAND_CHANGE:g} %; widen the band: {key}, and compare"
        )
    return info
