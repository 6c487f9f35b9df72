"""Krylov-Schur with locking: the largest eigenvalues of a real linear operator.

Stewart's Krylov-Schur method (SIAM J. Matrix Anal. Appl. 23, 2001) in real arithmetic: an
Arnoldi decomposition ``T V = V H + v b^T`` is expanded to ``ncv`` vectors (two-pass classical
Gram-Schmidt), its small matrix brought to real Schur form, the wanted Ritz values reordered to the
front (LAPACK ``dtrsen``) and the rest truncated. Converged Schur vectors are locked: later cycles
bring only the active part of H to Schur form. A Ritz pair (theta, y) is converged when its
residual ``|b^T y| / |y|`` is at most ``tol |theta|``.

Used by :func:`railtrack.dynamics.modal.modal_analysis` on the shift-inverted first-order pencil.
It does what ARPACK's implicitly restarted Arnoldi does, but its restarts cost a Schur form of the
active part instead of QR sweeps and repeated Ritz value solutions of the whole Krylov matrix, and
its eigenvectors are formed only for one of each conjugate pair.
"""

from __future__ import annotations

import numpy as np

from railtrack.runtime.lazy import lazy_module

la = lazy_module("scipy.linalg")
lapack = lazy_module("scipy.linalg.lapack")

TOLERANCE = 1e-14
"""Relative residual of a converged Ritz pair. On the balanced operator of the modal analysis the kept
modes' backward errors are then 8e-16 (default model) to 1.1e-13 (80 pairs of a 4-bay track); 1e-15
changes neither, 1e-12 leaves 2.5e-12 on the 4-bay track (measured, same operator applications)."""

MAX_CYCLES = 60
"""Restart cycles before giving up (the default track needs 2-3, 100 bays at 200 Hz 3-6)."""


class ConvergenceError(RuntimeError):
    """The wanted eigenvalues did not converge within :data:`MAX_CYCLES` restarts."""


def quasi_triangular_eigenvalues(S):
    """Eigenvalues of a real quasi-upper-triangular matrix, in diagonal order (a 2 x 2 block: its pair)."""
    lam = np.diag(S).astype(complex)
    i = 0
    while i < len(lam) - 1:
        if S[i + 1, i] != 0.0:
            a, b, c, d = S[i, i], S[i, i + 1], S[i + 1, i], S[i + 1, i + 1]
            half = 0.5 * (a - d)
            disc = half * half + b * c
            if disc < 0.0:
                lam[i] = 0.5 * (a + d) + 1j * np.sqrt(-disc)
                lam[i + 1] = np.conj(lam[i])
            else:  # a real pair not split by the Schur form (does not occur in standardised form)
                lam[i], lam[i + 1] = 0.5 * (a + d) + np.sqrt(disc), 0.5 * (a + d) - np.sqrt(disc)
            i += 2
        else:
            i += 1
    return lam


def _reorder(S, Z, select):
    """Move the selected eigenvalues of the real Schur form (S, Z) to its leading block."""
    S, Z, _, _, n_sel, _, _, info = lapack.dtrsen(select.astype(np.int32), S, Z, job="N")
    if info != 0:
        raise ConvergenceError(f"dtrsen could not reorder the Schur form (info {info})")
    return S, Z, int(n_sel)


def _match(targets, values):
    """Index of the nearest of ``values`` for each target, each value used at most once."""
    free = np.ones(len(values), bool)
    out = []
    for x in targets:
        d = np.where(free, np.abs(values - x), np.inf)
        i = int(np.argmin(d))
        free[i] = False
        out.append(i)
    return np.array(out, dtype=int)


def largest_eigenpairs(apply, v0, k, ncv, tol=TOLERANCE, max_cycles=MAX_CYCLES):
    """The ``k`` eigenvalues of largest magnitude of a real operator, and their eigenvectors.

    Parameters
    ----------
    apply : callable
        ``apply(v)``: the operator on a real vector of length ``len(v0)``.
    v0 : ndarray
        Start vector (fixed, so that repeated runs give identical results).
    k : int
        Number of wanted eigenvalues; a conjugate pair cut by the k-th is completed.
    ncv : int
        Largest Krylov space, ``k + 2 < ncv < len(v0)``.
    tol : float
        Relative residual of a converged Ritz pair.
    max_cycles : int
        Restart cycles before :class:`ConvergenceError`.

    Returns
    -------
    mu : ndarray, complex
        The wanted eigenvalues with Im >= 0 (one of each conjugate pair, and the real ones).
    X : ndarray, complex, shape (len(v0), len(mu))
        Their eigenvectors (unit 2-norm is not imposed).
    n_apply : int
        Number of operator applications.
    """
    dim = len(v0)
    if not 0 < k < ncv - 2 or ncv >= dim:
        raise ValueError(f"need 0 < k < ncv - 2 and ncv < dim, got k={k}, ncv={ncv}, dim={dim}")
    m = ncv
    V = np.empty((dim, m + 1), order="F")
    H = np.zeros((m + 1, m))
    V[:, 0] = v0 / np.linalg.norm(v0)
    rng = np.random.default_rng(dim)
    j = n_apply = n_lock = 0
    for _ in range(max_cycles):
        while j < m:
            w = apply(V[:, j])
            n_apply += 1
            Vj = V[:, : j + 1]
            h = Vj.T @ w
            w -= Vj @ h
            h2 = Vj.T @ w  # second pass: shift-invert loses most of w's norm in the first
            w -= Vj @ h2
            H[: j + 1, j] = h + h2
            beta = np.linalg.norm(w)
            if beta <= 1e-12 * np.abs(H[: j + 1, j]).max():  # invariant subspace: continue from a new direction
                w = rng.standard_normal(dim)
                for _ in range(2):
                    w -= Vj @ (Vj.T @ w)
                H[j + 1, j] = 0.0
                V[:, j + 1] = w / np.linalg.norm(w)
            else:
                H[j + 1, j] = beta
                V[:, j + 1] = w / beta
            j += 1
        a = n_lock
        S, Z = la.schur(H[a:m, a:m], output="real")
        mu = quasi_triangular_eigenvalues(S)
        locked = quasi_triangular_eigenvalues(H[:a, :a])
        threshold = np.sort(np.abs(np.concatenate([locked, mu])))[::-1][k - 1] * (1 - 1e-12)
        n_wanted = int(np.count_nonzero(np.abs(mu) >= threshold))
        # keep the wanted ones and half of the rest of the space (pairs share |mu|, so none is split)
        n_keep = min(m - a - 2, n_wanted + (m - a - n_wanted) // 2)
        S, Z, n_keep = _reorder(S, Z, np.abs(mu) >= np.sort(np.abs(mu))[::-1][n_keep - 1] * (1 - 1e-12))
        S = S[:n_keep, :n_keep]
        b = H[m, a:m] @ Z[:, :n_keep]
        theta, Y = la.eig(S)
        residual = np.abs(b @ Y) / np.linalg.norm(Y, axis=0)
        converged = (residual <= tol * np.abs(theta)) & (np.abs(theta) >= threshold)
        select = np.zeros(n_keep, bool)
        select[_match(theta[converged], quasi_triangular_eigenvalues(S))] = True
        Zk = np.eye(n_keep)
        if select.any() and not select[: select.sum()].all():
            S, Zk, _ = _reorder(S, Zk, select)
        n_conv = int(select.sum())
        Q = Z[:, :n_keep] @ Zk
        H_locked = H[:a, a:m] @ Q
        b = H[m, a:m] @ Q
        V[:, a : a + n_keep] = V[:, a:m] @ Q
        V[:, a + n_keep] = V[:, m]
        H[:, a:] = 0.0
        H[a + n_keep :, :] = 0.0
        H[:a, a : a + n_keep] = H_locked
        H[a : a + n_keep, a : a + n_keep] = S
        H[a + n_keep, a + n_conv : a + n_keep] = b[n_conv:]  # locked: their residual (<= tol) is dropped
        n_lock = a + n_conv
        j = a + n_keep
        if n_conv == n_wanted:
            break
    else:
        raise ConvergenceError(
            f"Krylov-Schur: {n_lock} of {k} eigenvalues converged after {max_cycles} restarts (Krylov space {ncv})"
        )
    theta, Y = la.eig(H[:n_lock, :n_lock])
    keep = (np.abs(theta) >= threshold) & (theta.imag >= 0)
    return theta[keep], V[:, :n_lock] @ Y[:, keep], n_apply
