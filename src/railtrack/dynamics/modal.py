"""Complex modal analysis of the non-proportionally damped track (paper eqs 2-4).

First-order form: y = [u; u'],
A = [[C, M], [M, 0]], B = [[K, 0], [0, -M]], A y' + B y = [f; 0].
Eigenpairs (lambda_n A + B) psi_n = 0 with psi_n = [phi_n; lambda_n phi_n]; the
normalisation constants a_n = psi_n^T A psi_n and b_n = psi_n^T B psi_n = -lambda_n a_n
decouple the equations into a_n z_n' + b_n z_n = phi_n^T f (paper eq. 4).

The lowest modes come from sparse shift-invert Arnoldi (Krylov-Schur, or ARPACK) on B^-1 A, which needs
only a factorisation of K, because B^-1 A [v1; v2] = [K^-1 (C v1 + M v2); -v1] (applied to the
balanced state [u; u' / omega_0], :func:`frequency_scale`); or, on
request (``eigensolver="reduced"``), from a Rayleigh-Ritz projection of the damped problem
on undamped modes and their static damping correction: an approximation whose normwise
backward error is computed for every kept mode and bounded.
Modes come in complex-conjugate pairs (underdamped) or as real eigenvalues
(overdamped); one representative of each pair is kept with weight 2, real modes with
weight 1, so u = sum_n weight_n Re(phi_n z_n).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from railtrack.dynamics.krylov_schur import ConvergenceError, largest_eigenpairs
from railtrack.errors import ModelError
from railtrack.runtime.lazy import lazy_module
from railtrack.runtime.threads import with_limited_blas
from railtrack.track.assembly import unit_columns

la = lazy_module("scipy.linalg")
sp = lazy_module("scipy.sparse")
sla = lazy_module("scipy.sparse.linalg")

DENSE_MAX_DOF = 1500
"""Largest track (DOFs) whose modes may come from a dense eigen-solution of B^-1 A: that forms
two dense 2N x 2N matrices (2 x 72 MB at this size), so longer tracks always use sparse Arnoldi."""


REDUCED_TOLERANCE = 1e-5
"""Largest normwise backward error of a mode from the reduced eigensolver (measured: the relative
eigenvalue error is about the backward error, 9e-6 against 9e-6 on 50 and 100 bays)."""

KRYLOV_SCHUR_TOLERANCE = 1e-10
"""Largest normwise backward error accepted from the Krylov-Schur eigensolver before ARPACK recomputes the
modes (measured 3e-16..2e-13 on the balanced operator, :func:`frequency_scale`, over the shipped models
and extreme tracks)."""

METHODS = ("krylov_schur", "arpack", "reduced", "dense")

REDUCED_FACTORS = (1.1, 1.3)
"""Undamped modes per wanted mode pair, tried in turn until every kept mode meets the tolerance (a
larger basis than 1.3 x costs more than Arnoldi: then Krylov-Schur is used)."""


def state_matrices(M, C, K):
    """The first-order pencil (A, B) of ``M u'' + C u' + K u = f`` (sparse)."""
    Z = sp.csc_matrix(M.shape)
    A = sp.bmat([[C, M], [M, None]], format="csc")
    B = sp.bmat([[K, Z], [Z, -M]], format="csc")
    return A, B


def _representatives(lam, vec, tol=1e-9):
    """Keep one eigenvalue of each conjugate pair (Im > 0) and every real one."""
    scale = np.abs(lam)
    real = np.abs(lam.imag) <= tol * scale
    keep = real | (lam.imag > 0)
    lam = np.where(real, lam.real, lam)[keep]
    vec = vec[:, keep]
    vec[:, real[keep]] = vec[:, real[keep]].real
    weight = np.where(real[keep], 1.0, 2.0)
    return lam, vec, weight


def _select(lam, phi, n_modes, max_frequency, n):
    """The kept modes, smallest |lambda| first: one of each conjugate pair (weight 2) and the real
    ones (weight 1), up to ``max_frequency`` [Hz] or ``n_modes`` pairs (``None``: all) of an
    ``n``-DOF track; ``phi``: eigenvectors (or their coordinates), a column each."""
    order = np.argsort(np.abs(lam))
    lam, phi, weight = _representatives(lam[order], phi[:, order])
    if max_frequency is not None:
        keep = np.abs(lam) / (2 * np.pi) <= max_frequency
        if not keep.any():
            raise ModelError(
                f"solver.max_frequency = {max_frequency} Hz is below the lowest track mode ({np.abs(lam[0]) / 2 / np.pi:.1f} Hz)"
            )
    elif n_modes is None:
        keep = np.ones(len(lam), bool)
    else:
        if n_modes > n:
            raise ModelError(f"solver.n_modes = {n_modes} exceeds the {n} mode pairs of a {n}-DOF track")
        cum = np.cumsum(weight) / 2.0
        keep = cum <= n_modes + 1e-9
        first_out = np.argmin(keep)
        if not keep.all() and weight[first_out] == 1 and cum[first_out] - 0.5 <= n_modes:
            keep[first_out] = True  # do not split a pair of real (overdamped) eigenvalues
    return lam[keep], phi[:, keep], weight[keep]


def _pair_count(weight):
    """Number of 'mode pairs': a complex pair counts one, each real eigenvalue a half."""
    return weight.sum() / 2.0


class EigenvalueProperties:
    """Frequencies and damping ratios of complex eigenvalues ``self.lam`` [1/s]."""

    @property
    def frequencies(self):
        """Undamped natural frequencies |lambda_n| / 2 pi [Hz]."""
        return np.abs(self.lam) / (2 * np.pi)

    @property
    def damping_ratios(self):
        """Modal damping ratios -Re(lambda_n) / |lambda_n| [1]."""
        return -self.lam.real / np.abs(self.lam)


@dataclass
class ModalBasis(EigenvalueProperties):
    """Truncated complex modal basis of a track model.

    Attributes
    ----------
    lam : ndarray, complex, shape (n,)
        Eigenvalues lambda_n (one per conjugate pair, Im > 0, plus real ones) [1/s].
    phi : ndarray, complex, shape (n_dof, n)
        Displacement part of the eigenvectors.
    a : ndarray, complex, shape (n,)
        Normalisation constants a_n = psi_n^T A psi_n (paper eq. 4); b_n = -lambda_n a_n.
    weight : ndarray, shape (n,)
        2 for a conjugate pair, 1 for a real (overdamped) eigenvalue.
    """

    lam: np.ndarray
    phi: np.ndarray
    a: np.ndarray
    weight: np.ndarray
    K_factor: object = None

    @property
    def b(self):
        """Modal stiffness constants b_n = -lambda_n a_n."""
        return -self.lam * self.a

    @property
    def n_pairs(self) -> float:
        """Number of mode pairs kept."""
        return _pair_count(self.weight)

    def truncated_static(self, f):
        """Static response of the kept modes, -sum_kept Re(phi phi^T f / (lambda a)) (f: vector or matrix)."""
        d = self.weight / (self.lam * self.a)
        return -((self.phi * d) @ (self.phi.T @ f)).real

    def residual_static(self, f):
        """Static correction of the truncated modes, G_res f = K^-1 f + sum_kept phi phi^T f/(lambda a)."""
        return self.K_factor.solve(f) - self.truncated_static(f)

    def residual_flexibility(self, cols):
        """Columns ``cols`` of G_res (dense, shape (n_dof, len(cols)))."""
        return self.residual_static(unit_columns(self.phi.shape[0], cols))

    def receptance(self, omega, f, rows=None, residual=False):
        """Modal frequency response sum phi phi^T f / (a (i omega - lambda)) (+ G_res f).

        Parameters
        ----------
        omega : array_like
            Angular frequencies [rad/s].
        f : ndarray, shape (n_dof,)
            Load pattern.
        rows : index, optional
            DOFs of the response.
        residual : bool
            Add the static residual flexibility of the truncated modes.
        """
        omega = np.atleast_1d(omega)[:, None]
        phi_r = self.phi if rows is None else self.phi[rows]
        g = self.phi.T @ f / self.a
        c1 = g / (1j * omega - self.lam)
        c2 = np.where(self.weight == 2, np.conj(g) / (1j * omega - np.conj(self.lam)), 0.0)
        H = c1 @ phi_r.T + c2 @ np.conj(phi_r).T
        if residual:
            res = self.residual_static(f)
            H = H + (res if rows is None else res[rows])
        return H


def undamped_mode_count(track, frequency: float) -> int:
    """Number of undamped natural frequencies of the track below ``frequency`` [Hz].

    Sylvester's law of inertia: the count of negative eigenvalues of K - omega^2 M, read
    off the pivots of its symmetric (no-pivoting) sparse LDL^T factorisation. One sparse
    factorisation: cheap next to the eigen-solution, whose size it sets (the damped pencil
    has about as many eigenvalue pairs below the same frequency; the caller verifies).
    """
    D = (track.K - (2.0 * np.pi * frequency) ** 2 * track.M).tocsc()
    lu = sla.splu(D, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    return int(np.count_nonzero(lu.U.diagonal() < 0.0))


def backward_errors(track, lam, phi):
    """Normwise backward errors of eigenpairs of ``lam^2 M + lam C + K`` (1-norms).

    eta = |(lam^2 M + lam C + K) phi| / ((|lam|^2 |M| + |lam| |C| + |K|) |phi|): the smallest
    relative change of M, C and K that makes (lam, phi) exact (Tisseur, Linear Algebra Appl.
    309, 2000). Round-off gives ~1e-15; the eigenvalue error is about eta times its condition.
    """
    M, C, K = track.M, track.C, track.K
    norm = [abs(X).sum(axis=0).max() for X in (M, C, K)]
    r = (M @ phi) * lam**2 + (C @ phi) * lam + K @ phi
    scale = (np.abs(lam) ** 2 * norm[0] + np.abs(lam) * norm[1] + norm[2]) * np.abs(phi).sum(axis=0)
    return np.abs(r).sum(axis=0) / scale


def _reduced_modes(track, n_undamped, n_modes, max_frequency):
    """The kept modes (as :func:`_select`) of the damped problem projected on ``n_undamped``
    undamped modes and K^-1 C of them (modal truncation augmentation)."""
    M, C, K, K_factor = track.M, track.C, track.K, track.K_factor
    _, phi = sla.eigsh(K, k=n_undamped, M=M, sigma=0.0, which="LM", v0=np.ones(track.n_dof))
    V, _ = la.qr(np.hstack([phi, K_factor.solve(C @ phi)]), mode="economic")
    Mr, Cr, Kr = (V.T @ (X @ V) for X in (M, C, K))
    m = V.shape[1]
    Mr = la.cho_factor(Mr)
    lam, Y = la.eig(np.block([[np.zeros((m, m)), np.eye(m)], [-la.cho_solve(Mr, Kr), -la.cho_solve(Mr, Cr)]]))
    lam, Y, weight = _select(lam, Y[:m], n_modes, max_frequency, track.n_dof)
    return lam, V @ Y, weight


def _fallback(info, why):
    """Mark ``info`` for a run whose modes come from ARPACK after Krylov-Schur failed (``why``)."""
    if info is not None:
        info["modal_eigensolver"] = f"arpack (krylov_schur: {why})"


def _largest(matvec, v0, k, ncv, method, tol, info):
    """Eigenvalues -1/mu and displacement eigenvectors phi of the k largest |mu| of the
    shift-inverted pencil, by ``method`` (krylov_schur, or arpack: also where Krylov-Schur does not
    converge or the track is too small for its Krylov space); returns the method that gave them too."""
    dim = len(v0)
    if method == "krylov_schur" and k + 3 < min(ncv, dim - 1):
        try:
            mu, vec, _ = largest_eigenpairs(matvec, v0, k, min(ncv, dim - 1))
            return -1.0 / mu, vec[: dim // 2], method
        except ConvergenceError as exc:
            warnings.warn(f"solver.eigensolver = krylov_schur: {exc}; the modes come from ARPACK", stacklevel=3)
            _fallback(info, "not converged")
    elif method == "krylov_schur" and info is not None:
        info["modal_eigensolver"] = "arpack (track too small for krylov_schur)"
    op = sla.LinearOperator((dim, dim), matvec=matvec, dtype=float)
    mu, vec = sla.eigs(op, k=k, which="LM", tol=tol, ncv=min(dim, ncv), v0=v0)
    return -1.0 / mu, vec[: dim // 2], "arpack"


def frequency_scale(track) -> float:
    """Angular frequency omega_0 [rad/s] that scales the velocity half of the first-order state.

    With y = [u; u' / omega_0] the operator becomes
    T [v1; v2] = [K^-1 (C v1 + omega_0 M v2); -v1 / omega_0]: without it (omega_0 = 1) its -I block has
    norm 1 against eigenvalues |mu| = 1/|lambda| ~ 1e-5..1e-3 s, so the Arnoldi relation's round-off
    is large relative to the band's |mu|, and the displacement half of an eigenvector, 1/|lambda| of
    it, carries that error |lambda| times over. Balancing the halves over the band removes both: 4 x
    the Rayleigh-quotient estimate of the lowest undamped frequency from one static solve
    (u = K^-1 M 1), which was measured in the middle of a range of about 100 (omega_0 / 2 pi from
    50 Hz to 7 kHz give backward errors within 10x of the best). Measured on 4 and 36 bays: backward
    errors 1e-15..1e-13 instead of 1e-11..2e-9 (ARPACK) and 5e-11..1e-7 (Krylov-Schur) unscaled (the
    idea of scaling the linearisation: Fan, Lin and Van Dooren, SIAM J. Matrix Anal. Appl. 26, 2004).
    """
    f = track.M @ np.ones(track.n_dof)
    u = track.K_factor.solve(f)
    return 4.0 * float(np.sqrt((u @ f) / (u @ (track.M @ u))))


@with_limited_blas
def modal_analysis(
    track,
    n_modes: int | None,
    max_frequency: float | None = None,
    tol: float = 0.0,
    method: str = "krylov_schur",
    info: dict | None = None,
) -> ModalBasis:
    """Lowest complex modes of a :class:`~railtrack.track.assembly.TrackModel` (paper eq. 3).

    Parameters
    ----------
    track : TrackModel
        Assembled track (sparse M, C, K).
    n_modes : int or None
        Number of mode pairs to keep (smallest |lambda| first); ``None`` with
        ``method="dense"`` keeps the complete set.
    max_frequency : float, optional
        Keep instead every mode with |lambda| / 2 pi <= max_frequency [Hz].
    tol : float
        ARPACK tolerance (0: machine precision).
    method : {"krylov_schur", "arpack", "reduced", "dense"}
        Sparse shift-invert Arnoldi on B^-1 A, restarted by Krylov-Schur with locking (default,
        :mod:`railtrack.dynamics.krylov_schur`; backward error of the kept modes <=
        :data:`KRYLOV_SCHUR_TOLERANCE`, else ARPACK with a warning) or by ARPACK's implicit
        restarts (both exact to round-off); Rayleigh-Ritz on
        undamped modes plus their damping correction (``solver.eigensolver = reduced``: long
        tracks, backward error of every kept mode <= :data:`REDUCED_TOLERANCE`, else a larger
        basis, else Krylov-Schur with a warning); or a dense eigen-solution of B^-1 A (small models
        and verification only: O(N^3)).
    info : dict, optional
        Receives ``modal_backward_error`` (the largest over the kept modes),
        ``modal_eigensolver`` (the method that gave the modes) and, for ``reduced``,
        ``modal_undamped_modes`` (the size of the undamped basis used).

    Returns
    -------
    ModalBasis
    """
    M, C, _K = track.M, track.C, track.K
    n = M.shape[0]
    K_factor = track.K_factor

    w0 = frequency_scale(track)

    def matvec(v):  # B^-1 A on [u; u' / w0]: same eigenvalues, displacement half phi
        v1, v2 = v[:n], v[n:]
        return np.concatenate([K_factor.solve(C @ v1 + w0 * (M @ v2)), -v1 / w0])

    def dense():
        mu, vec = la.eig(matvec(np.eye(2 * n)))
        return -1.0 / mu, vec[:n]

    eta = None
    # both sparse methods size their run by the undamped count below 1.05 f_max (one LDL^T, shared by a fallback)
    count = (
        undamped_mode_count(track, 1.05 * max_frequency) if max_frequency is not None and method != "dense" else None
    )
    if method == "reduced":
        if n_modes is None and max_frequency is None:
            raise ModelError("the reduced eigensolver needs solver.n_modes or solver.max_frequency")
        want = n_modes if count is None else count
        for factor in REDUCED_FACTORS:
            n_undamped = min(n - 2, int(np.ceil(factor * want)) + 4)
            lam, phi, weight = _reduced_modes(track, n_undamped, n_modes, max_frequency)
            eta = float(backward_errors(track, lam, phi).max())
            if eta <= REDUCED_TOLERANCE or n_undamped == n - 2:
                break
        if eta > REDUCED_TOLERANCE:
            warnings.warn(
                f"solver.eigensolver = reduced: {n_undamped} undamped modes leave a backward error of {eta:.2g} "
                f"(more than {REDUCED_TOLERANCE:g}) in the kept modes, so the modes come from the Krylov-Schur "
                "eigensolver instead, at more than its own cost: set solver.eigensolver = krylov_schur for this "
                "model (heavy damping and high bands need more undamped modes than the reduced eigensolver gains)",
                stacklevel=2,
            )
            method, eta = "krylov_schur", None
            if info is not None:
                info["modal_eigensolver"] = "krylov_schur (reduced did not meet its tolerance)"
        elif info is not None:
            info["modal_eigensolver"] = "reduced"
            info["modal_undamped_modes"] = n_undamped
    elif info is not None:
        info["modal_eigensolver"] = method
    if method == "dense":
        lam, phi = dense()
    elif method in ("krylov_schur", "arpack"):
        # a fixed start vector: ARPACK's default is random, which makes the modes (and every result)
        # differ between runs in the last digits; a seeded generic vector keeps runs bit-identical
        v0 = np.random.default_rng(2 * n).standard_normal(2 * n)
        if max_frequency is None:
            want = 2 * (n_modes or 50) + 4
        else:
            want = 2 * count + 8  # one Arnoldi run of the right size, with a margin
        while True:
            k = min(want, 2 * n - 2)
            # Krylov space: k + 80 was measured 10-30 % faster than ARPACK's suggested 2k + 1 for k ~ 160;
            # for the many clustered modes of long tracks 1.5 k (ARPACK) or 1.3 k (Krylov-Schur) is faster
            ncv = min(2 * n, k + 80 if k < 240 else (3 * k // 2 if method == "arpack" else 13 * k // 10))
            lam, phi, method = _largest(matvec, v0, k, ncv, method, tol, info)
            top = np.abs(lam).max() / (2 * np.pi)
            if max_frequency is None or top > max_frequency or k >= 2 * n - 2:
                break
            # eigenvalue count grows about linearly with frequency here: extrapolate, with a margin
            want = int(np.ceil(1.15 * k * max_frequency / top)) + 8
            if want > 2 * n // 3 and n <= DENSE_MAX_DOF:  # Arnoldi on most of the spectrum is slower than a dense solve
                lam, phi = dense()
                break
    elif method != "reduced":
        raise ModelError(f"modal method must be one of {', '.join(METHODS)}, got {method!r}")
    if method != "reduced":
        lam, phi, weight = _select(lam, phi, n_modes, max_frequency, n)
        if method == "krylov_schur":
            eta = float(backward_errors(track, lam, phi).max())
            if eta > KRYLOV_SCHUR_TOLERANCE:  # a certificate, not an expectation
                warnings.warn(
                    f"solver.eigensolver = krylov_schur: the modes' backward error is {eta:.2g} (more than "
                    f"{KRYLOV_SCHUR_TOLERANCE:g}), so they are computed again by ARPACK",
                    stacklevel=2,
                )
                basis = modal_analysis(track, n_modes, max_frequency, tol, "arpack", info)
                _fallback(info, "backward error")
                return basis
    if info is not None:
        info["modal_backward_error"] = float(backward_errors(track, lam, phi).max()) if eta is None else eta
    idx = np.argmax(np.abs(phi), axis=0)
    phi = phi / phi[idx, np.arange(phi.shape[1])]
    a = np.einsum("ij,ij->j", phi, C @ phi) + 2 * lam * np.einsum("ij,ij->j", phi, M @ phi)
    return ModalBasis(lam=lam, phi=phi, a=a, weight=weight, K_factor=K_factor)


def dense_eigenvalues(track):
    """All 2N eigenvalues of the pencil, dense eigen-solution of B^-1 A (verification)."""
    A, B = state_matrices(track.M, track.C, track.K)
    mu = la.eigvals(la.solve(B.toarray(), A.toarray()))
    lam = -1.0 / mu
    return lam[np.argsort(np.abs(lam))]
