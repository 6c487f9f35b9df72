"""A-posteriori accuracy checks: a cheap second solution of the same run, compared with the first.

The guards of :mod:`railtrack.dynamics.guards` check the regimes they know (step against the contact
resonance, the irregularity, the rail mesh; the mode band; stability). A solver can leave its accuracy
regime in ways no list foresees, so after every run of a finite track (one wheel or the wheels of a vehicle,
modal or direct) a second solution is computed and compared:

- **exponential integrator and direct (Newmark) solver**: the same run at twice the step (every other step of the same path, so
  no new flexibilities: about half the solve's cost). Both integrators are second order, so the error of
  the run at h is estimated as |M_h - M_2h| / 3 (Richardson) for every zone maximum (contact force,
  sigma_A, sigma_B, sigma_C). Above :data:`MAX_STEP_ERROR` of the maximum: a warning naming
  ``solver.time_step``, with the estimate.
- **LSODA**: the exponential integrator on the same time grid (an independent second solver). If a
  zone maximum differs by more than :data:`MAX_SOLVER_DIFFERENCE`: a warning naming ``solver.rtol`` and
  ``solver.atol``.

After a modal run with the residual terms, :func:`check_mode_band` checks the mode band twice: the response of the
modes beyond the band that the residual terms leave out (the next terms of their receptance, no new modes), and
the same run on the lower 0.8 of the band. Above :data:`MAX_BAND_CHANGE`: a warning naming
``solver.n_modes`` / ``solver.max_frequency``. The checks run on copies of the solver: the run's numbers are untouched.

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

from railtrack.dynamics.guards import NumericalGuardError, RailtrackAccuracyWarning, warn_accuracy
from railtrack.model.responses import STRESSES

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
BAND_CHECK_FRACTION = 0.8
#: relative change of a zone maximum when the top of the band is dropped: warn above
MAX_BAND_CHANGE = 0.01


def _warn(message):
    warn_accuracy(message, stacklevel=5)  # the frame of the run that asked for the check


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


def _second_solution(solver, stride: int, basis=None):
    """The same solver over every ``stride``-th step of its path; LSODA's second solution is the exponential
    integrator on the same grid. The flexibilities and modes are the run's own (no new set-up), or ``basis``
    (a reduced band of the run's modes: :func:`check_mode_band`), whose coupled wheel-track model is first put
    through the run's own step guard (NumericalGuardError if it is unstable: its run would be garbage)."""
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
    if basis is not None:
        comp.use_basis(basis)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RailtrackAccuracyWarning)
            comp.guard()  # the solver's own step guard, for the reduced band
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
    # the band check compares a reduced band with these on the same grid (_check_band_top)
    solver.second_stress_maxima = (1 if lsoda else 2, {k: v for k, v in other.items() if k in STRESSES})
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


def _stress_zone_maxima(result, extra=None) -> dict:
    """Zone maxima of the bending stresses (sigma_A, sigma_B, sigma_C; not the pad force, whose series through
    the stiff pad converges too slowly to judge it: 1.2 % estimated, 0.1 % true on the centre-point track), of
    ``result.histories`` (+ ``extra`` histories of the same shape)."""
    from railtrack.dynamics.stresses import section_columns, zone, zone_histories
    from railtrack.model.responses import RESPONSES

    _, _, in_zone = zone(result)
    out = {}
    for name, (idx, arr) in zone_histories(result).items():
        if name not in STRESSES:
            continue
        if extra is not None:
            arr = arr + extra[name][:, section_columns(result, RESPONSES[name].dimension, idx)]
        out[name] = float(np.max(arr[in_zone]))
    return out


def check_mode_band(solver, result) -> dict:
    """Two a-posteriori checks of the mode band; warn above :data:`MAX_BAND_CHANGE` naming ``solver.n_modes`` /
    ``solver.max_frequency`` and a value to use.

    - **beyond the band**: the response of the modes beyond the band that the residual terms (quasi-static)
      leave out, from the next two terms of their receptance (:func:`beyond_band_stresses`; no modes beyond the
      band needed, a few solves with the factorised K): the change of each stress's zone maximum;
    - **top of the band**: the same run on the modes below
      :data:`BAND_CHECK_FRACTION` of the band's top, their residual terms recomputed: the change of each zone
      maximum. A track's modes come in clusters (the sleepers' bending modes), so a cluster at the top of the
      band that the quasi-static residual cannot stand for shows here and not in the series.

    Measured against the direct solver (no truncation) on a 12-bay soft-centre track (docs/guards.md): sigma_B
    off by 1.3 % at 30 pairs (beyond the band: 2.5 %) and 1.0 % at 40 (top of the band: 3.3 %); 0.45 % at 80
    pairs (0.38 % and 0.44 %: quiet); a bogie on 40 pairs (sigma_B 2.6 % low): 9.2 % and 2.0 %.
    """
    t0 = time.perf_counter()
    s = solver.model.solver
    first = _stress_zone_maxima(result)
    if not s.residual:  # the kept modes alone: the truncation warning of the run says more (run.py)
        return {}
    beyond = _stress_zone_maxima(result, beyond_band_stresses(solver, result))
    change = {k: abs(beyond[k] - first[k]) / max(abs(first[k]), 1e-300) for k in first}
    worst = max(change, key=change.get)
    info = {"accuracy_beyond_band_change": change[worst], "accuracy_beyond_band_change_response": worst}
    f_top = float(solver.basis.frequencies.max())
    key = (
        f"solver.max_frequency (now {s.max_frequency:g} Hz; use {1.5 * s.max_frequency:.4g})"
        if s.max_frequency is not None
        else f"solver.n_modes (now {solver.basis.n_pairs:g} pairs; use {math.ceil(1.5 * s.n_modes)})"
    )
    if change[worst] > MAX_BAND_CHANGE or not math.isfinite(change[worst]):
        _warn(
            f"the mode band (to {f_top:.4g} Hz) may truncate the response: the modes beyond it respond dynamically, "
            f"not only quasi-statically as the residual terms take them; their next terms change the zone maximum "
            f"of {worst} by {100 * change[worst]:.3g} % ({beyond[worst]:.6g} against {first[worst]:.6g}), more than "
            f"{100 * MAX_BAND_CHANGE:g} %; widen the band: {key}, and compare"
        )
    reduced = _reduced_band(solver.basis, BAND_CHECK_FRACTION) if hasattr(solver, "use_basis") else None
    if reduced is not None:
        info.update(_check_band_top(solver, result, reduced, first, key))
    info["accuracy_band_time"] = time.perf_counter() - t0
    return info


def _check_band_top(solver, result, reduced, first, key) -> dict:
    """The run again on the ``reduced`` band (:func:`check_mode_band`), compared with the run's maxima ``first``.

    It runs on the grid of the second solution (twice the step; LSODA: the exponential integrator on the run's
    grid) and is compared with it, so that the step error cancels and it costs half a run; without a second
    solution (refused at twice the step) on the run's own grid."""
    stride, second = getattr(solver, "second_stress_maxima", (1, None))
    if second is not None:
        first = second
    f_check = float(reduced.frequencies.max())
    try:
        other = _second_solution(solver, stride, basis=reduced)
    except NumericalGuardError as exc:  # the reduced band is unstable with this wheel: no comparison to make
        return {
            "accuracy_band_top_change": math.nan,
            "accuracy_band_top_change_response": f"not checked: the band to {f_check:.4g} Hz is refused ({exc})",
            "accuracy_band_check_frequency": f_check,
        }
    other.sections = result.sections
    other = _stress_zone_maxima(other)
    diff = {k: abs(first[k] - other[k]) / max(abs(first[k]), 1e-300) for k in first}
    worst = max(diff, key=diff.get)
    f_top = float(solver.basis.frequencies.max())
    if diff[worst] > MAX_BAND_CHANGE or not math.isfinite(diff[worst]):
        _warn(
            f"the mode band may truncate the response: dropping its top ({f_check:.4g} to {f_top:.4g} Hz) changes "
            f"the zone maximum of {worst} by {100 * diff[worst]:.3g} % ({other[worst]:.6g} against "
            f"{first[worst]:.6g}), more than {100 * MAX_BAND_CHANGE:g} %; widen the band: {key}, and compare"
        )
    return {
        "accuracy_band_top_change": diff[worst],
        "accuracy_band_top_change_response": worst,
        "accuracy_band_check_frequency": f_check,
    }


def _beyond_band(solver, op, KD):
    """(A1, A2), each (n_dof, n_sec): the stresses of the modes beyond the band that the residual terms leave
    out are A1^T p' + A2^T p'' for the wheel load p(t) on the DOFs; ``op`` the stress rows (D, V), ``KD`` = K^-1 D^T.

    The receptance H(s) = sum_all weight phi phi^T / (a (s - lam)) expands about s = 0 as
    -sum phi phi^T / (a lam) - s sum phi phi^T / (a lam^2) - s^2 sum phi phi^T / (a lam^3), and exactly as
    K^-1 - s K^-1 C K^-1 + s^2 (K^-1 C K^-1 C K^-1 - K^-1 M K^-1): the sums over all modes are known without
    the modes. With G_res (the residual flexibility), R1 = K^-1 C K^-1 - sum_kept phi phi^T / (a lam^2) and
    R2 = K^-1 M K^-1 - K^-1 C K^-1 C K^-1 - sum_kept phi phi^T / (a lam^3), the modes beyond the band respond
    u = G_res p - R1 p' - R2 p'' + ..., u' = G_res p' - R1 p'' + ...; the run keeps D G_res p, so
    A1 = -R1 D^T + G_res V^T and A2 = -R2 D^T - R1 V^T.
    """
    track, mb = solver.track, solver.basis
    solve = track.K_factor.solve

    def kept(X, power):  # sum_kept weight Re(phi phi^T X / (a lam^power))
        return ((mb.phi * (mb.weight / (mb.a * mb.lam**power))) @ (mb.phi.T @ X)).real

    def flexibilities(X, KX):  # G_res X, R1 X, R2 X for X (n_dof, n_sec) with KX = K^-1 X
        CKX = solve(track.C @ KX)
        R1 = CKX - kept(X, 2)
        R2 = solve(track.M @ KX) - solve(track.C @ CKX) - kept(X, 3)
        return KX + kept(X, 1), R1, R2

    _, R1D, R2D = flexibilities(op.D.T.toarray(), KD)
    A1, A2 = -R1D, -R2D
    if op.V.nnz:
        VT = op.V.T.toarray()
        G_V, R1V, _ = flexibilities(VT, solve(VT))
        A1, A2 = A1 + G_V, A2 - R1V
    return A1, A2


def beyond_band_stresses(solver, result) -> dict:
    """The bending stresses of the modes beyond the band that the residual terms leave out: -D (R1 p' + R2 p'')
    (:func:`_beyond_band`) with the wheel loads p(t) = N(X(t)) F(t) of every wheel, histories like the run's."""
    from railtrack.dynamics.stresses import section_histories

    h = solver.path.dt
    wheel_paths = getattr(solver.path, "paths", [solver.path])
    forces = result.contact_force[:, None] if result.vehicle is None else result.vehicle["contact_force"]
    out = {}
    for name, op in solver.ops.items():
        if name.partition(":")[0] not in STRESSES:
            continue
        A1, A2 = _beyond_band(solver, op, solver.flex.Kinv_DT[name])
        e = 0.0
        for i, path in enumerate(wheel_paths):
            F = forces[:, i]
            dF = np.gradient(F, h)
            d2F = np.gradient(dF, h)
            v = np.gradient(path.x, h)  # the speed, 0 once the wheel stands at its exit

            def along(X, shape):
                return np.einsum("kjs,kj->ks", X[path.dofs], shape)

            # p' = v N' F + N F', p'' = v^2 N'' F + 2 v N' F' + N F''
            e = e + (v * F)[:, None] * along(A1, path.dN) + dF[:, None] * along(A1, path.N)
            e = e + (v * v * F)[:, None] * along(A2, path.d2N)
            e = e + (2 * v * dF)[:, None] * along(A2, path.dN) + d2F[:, None] * along(A2, path.N)
        out[name] = e
    if result.vehicle is None:
        side = solver.flex.side
    else:
        from railtrack.dynamics.vehicle import _rail_side

        side = _rail_side(solver.track, solver.path, solver.flex.bays)
    return section_histories(out, side)
