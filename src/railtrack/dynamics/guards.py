"""Numerical guards of one run: stability and accuracy limits measured, recorded, enforced.

A printed stress must be right within a stated tolerance or come with a warning or an
error saying why. :func:`railtrack.dynamics.interaction.simulate` calls :func:`check_path` (step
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

import math
import warnings

import numpy as np

from railtrack.dynamics.resonance import (
    contact_stiffness,  # linearised at F0: Hertz 1.5 C_H^(2/3) F0^(1/3), linear k_c, rigid inf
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


def _warn(message: str):
    warnings.warn(message, RailtrackAccuracyWarning, stacklevel=3)


# ----------------------------------------------------------------------------------- modal step map
def _exponential_weights(lam, h):
    E = np.exp(lam * h)
    I0 = (E - 1.0) / lam
    I1 = (E - 1.0 - lam * h) / (lam * lam * h)
    return E, I0 - I1, I1


def exponential_step_matrix(lam, g, c, g_res, mass, k_contact, h, accel=None):
    """One step of the modal exponential integrator as a real matrix (wheel frozen at one position).

    State: [Re z (r), Im z (r), x_a, x_a', F] (the static load and the irregularity are
    affine terms and drop out). ``g``, ``c``: modal load per unit force and rail
    deflection weights at the position; ``g_res``: residual + element flexibility there.
    ``accel``: (d, Ma) of the rigid-contact acceleration form (paper eq. 6), state [z, F].
    """
    r = len(lam)
    E, W0, W1 = _exponential_weights(lam, h)
    a0, a1 = W0 * g, W1 * g
    n = 2 * r + 3
    S = np.eye(n)
    z = S[:r] + 1j * S[r : 2 * r]  # (r, n): each column a unit state
    x, v, f = S[2 * r], S[2 * r + 1], S[2 * r + 2]
    zE = E[:, None] * z + a0[:, None] * f
    if accel is not None:
        d, Ma = accel
        gain = 1.0 + Ma * (d @ a1 + c @ (lam * g)).real
        f_new = -Ma * (d @ zE).real / gain
        z_new = zE + a1[:, None] * f_new
        return np.vstack([z_new.real, z_new.imag, 0 * x, 0 * v, f_new])
    beta = h * h / (4.0 * mass)
    alpha = (c @ a1).real
    compliance = 0.0 if math.isinf(k_contact) else 1.0 / k_contact
    x_pred = x + h * v - beta * f
    f_new = (x_pred - (c @ zE).real) / (beta + alpha + g_res + compliance)
    z_new = zE + a1[:, None] * f_new
    x_new = x + h * v - beta * (f + f_new)
    v_new = v - 0.5 * h / mass * (f + f_new)
    return np.vstack([z_new.real, z_new.imag, x_new, v_new, f_new])


def spectral_radius(T) -> float:
    return float(np.abs(np.linalg.eigvals(T)).max())


def coupled_eigenvalues(lam, g, c, g_res, mass, k_contact):
    """Continuous-time eigenvalues [1/s] of the wheel on the modal track through the contact spring.

    z' = lam z + g F, x_a'' = -F / M, F = (x_a - Re(c z)) / (g_res + 1/k); rigid contact
    with no residual flexibility: the wheel mass adds to the rail (F = -M Re(c z)'').
    """
    r = len(lam)
    compliance = (0.0 if math.isinf(k_contact) else 1.0 / k_contact) + g_res
    if compliance <= 0.0:
        # rigid contact on the bare modes: (I + M g Re(c lam .)) z' = lam z, solved in real form
        L = np.block([[np.diag(lam.real), -np.diag(lam.imag)], [np.diag(lam.imag), np.diag(lam.real)]])
        cl = c * lam
        row = np.concatenate([cl.real, -cl.imag])
        G = np.concatenate([g.real, g.imag])
        A = np.eye(2 * r) + mass * np.outer(G, row)
        return np.linalg.eigvals(np.linalg.solve(A, L))
    n = 2 * r + 2
    A = np.zeros((n, n))
    A[:r, :r], A[:r, r : 2 * r] = np.diag(lam.real), -np.diag(lam.imag)
    A[r : 2 * r, :r], A[r : 2 * r, r : 2 * r] = np.diag(lam.imag), np.diag(lam.real)
    # F = (x - cr zr + ci zi) / compliance
    Frow = np.zeros(n)
    Frow[:r], Frow[r : 2 * r], Frow[2 * r] = -c.real, c.imag, 1.0
    Frow /= compliance
    A[:r] += np.outer(g.real, Frow)
    A[r : 2 * r] += np.outer(g.imag, Frow)
    A[2 * r, 2 * r + 1] = 1.0
    A[2 * r + 1] -= Frow / mass
    return np.linalg.eigvals(A)


# ------------------------------------------------------------------ structured eigenvalues (secular equation)
#: an approximate root is accepted when the disc that certainly holds it has at most this radius, relative to
#: |root| (a bound: n times the rounding of f times the product of distance ratios; the roots themselves agree
#: with dense eigenvalues to ~1e-13)
SECULAR_RTOL = 1e-8


def secular_roots(poles, residues, b1, b2, tol=1e-12, max_iter=30):
    """Roots of ``1 + sum_k [a_k / (s - p_k) + conj(a_k) / (s - conj(p_k))] + b1 / s + b2 / s^2 = 0``, certified.

    The eigenvalues of a diagonal-plus-rank-one matrix with conjugate pairs of poles (the kept modes) and a
    double pole at 0 (the wheel): for each of ``B`` problems (rows of ``residues``) the 2 (K + 1) roots, by the
    Aberth-Ehrlich iteration on the monic polynomial ``P(s) = s^2 prod_k (s - p_k)(s - conj p_k) f(s)``,
    started from the first-order root beside each pole and the quadratic of the double pole, first with its
    conjugate symmetry (one approximation per pair), then, where that fails (real roots), with every root
    on its own. O(K^2) per iteration instead of the O(K^3) of a dense eigen-solution.

    Every root is certified by the inclusion theorem for simultaneous approximations z_i of the n roots of a
    monic polynomial (Braess & Hadeler 1973): the discs ``|s - z_i| <= n |P(z_i)| / prod_{j != i} |z_i - z_j|``
    hold every root, and k of them disjoint from the rest hold exactly k. With |P(z_i)| bounded from above
    including the rounding of f, disjoint discs of radius <= ``SECULAR_RTOL |z_i|`` locate each root, none
    missed.

    Parameters
    ----------
    poles : ndarray, complex, shape (K,)
        One pole of each conjugate pair.
    residues : ndarray, complex, shape (B, K)
        a_k of each problem.
    b1, b2 : float or ndarray, shape (B,)
        Real coefficients of the double pole at 0.

    Returns
    -------
    roots : ndarray, complex, shape (B, 2 K + 2)
    ok : ndarray of bool, shape (B,)
        Problems whose roots are certified; the others (iteration not converged, overlapping or large discs)
        need another method.
    """
    p = np.asarray(poles, complex)
    a = np.atleast_2d(np.asarray(residues, complex))
    B, K = a.shape
    b1 = np.broadcast_to(np.asarray(b1, float), (B,))
    b2 = np.broadcast_to(np.asarray(b2, float), (B,))
    pp = np.concatenate([p, p.conj()])
    aa = np.concatenate([a, a.conj()], axis=1)  # (B, 2K)
    z = np.empty((B, K + 1), complex)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # first-order root beside pole k: s = p_k - a_k / (1 + the rest of f at p_k)
        gap = p[:, None] - pp[None, :]
        gap[np.arange(K), np.arange(K)] = np.inf
        rest = 1.0 + (aa[:, None, :] / gap[None]).sum(-1) + b1[:, None] / p + b2[:, None] / p**2
        z[:, :K] = p - a / rest
        # the pair from the double pole: R0 s^2 + b1 s + b2 = 0, R0 the regular part of f at 0
        R0 = 1.0 - (aa / pp).sum(1).real
        z[:, K] = (-b1 + np.sqrt((b1 * b1 - 4.0 * R0 * b2).astype(complex))) / (2.0 * R0)
        roots = np.concatenate([z, z.conj()], axis=1)
        ok = np.zeros(B, bool)
        for b in range(B):  # one problem at a time: its (K, 2K) arrays stay in the cache
            if not np.isfinite(z[b]).all():
                continue
            args = pp, aa[b], b1[b], b2[b]
            if _aberth(z[b], *args, tol, max_iter, mirror=True) and _certified(z[b], *args, mirror=True):
                roots[b], ok[b] = np.concatenate([z[b], z[b].conj()]), True
                continue
            # real roots (or a stalled pair): every root on its own, from the symmetric start nudged apart
            zb = roots[b] * (1.0 + 1e-7 * np.exp(1j * np.arange(2 * K + 2)))
            if _aberth(zb, *args, tol, 2 * max_iter, mirror=False) and _certified(zb, *args, mirror=False):
                roots[b], ok[b] = zb, True
    return roots, ok


def _approximations(z, mirror):
    return np.concatenate([z, z.conj()]) if mirror else z


def _aberth(z, pp, aa, b1, b2, tol, max_iter, mirror):
    """Aberth-Ehrlich iteration in place on the approximations z (``mirror``: with their conjugates); converged?"""
    active = np.arange(len(z))
    a1 = np.stack([aa, np.ones_like(aa)], axis=1)  # f and sum_k 1/(s - p_k) in one product
    for _ in range(max_iter):
        zi = z[active]
        R = np.reciprocal(zi[:, None] - pp[None, :])
        q = 1.0 / zi
        Ra = R @ a1
        f = 1.0 + Ra[:, 0] + (b1 + b2 * q) * q
        df = -((R * R) @ aa) - (b1 + 2.0 * b2 * q) * q * q
        Z = zi[:, None] - _approximations(z, mirror)[None, :]
        Z[np.arange(len(active)), active] = np.inf  # not itself
        step = 1.0 / (df / f + 2.0 * q + Ra[:, 1] - np.reciprocal(Z).sum(1))
        step[f == 0] = 0.0
        z[active] = zi - step
        active = active[~(np.abs(step) <= tol * np.abs(zi))]  # NaN stays active (and fails)
        if not len(active):
            return True
    return False


def _certified(z, pp, aa, b1, b2, mirror):
    """Inclusion discs of :func:`secular_roots` around the approximations: disjoint and small."""
    m = len(z)
    allz = _approximations(z, mirror)
    n = len(allz)
    R = 1.0 / (z[:, None] - pp[None, :])
    T = R * aa
    q = 1.0 / z
    f = 1.0 + T.sum(1) + (b1 + b2 * q) * q
    size = 1.0 + np.abs(T).sum(1) + np.abs(b1 * q) + np.abs(b2 * q * q)
    f_bound = np.abs(f) + 4.0 * n * np.finfo(float).eps * size  # |f| plus its rounding
    dist = np.abs(z[:, None] - allz[None, :])  # (m, n)
    dist[np.arange(m), np.arange(m)] = 1.0
    # log |P(z_i)| - log prod_{j != i} |z_i - z_j|, P = s^2 prod (s - p) f
    log_ratio = -np.log(np.abs(R)).sum(1) + 2.0 * np.log(np.abs(z)) - np.log(dist).sum(1)
    radius = 1.01 * n * f_bound * np.exp(log_ratio)
    dist[np.arange(m), np.arange(m)] = np.inf
    disjoint = (dist > radius[:, None] + _approximations(radius, mirror)[None, :]).all()
    return bool(disjoint and (radius <= SECULAR_RTOL * np.abs(z)).all())


def coupled_eigenvalues_along(lam, G, C, g_res, mass, k_contact):
    """:func:`coupled_eigenvalues` at several wheel positions (rows of G, C; g_res per position).

    Structured: the eigenvalues are the roots of the secular equation compliance + 1/(M s^2) + H(s) = 0,
    H(s) = sum_k [c_k g_k / (2 (s - lam_k)) + conj] the modal receptance under the wheel
    (:func:`secular_roots`, divided by the compliance). A position whose roots are not certified, and the rigid
    contact on the bare modes, get the dense eigenvalues.
    """
    compliance = (0.0 if math.isinf(k_contact) else 1.0 / k_contact) + np.asarray(g_res, float)
    out = [None] * len(compliance)
    soft = np.flatnonzero(compliance > 0.0)
    if len(soft):
        cs = compliance[soft]
        z, ok = secular_roots(lam, C[soft] * G[soft] / (2.0 * cs[:, None]), 0.0, 1.0 / (mass * cs))
        for i, j in enumerate(soft):
            if ok[i]:
                out[j] = z[i]
    for j, mu in enumerate(out):
        if mu is None:
            out[j] = coupled_eigenvalues(lam, G[j], C[j], g_res[j], mass, k_contact)
    return out


def step_spectral_radii(lam, G, C, g_res, mass, k_contact, h):
    """Spectral radius of :func:`exponential_step_matrix` at several wheel positions (displacement form).

    Its eigenvalues are 0 and the roots mu = 1 + nu of the secular equation (derived from the step: the force
    grows as mu per step, z = (a0 + a1 mu) F / (mu - E))
    ``den + (h^2 / M) (1/nu + 1/nu^2) + sum_k [q_k / (nu - e_k) + conj] = 0``, ``e_k = E_k - 1``,
    ``q_k = c_k (a0_k + E_k a1_k) / 2``, ``den`` the denominator of the step's force equation
    (:func:`secular_roots` in nu, which keeps the poles near 1 apart at small steps). Positions whose roots are
    not certified get the dense eigenvalues.
    """
    E, W0, W1 = _exponential_weights(lam, h)
    a0, a1 = W0 * G, W1 * G
    compliance = 0.0 if math.isinf(k_contact) else 1.0 / k_contact
    den = h * h / (4.0 * mass) + (C * a1).sum(1).real + np.asarray(g_res, float) + compliance
    b = h * h / (mass * den)
    nu, ok = secular_roots(np.expm1(lam * h), C * (a0 + E * a1) / (2.0 * den[:, None]), b, b)
    rho = np.abs(1.0 + nu).max(1)
    for j in np.flatnonzero(~ok):
        rho[j] = spectral_radius(exponential_step_matrix(lam, G[j], C[j], g_res[j], mass, k_contact, h))
    return rho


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
    """Stability and accuracy of the modal solver's step (``interaction._ModalSolver``).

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
        _warn(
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
    _warn(f"{what}; the growth is local here and the maxima may hold, but {advice}")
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
        advice = f"use solver.time_step <= {1.0 / (MIN_STEPS_PER_PERIOD * f_wc):.3g} s"
        if not lsoda and n_per < MIN_STEPS_PER_PERIOD:
            _warn(
                f"solver.time_step = {s.time_step:g} s gives {n_per:.3g} steps per period of the wheel-on-contact "
                f"resonance ({f_wc:.4g} Hz); below {MIN_STEPS_PER_PERIOD:g} its period is off by more than 5 % and "
                f"the contact force by up to several per cent: {advice}"
            )
    wl = shortest_irregularity_wavelength(model)
    if wl is not None and not lsoda:
        n_wl = wl / (v * h)
        info["guard_steps_per_irregularity_wavelength"] = n_wl
        if n_wl < MIN_STEPS_PER_WAVELENGTH:
            _warn(
                f"solver.time_step = {s.time_step:g} s: the shortest irregularity wavelength {wl:g} m passes in "
                f"{n_wl:.3g} steps at wheel.speed = {v:g} m/s (at least {MIN_STEPS_PER_WAVELENGTH:g} needed)"
            )
    S = model.track.sleeper_spacing
    le = S / model.track.rail.elements_per_bay
    travel = v * h / le
    info["guard_travel_per_rail_element"] = travel
    advice = f"use solver.time_step <= {MAX_TRAVEL_PER_ELEMENT[1] * le / v:.3g} s"
    if travel > MAX_TRAVEL_PER_ELEMENT[0]:
        raise NumericalGuardError(
            f"solver.time_step = {s.time_step:g} s at wheel.speed = {v:g} m/s moves the wheel {v * h:.3g} m per "
            f"step, {travel:.3g} rail elements ({le:.3g} m each, sleeper spacing {S:g} m); at most "
            f"{MAX_TRAVEL_PER_ELEMENT[0]:g} resolves the pad passages: {advice}"
        )
    if travel > MAX_TRAVEL_PER_ELEMENT[1]:
        _warn(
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
        _warn(
            f"the kept modes reach {f_top:.4g} Hz, only {ratio:.2g} times the larger of the wheel-on-track resonance "
            f"({f_wheel_track:.4g} Hz) and the sleeper-passing frequency v/S ({f_pass:.4g} Hz); at least "
            f"{MIN_MODE_BAND_RATIO:g} times is needed for the maxima to be within a few per cent: {advice}"
        )
    f_wc = wheel_contact_resonance(model, k)
    if f_wc > f_top:
        _warn(
            f"the resonance of wheel.mass = {w.mass:g} kg on the contact ({f_wc:.4g} Hz) lies above the kept modes "
            f"(up to {f_top:.4g} Hz), where the track is only its static residual flexibility: raise solver.n_modes "
            f"or solver.max_frequency above {f_wc:.4g} Hz"
        )


# ----------------------------------------------------------------------------------- after the run
HISTORIES = (
    "wheel_displacement",
    "rail_displacement",
    "contact_force",
    "sigma_rail_seat",
    "sigma_sleeper_centre",
    "sigma_rail",
)


def check_finite(result):
    """Every history finite: else refuse, naming the history, the first bad step and the time."""
    for name in HISTORIES + tuple(result.static):
        arr = getattr(result, name, None) if name in HISTORIES else result.static[name]
        if arr is None:
            continue
        bad = ~np.isfinite(arr)
        if bad.any():
            k = int(np.flatnonzero(bad.reshape(len(arr), -1).any(axis=1))[0])
            where = "static reference " if name not in HISTORIES else ""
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
        _warn(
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
