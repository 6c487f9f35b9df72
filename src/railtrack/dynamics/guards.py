"""Numerical guards of one run: stability and accuracy limits measured, recorded, enforced.

A printed stress must be right within a stated tolerance or come with a warning or an
error saying why. :func:`railtrack.dynamics.run.simulate` calls :func:`check_path` (step
against the contact, the irregularity and the rail mesh) and :func:`check_modal_step`
(coupled model, step stability, mode band, plausibility) before the time integration and
:func:`check_result` after it (NaN/inf, plausibility; the static check of the modes runs before it). Every measured figure lands in ``result.info`` and so
in the NetCDF attributes (``info_guard_*``). ``docs/guards.md`` lists the criteria.

Stability of the modal exponential integrator
---------------------------------------------
The modes are propagated exactly, but the contact force enters each step as a
first-order hold and the wheel is integrated by the trapezoidal rule, with the force at
the new step solved implicitly against the modal compliance over the step. With a stiff
contact and a coarse step this coupling is unstable. For a contact linearised at the
static load (Hertz: k = 1.5 C_H^(2/3) F_0^(1/3); linear: k_c; rigid: infinite) and the
wheel frozen at one position, one step is a linear map of the state
[Re z, Im z, x_a, x_a', F]; its spectral radius rho(h) is the amplification per step.
The run is refused when rho > 1 + 1e-9 at the worst of a few positions in a bay (the
limit is found by bisection and named in the message).

Stability of the coupled model
------------------------------
The wheel on the truncated modal track (kept modes + static residual flexibility) through
the contact spring has continuous-time eigenvalues mu. A stiff contact or a light wheel
whose resonance lies near or beyond the kept modes, or a run without residual terms, can
make some grow (Re mu > 0): the run then diverges whatever the step. Refused when that
holds at most sampled wheel positions.

Accuracy
--------
The step must resolve the resonance of the wheel on the contact spring and the shortest
irregularity wavelength passed at speed v; the wheel must not jump over rail elements;
the kept mode band must reach above the wheel-on-track resonance and the sleeper-passing
frequency v/S; the static start must match the full stiffness matrix.
"""

from __future__ import annotations

import contextlib
import math
import warnings

import numpy as np

from railtrack.dynamics.contact import contact_stiffness  # linearised at F0 (Hertz, linear k_c, rigid inf)
from railtrack.dynamics.step_map import (
    coupled_eigenvalues_along,
    exponential_step_matrix,
    spectral_radius,
    step_spectral_radii,
)
from railtrack.errors import ModelError


class RailtrackAccuracyWarning(UserWarning):
    """A run whose numbers may be off by more than the stated tolerance (the message says why)."""


class NumericalGuardError(ModelError):
    """A run refused by a numerical guard (unstable step, NaN/inf history, implausible result)."""


#: spectral radius of one step above which the modal exponential integrator is unstable
STABILITY_TOLERANCE = 1e-9
#: time steps per period of the wheel-on-contact resonance: warn below (period error ~5 %, (omega h)^2 / 12 of
#: the trapezoidal rule); a warning only, a smooth wheel hardly excites that resonance
MIN_STEPS_PER_PERIOD = 8.0
#: time steps per shortest irregularity wavelength (wavelength / v): warn below
MIN_STEPS_PER_WAVELENGTH = 10.0
#: wheel travel per step / rail element length: refuse above the first, warn above the second
MAX_TRAVEL_PER_ELEMENT = (0.5, 0.25)
#: highest kept mode / max(wheel-on-track resonance, v/S): warn below
MIN_MODE_BAND_RATIO = 3.0
#: static wheel displacement at the start vs the exact K^-1 solution: warn above (relative)
MAX_STATIC_ERROR = 0.02
#: static wheel displacement / rail height: refuse above (small-deflection theory, linear track)
MAX_DEFLECTION_PER_RAIL_HEIGHT = 0.1
#: wheel positions along the path at which the coupled wheel-track eigenvalues are computed
N_PATH_SAMPLES = 10
#: an eigenvalue with Re(mu) > GROWTH_TOLERANCE |mu|max grows (below: round-off)
GROWTH_TOLERANCE = 1e-6
#: refuse when the coupled model is unstable at more than the first fraction of the sampled positions, warn
#: above the second (an isolated position, e.g. the entry next to the clamped end, grows only briefly)
MAX_UNSTABLE_FRACTION = (0.5, 0.2)
#: lightly damped: coupled eigenvalues with a damping ratio below this count as resonances
MAX_RESONANCE_DAMPING = 0.7


def warn_accuracy(message: str, stacklevel: int = 3):
    """A RailtrackAccuracyWarning pointing at the caller of the check (``stacklevel`` frames up)."""
    warnings.warn(message, RailtrackAccuracyWarning, stacklevel=stacklevel)


@contextlib.contextmanager
def recorded_accuracy_warnings(messages: list):
    """Append the text of every RailtrackAccuracyWarning raised inside to ``messages``, and still issue it.

    Kept whatever the caller's filters; issued again when the block ends under those filters (so an "error"
    filter turns it into an exception then, after the run, not at the check).

    So a run's result carries the accuracy warnings it was given (``info["accuracy_warnings"]``, in its NetCDF
    file and the study's tables), not only the terminal or the job log that showed them.
    """
    caught = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RailtrackAccuracyWarning)  # kept even where the caller ignores them
            yield messages
    finally:  # issued again under the caller's filters (shown, ignored, or errors), also when the run failed
        for w in caught:
            if issubclass(w.category, RailtrackAccuracyWarning):
                messages.append(str(w.message))
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)


def _probe_steps(path, spacing, n_probe=3):
    """Steps with the wheel at a few positions across one sleeper bay in the middle of its path."""
    targets = 0.5 * (path.x[0] + path.x[-1]) + np.linspace(0.0, spacing, n_probe, endpoint=False)
    return np.unique(np.clip(np.searchsorted(path.x, targets), 0, len(path.x) - 1))


def stability_limit(step_radius, h, h_min=1e-9):
    """Largest step <= h with step_radius(step) <= 1 + tolerance (bisection in log h); h if stable."""
    if step_radius(h) <= 1.0 + STABILITY_TOLERANCE:
        return h
    lo, hi = h_min, h
    if step_radius(lo) > 1.0 + STABILITY_TOLERANCE:
        return 0.0
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if step_radius(mid) <= 1.0 + STABILITY_TOLERANCE:
            lo = mid
        else:
            hi = mid
        if hi / lo < 1.001:
            break
    return lo


# ----------------------------------------------------------------------------------- before the run
def check_modal_step(solver) -> dict:
    """Stability and accuracy of the modal solver's step (``solvers.ModalSolver``).

    Returns the measured figures for ``info``; raises :class:`NumericalGuardError` for an
    unstable coupled model or an unstable step of the exponential integrator.
    """
    mb, path, model = solver.basis, solver.path, solver.model
    w, s = model.wheel, model.solver
    k = contact_stiffness(w)
    steps = _probe_steps(path, solver.track.spacing)
    f_top = float(mb.frequencies.max())
    info = {"guard_contact_stiffness": k, "guard_top_mode_frequency": f_top}
    samples = np.unique(np.linspace(0, len(path.x) - 1, N_PATH_SAMPLES).astype(int))
    vec = {j: solver.vectors(j, j + 1) for j in np.union1d(steps, samples)}  # g, c, d of one step each
    g, c = ({j: v[i][0] for j, v in vec.items()} for i in (0, 1))
    flex = max(float((c[j] @ (-g[j] / mb.lam)).real + solver.g_res[j]) for j in steps)
    check_static_flexibility(solver, steps, g, c, info)
    check_deflection(
        model, (flex + (0.0 if math.isinf(k) else 1.0 / k)) * w.static_load, solver.track.rail.height, info
    )
    growth, f_res, unstable, f_grow = [], 0.0, 0, []
    G, C = np.array([g[j] for j in samples]), np.array([c[j] for j in samples])
    for mu in coupled_eigenvalues_along(mb.lam, G, C, solver.g_res[samples], w.mass, k):
        mu = mu[np.abs(mu) > 0]
        light = -mu.real / np.abs(mu) < MAX_RESONANCE_DAMPING
        growth.append(float(mu.real.max()))
        f_grow.append(float(abs(mu[np.argmax(mu.real)].imag)) / (2 * math.pi))
        unstable += growth[-1] > GROWTH_TOLERANCE * float(np.abs(mu).max())
        f_res = max(f_res, float(np.abs(mu[light]).max() / (2 * math.pi)) if light.any() else 0.0)
    info["guard_coupled_resonance"] = f_res
    info["guard_coupled_growth_rate"] = max(growth)
    info["guard_coupled_unstable_fraction"] = fraction = unstable / len(samples)
    f_wc = wheel_contact_resonance(model, k)
    where = f"at {100 * fraction:.0f} % of the wheel positions sampled"
    reason = (
        f"the wheel on the modal track is unstable {where} "
        f"(an eigenvalue of the coupled model grows at up to {max(growth):.3g} 1/s): the resonance of wheel.mass = "
        f"{w.mass:g} kg on the contact ({k:.3g} N/m at F0, {f_wc:.4g} Hz) is too close to or beyond the kept "
        f"modes (up to {f_top:.4g} Hz, solver.n_modes = {s.n_modes}), where the track is only its static "
        f"residual flexibility"
    )
    advice = "raise solver.n_modes (or solver.max_frequency) or use solver.method = direct"
    if math.isinf(k) and unstable:  # rigid contact: its own band and reason
        info.update(check_rigid_contact(model, mb, growth, f_grow, f_top, fraction))
    elif fraction > MAX_UNSTABLE_FRACTION[0]:
        raise NumericalGuardError(f"{reason}; {advice}")
    elif fraction > MAX_UNSTABLE_FRACTION[1]:
        warn_accuracy(
            f"{reason}; the growth is local, the results may still hold: compare with solver.method = direct or {advice}"
        )
    if s.integrator == "exponential":
        accel = solver.accel_form

        def radii(h, js):
            """Step amplification at the steps js: structured; the acceleration form (rare) dense."""
            if not accel:
                G, C = np.array([g[j] for j in js]), np.array([c[j] for j in js])
                return step_spectral_radii(mb.lam, G, C, solver.g_res[js], w.mass, k, h)
            return [
                spectral_radius(
                    exponential_step_matrix(mb.lam, g[j], c[j], solver.g_res[j], w.mass, k, h, (vec[j][2][0], w.mass))
                )
                for j in js
            ]

        h = path.dt
        rho = float(np.max(radii(h, steps)))
        info["guard_step_amplification"] = rho
        if rho > 1.0 + STABILITY_TOLERANCE:
            limit = min(stability_limit(lambda hh, j=j: float(radii(hh, [j])[0]), h) for j in steps)
            if limit == 0.0:
                raise NumericalGuardError(
                    f"{reason.replace(where, 'in the middle of its path')} and the modal "
                    f"exponential step amplifies by 1 + {rho - 1:.2g} at any step; {advice}"
                )
            raise NumericalGuardError(
                f"solver.time_step = {s.time_step:g} s is beyond the stability limit {limit:.3g} s of the modal "
                f"exponential integrator for this contact (stiffness {k:.3g} N/m linearised at F0), wheel mass "
                f"{w.mass:g} kg and {mb.n_pairs:g} mode pairs: one step amplifies by 1 + {rho - 1:.2g}; use "
                f"solver.time_step <= {0.9 * limit:.3g} s (or solver.method = direct)"
            )
    check_mode_band(model, path, info, f_top, flex + (0.0 if math.isinf(k) else 1.0 / k), k)
    return info


#: a rigid contact is refused when its coupled model grows at this fraction of the sampled positions or more
#: (the general guard refuses above MAX_UNSTABLE_FRACTION[0]; 170 pairs on the centre-point track grew at exactly
#: half and rang at 1.6 kHz, 160 pairs on 25 bays grew at a fifth and converged within 0.5 % / 2 %)
MAX_RIGID_UNSTABLE_FRACTION = 0.5


def check_rigid_contact(model, mb, growth, f_grow, f_top, fraction) -> dict:
    """Refuse a rigid contact whose coupled model grows along much of the path; warn where it grows at all
    (docs/transient-and-paper-mode.md).

    A wheel rigidly attached to a passive track cannot gain energy: the full finite-element track with the
    wheel mass attached at the contact is stable at every position (``tests/dynamics/test_rigid_contact.py``).
    The growth comes from the formulation: the kept complex modes plus their *static* residual flexibility
    stand for the truncated modes also near and above the top of the kept band, where those are not
    quasi-static, and the rigid constraint puts the whole wheel mass there. With a contact spring (Hertz)
    the wheel is isolated from that band; with a rigid contact it is not.
    """
    worst = int(np.argmax(growth))
    s = model.solver
    what = (
        f"wheel.contact = rigid with solver.n_modes = {s.n_modes} ({mb.n_pairs:g} pairs, up to {f_top:.4g} Hz): the "
        f"wheel attached to the kept modes and their static residual flexibility is unstable, an eigenvalue near "
        f"{f_grow[worst]:.4g} Hz growing at up to {growth[worst]:.3g} 1/s at {100 * fraction:.0f} % of the sampled "
        "wheel positions. This is the truncated formulation, not the track (the full finite-element track with the "
        "wheel attached is stable): the static residual cannot stand for the truncated modes at that frequency"
    )
    advice = (
        "rigid contact holds only at mode counts where this coupled model grows nowhere or at few positions "
        "(on the 36-bay centre-point track 116 pairs, not 140 or 170); use wheel.contact = hertz (within 1 % of "
        "rigid where both hold) or another solver.n_modes, checked with `railtrack check`"
    )
    if fraction >= MAX_RIGID_UNSTABLE_FRACTION:
        raise NumericalGuardError(f"{what}, so the run would ring or diverge; {advice}")
    warn_accuracy(f"{what}; the growth is local here and the maxima may hold, but {advice}")
    return {"guard_rigid_growth_frequency": f_grow[worst]}


def check_path(model, path) -> dict:
    """Before any solver work, for both methods: the step against the contact, the irregularity and the rail mesh.

    (The direct solver, Newmark average acceleration, is unconditionally stable: these are its only step limits.)
    """
    k = contact_stiffness(model.wheel)
    info = {"guard_contact_stiffness": k}
    check_load_ramp(model)
    check_step_accuracy(model, path, k, info)
    check_excitation_reaches(model, path)  # a dip or profile the wheel never meets is refused
    return info


def check_excitation_reaches(model, path) -> None:
    """Refuse an irregularity (dip, random profile, profile file) that is zero all along the wheel's path."""
    from railtrack.dynamics.irregularity import rail_profile

    irr = model.irregularity
    if irr.kind == "none":
        return
    if np.any(np.asarray(rail_profile(model, path.x)) != 0.0):
        return
    where = f"the wheel runs from x = {path.x[0]:.4g} to {path.x[-1]:.4g} m (wheel.entry_bay..wheel.exit_bay)"
    if irr.kind == "sinusoidal":
        if irr.amplitude == 0.0:
            return  # a zero dip is the default smooth rail
        detail = (
            f"the dip of irregularity.start = {irr.start:g} m, {irr.n_wavelengths} x irregularity.wavelength = "
            f"{irr.wavelength:g} m, lies outside it"
        )
    elif irr.kind == "profile":
        detail = f"the profile of irregularity.file = {irr.file} is zero (or undefined) there"
    else:
        detail = "the random profile is zero there"
    raise ModelError(
        f"irregularity.kind = {irr.kind}: {detail}; {where}, so the run would be that of a smooth rail: move the "
        "irregularity onto the path or set irregularity.kind = none"
    )


def check_load_ramp(model):
    """The wheel load ramp (``solver.start: ramp``) must be complete before the evaluated zone.

    Checked for every run rather than in the model validation: a track model that is only
    assembled (statics, modes, receptance) has no wheel path to ramp along.
    """
    w, e = model.wheel, model.evaluation
    sv = model.solver
    if sv.start == "ramp" and w.entry_bay + sv.ramp_length > e.first_sleeper - 1:
        raise ModelError(
            f"solver.ramp_length = {sv.ramp_length:g} bays: the wheel load ramp from wheel.entry_bay = {w.entry_bay:g} "
            f"must end before the evaluated zone (evaluation.first_sleeper = {e.first_sleeper}, i.e. by bay "
            f"{e.first_sleeper - 1}), or the zone sees a partly applied load; shorten the ramp, move the zone, "
            f"lengthen the track (track.n_bays) or use solver.start = moving or rest"
        )


def wheel_contact_resonance(model, k) -> float:
    """Resonance [Hz] of the wheel mass on the contact stiffness k against a rigid rail (0: rigid contact)."""
    return 0.0 if math.isinf(k) else math.sqrt(k / model.wheel.mass) / (2 * math.pi)


def contact_step_limit(f_wc: float) -> float:
    """Largest step [s] with ``MIN_STEPS_PER_PERIOD`` steps per period of the wheel-on-contact resonance
    ``f_wc`` [Hz] (inf for a rigid contact, ``f_wc`` = 0)."""
    return 1.0 / (MIN_STEPS_PER_PERIOD * f_wc) if f_wc > 0 else math.inf


def travel_step_limit(model, speed: float, travel: float = MAX_TRAVEL_PER_ELEMENT[0]) -> float:
    """Largest step [s] that moves the wheel at ``speed`` [m/s] at most ``travel`` rail elements per step."""
    return travel * (model.track.sleeper_spacing / model.track.rail.elements_per_bay) / speed


def check_step_accuracy(model, path, k, info):
    """Steps per period of the wheel-on-contact resonance and per irregularity wavelength; travel per step."""
    h, v = path.dt, path.speed
    s = model.solver
    lsoda = s.method == "modal" and s.integrator == "lsoda"  # LSODA picks its own steps
    f_wc = wheel_contact_resonance(model, k)
    info["guard_wheel_contact_resonance"] = f_wc
    if f_wc > 0:
        n_per = 1.0 / (f_wc * h)
        info["guard_steps_per_contact_period"] = n_per
        advice = f"use solver.time_step <= {contact_step_limit(f_wc):.3g} s"
        if not lsoda and n_per < MIN_STEPS_PER_PERIOD:
            warn_accuracy(
                f"solver.time_step = {s.time_step:g} s gives {n_per:.3g} steps per period of the wheel-on-contact "
                f"resonance ({f_wc:.4g} Hz); below {MIN_STEPS_PER_PERIOD:g} its period is off by more than 5 % and "
                f"the contact force by up to several per cent: {advice}"
            )
    wl = shortest_irregularity_wavelength(model)
    if wl is not None and not lsoda:
        n_wl = wl / (v * h)
        info["guard_steps_per_irregularity_wavelength"] = n_wl
        if n_wl < MIN_STEPS_PER_WAVELENGTH:
            warn_accuracy(
                f"solver.time_step = {s.time_step:g} s: the shortest irregularity wavelength {wl:g} m passes in "
                f"{n_wl:.3g} steps at wheel.speed = {v:g} m/s (at least {MIN_STEPS_PER_WAVELENGTH:g} needed)"
            )
    S = model.track.sleeper_spacing
    le = S / model.track.rail.elements_per_bay
    travel = v * h / le
    info["guard_travel_per_rail_element"] = travel
    advice = f"use solver.time_step <= {travel_step_limit(model, v, MAX_TRAVEL_PER_ELEMENT[1]):.3g} s"
    if travel > MAX_TRAVEL_PER_ELEMENT[0]:
        raise NumericalGuardError(
            f"solver.time_step = {s.time_step:g} s at wheel.speed = {v:g} m/s moves the wheel {v * h:.3g} m per "
            f"step, {travel:.3g} rail elements ({le:.3g} m each, sleeper spacing {S:g} m); at most "
            f"{MAX_TRAVEL_PER_ELEMENT[0]:g} resolves the pad passages: {advice}"
        )
    if travel > MAX_TRAVEL_PER_ELEMENT[1]:
        warn_accuracy(
            f"solver.time_step = {s.time_step:g} s at wheel.speed = {v:g} m/s moves the wheel {travel:.2g} rail "
            f"elements per step (at most {MAX_TRAVEL_PER_ELEMENT[1]:g} keeps sigma_C within 1 %): {advice}"
        )


def shortest_irregularity_wavelength(model):
    """Shortest wavelength [m] of the rail irregularity or wheel flat, None for a smooth wheel and rail."""
    irr, w = model.irregularity, model.wheel
    out = []
    if irr.kind == "sinusoidal" and irr.amplitude > 0:
        out.append(irr.wavelength)
    if irr.kind == "random":
        out.append(irr.min_wavelength)
    if w.flat_length > 0:
        out.append(w.flat_length)
    return min(out) if out else None


def check_mode_band(model, path, info, f_top, x_static, k):
    """The kept modes must reach above the wheel-on-track resonance and the sleeper-passing frequency v/S.

    ``x_static``: static flexibility [m/N] of track and contact under the wheel.
    """
    w = model.wheel
    f_wheel_track = math.sqrt(1.0 / (x_static * w.mass)) / (2 * math.pi)
    f_pass = path.speed / model.track.sleeper_spacing
    info["guard_wheel_track_resonance"] = f_wheel_track
    info["guard_sleeper_passing_frequency"] = f_pass
    info["guard_mode_band_ratio"] = ratio = f_top / max(f_wheel_track, f_pass)
    if ratio < MIN_MODE_BAND_RATIO:
        needed = MIN_MODE_BAND_RATIO * max(f_wheel_track, f_pass)
        f_max = model.solver.max_frequency
        advice = (
            f"raise solver.n_modes (now {model.solver.n_modes}) or set solver.max_frequency >= {needed:.4g}"
            if f_max is None
            else f"raise solver.max_frequency (now {f_max:g} Hz, with no mode between {f_top:.4g} Hz and it) until "
            f"the kept modes reach {needed:.4g} Hz"
        )
        warn_accuracy(
            f"the kept modes reach {f_top:.4g} Hz, only {ratio:.2g} times the larger of the wheel-on-track resonance "
            f"({f_wheel_track:.4g} Hz) and the sleeper-passing frequency v/S ({f_pass:.4g} Hz); at least "
            f"{MIN_MODE_BAND_RATIO:g} times is needed for the maxima to be within a few per cent: {advice}"
        )
    f_wc = wheel_contact_resonance(model, k)
    if f_wc > f_top:
        warn_accuracy(
            f"the resonance of wheel.mass = {w.mass:g} kg on the contact ({f_wc:.4g} Hz) lies above the kept modes "
            f"(up to {f_top:.4g} Hz), where the track is only its static residual flexibility: raise solver.n_modes "
            f"or solver.max_frequency above {f_wc:.4g} Hz"
        )


# ----------------------------------------------------------------------------------- after the run
#: the wheel's histories of a result (its section histories are in ``result.histories``)
WHEEL_HISTORIES = ("wheel_displacement", "rail_displacement", "contact_force")


def check_finite(result):
    """Every history finite: else refuse, naming the history, the first bad step and the time."""
    histories = {name: getattr(result, name) for name in WHEEL_HISTORIES} | result.histories
    for static, (name, arr) in [(False, h) for h in histories.items()] + [(True, h) for h in result.static.items()]:
        bad = ~np.isfinite(arr)
        if bad.any():
            k = int(np.flatnonzero(bad.reshape(len(arr), -1).any(axis=1))[0])
            where = "static reference " if static else ""
            raise NumericalGuardError(
                f"{where}{name} is not finite (NaN or inf) from step {k} (t = {result.time[k]:.6g} s, wheel at "
                f"x = {result.wheel_position[k]:.4g} m): the time integration diverged or an input overflowed "
                f"(solver.time_step = {result.model.solver.time_step:g} s, solver.method = "
                f"{result.model.solver.method})"
            )


def check_deflection(model, x_max, height, info):
    """Plausibility: the static wheel displacement must be small against the rail height (linear track theory)."""
    info["guard_static_deflection"] = x_max
    if x_max > MAX_DEFLECTION_PER_RAIL_HEIGHT * height:
        raise NumericalGuardError(
            f"the static wheel displacement reaches {x_max:.3g} m, more than {MAX_DEFLECTION_PER_RAIL_HEIGHT:g} x the "
            f"rail height ({height:g} m): the linear small-deflection track model does not hold there; check "
            f"track.sleeper_spacing = {model.track.sleeper_spacing:g} m, the pad and ballast stiffnesses and "
            f"wheel.static_load = {model.wheel.static_load:g} N"
        )


def check_static_flexibility(solver, steps, g, c, info):
    """The static check: the kept modes plus the residual terms against K^-1 under the wheel.

    The static point flexibility of the modal model (sum of the kept modes' static
    contributions, plus the residual flexibility when ``solver.residual``) is compared with
    the one from the full stiffness matrix at the probe steps; the largest relative
    difference lands in ``info["guard_static_error"]``. It is round-off with the residual
    terms and the truncation error without them.
    """
    mb, flex, path = solver.basis, solver.flex, solver.path

    def exact(j):  # N^T K^-1 N + element flexibility at step j only
        return float(path.N[j] @ flex.Kinv_blocks[flex.step_elem[j]] @ path.N[j]) + path.g_elem[j]

    err = max(abs(float((c[j] @ (-g[j] / mb.lam)).real + solver.g_res[j]) - exact(j)) / abs(exact(j)) for j in steps)
    info["guard_static_error"] = err
    if err > MAX_STATIC_ERROR:
        warn_accuracy(
            f"the static wheel displacement with the kept modes is {100 * err:.2g} % off the one from the full "
            f"stiffness matrix (more than {100 * MAX_STATIC_ERROR:g} %): keep solver.residual = true or raise "
            f"solver.n_modes"
        )


def check_result(result):
    """After the run: finite histories and plausibility. Adds to ``result.info``."""
    check_finite(result)
    info, model = result.info, result.model
    check_deflection(model, float(np.max(np.abs(result.static["wheel_displacement"]))), result.track.rail.height, info)
    return info


def keep_first_steps(n: int, *objects):
    """Cut every per-step array (leading length = the path's steps) of ``objects`` to its first ``n`` rows."""
    n_full = len(objects[0].time)
    for obj in objects:
        for name, value in list(vars(obj).items()):
            if isinstance(value, np.ndarray) and value.ndim and value.shape[0] == n_full:
                setattr(obj, name, value[:n])
