"""The modal exponential step as a linear map, and the eigenvalues of the wheel on the modal track.

The numerical guards (:mod:`railtrack.dynamics.guards`) judge a modal run by these: the
spectral radius of one step of the exponential integrator with the wheel frozen at one
position (the state [Re z, Im z, x_a, x_a', F], the contact linearised at the static load),
and the continuous-time eigenvalues mu of the wheel on the kept modes plus the static
residual flexibility through the contact spring, both structured (secular equations solved
by Aberth iterations and certified) with the dense eigenvalues as the fallback.
"""

from __future__ import annotations

import math

import numpy as np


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
