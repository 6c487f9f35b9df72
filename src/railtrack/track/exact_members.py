"""Exact, transcendentally frequency-dependent beam members: the dynamic stiffness method.

The paper (section 4) describes the track by its exact dynamic structure stiffness matrix,
eq. (2), ``E_t(omega) x_t = F_t``, assembled from one exact member per uniform beam
interval. This module holds the members and their assembly:

* :func:`member_stiffness` -- the exact 4x4 dynamic stiffness of a uniform damped
  Timoshenko (or Euler-Bernoulli) member, optionally on a viscoelastic Winkler
  foundation (Hetényi, Beams on Elastic Foundation, 1946; Timoshenko beam theory);
* :class:`ExactStructure` -- generic assembly of members, discrete complex springs and
  constraints into ``E(s)``; the half track is :class:`railtrack.track.exact.ExactTrack`.

Conventions are those of the FE model: ``w`` positive downwards, ``psi`` the section
rotation, time factor ``e^{st}`` with the Laplace variable ``s`` (``s = i omega`` for
harmonic motion), so that ``E(s)`` is the exact counterpart of ``K + s C + s^2 M`` and its
roots ``s_n`` are directly comparable with :attr:`railtrack.dynamics.modal.ModalBasis.lam`.

Member equations (no distributed load), with ``m(s) = rho A s^2 + c_f s + k_f`` and
``j(s) = rho I s^2``::

    Q = kGA (w' - psi),  M = EI psi',  Q' = m w,  M' = j psi - Q.

A wave ``e^{lambda x}`` has ``mu = lambda^2`` solving
``EI mu^2 - (EI m / kGA + j) mu + m (1 + j / kGA) = 0`` (the reference's quartic in
lambda). Two numerically stable forms of the member stiffness are used:

* for ``|lambda| L > 0.5`` a basis of the bounded functions
  ``P = (e^{-lambda x} + e^{-lambda (L - x)}) / 2`` and
  ``R = (e^{-lambda (L - x)} - e^{-lambda x}) / (2 lambda)`` per root pair (``Re lambda >= 0``),
  which contain only decaying exponentials (no overflow for long or stiff members at high
  frequency);
* for ``|lambda| L <= 0.5`` (or a double root) the matrix exponential of the non-dimensional first-order
  system (the transfer matrix), which stays accurate as ``omega -> 0`` where the
  exponential basis degenerates.

Both agree to rounding where they overlap and match a 120-digit evaluation of the plain
``e^{lambda x}`` form to ~1e-14 for members up to 20 m at 3 kHz.

Limitation (the Wittrick-Williams "J0" modes): a member stiffness has poles at the
clamped-clamped natural frequencies of that member alone, and a track mode in which every
node is at rest would not be a root of det E_t(s). For the default track the lowest such
pole is near 4 kHz (the 0.25 m half-bay R65 rail member), above the range of interest;
``rail_points`` splits rail members and moves the poles up.
"""

from __future__ import annotations

import numpy as np

from railtrack.errors import ModelError
from railtrack.runtime.lazy import lazy_module

sp = lazy_module("scipy.sparse")
sla = lazy_module("scipy.sparse.linalg")

__all__ = ["wavenumbers", "member_stiffness", "pinned_pinned_frequency", "ExactStructure"]

#: |lambda| L below which the transfer-matrix (matrix exponential) form is used.
EXPM_THRESHOLD = 0.5
#: relative distance of the two roots mu below which the exponential basis is not used.
DOUBLE_ROOT_TOL = 1e-3


# ---------------------------------------------------------------------------------- members
def _flex(kGA):
    """Shear flexibility 1 / kGA (0 for Euler-Bernoulli, kGA = inf)."""
    kGA = np.asarray(kGA, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(np.isfinite(kGA), 1.0 / kGA, 0.0)


def _mu_roots(s, EI, flex, rhoA, rhoI, k_f, c_f):
    """The two roots mu = lambda^2 of the member's characteristic equation (stable quadratic)."""
    m = rhoA * s**2 + c_f * s + k_f
    j = rhoI * s**2
    a = EI
    b = -(EI * m * flex + j)
    c = m * (1.0 + j * flex)
    d = np.sqrt(b * b - 4.0 * a * c + 0j)
    d = np.where((np.conj(b) * d).real >= 0, d, -d)
    q = -0.5 * (b + d)
    mu1 = q / a
    with np.errstate(divide="ignore", invalid="ignore"):
        mu2 = np.where(q != 0, c / np.where(q != 0, q, 1.0), 0.0)
    return mu1, mu2, m, j


def wavenumbers(omega, EI, kGA, rhoA, rhoI, k_f=0.0, c_f=0.0):
    """The two wavenumbers lambda (Re >= 0) of a uniform member at angular frequency omega.

    The roots of ``lambda^4 + omega^2 rho (1/E + 1/(kappa G)) lambda^2
    - (rho A omega^2 / EI)(1 - rho I omega^2 / (kappa G A)) = 0`` with ``rho A omega^2``
    replaced by ``rho A omega^2 - k_f - i omega c_f`` on a foundation; ``-lambda`` are roots too.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s] (complex values allowed: ``s = i omega``).
    EI, kGA, rhoA, rhoI : float
        Bending and shear stiffness [N m^2, N] (``kGA = inf``: Euler-Bernoulli), mass and
        rotary inertia per length [kg/m, kg m].
    k_f, c_f : float
        Foundation stiffness [N/m^2] and damping [N s/m^2] per length.

    Returns
    -------
    lam1, lam2 : ndarray, complex
    """
    s = 1j * np.asarray(omega)
    mu1, mu2, _, _ = _mu_roots(s, EI, _flex(kGA), rhoA, rhoI, k_f, c_f)
    return np.sqrt(mu1), np.sqrt(mu2)


def _khat_exponential(Lam, nu, g, qh):
    """Non-dimensional stiffness from the decaying-exponential basis (P, R per root pair).

    Arrays ``Lam, nu, g, qh`` have shape (..., 2): lambda L, mu L^2, psi/w factor g and
    q L^2/EI for the two root pairs.
    """
    E = np.exp(-Lam)
    c = 0.5 * (1.0 + E)
    sig = -np.expm1(-Lam) / (2.0 * Lam)
    shape = Lam.shape[:-1] + (4, 4)
    B = np.empty(shape, complex)
    F = np.empty(shape, complex)
    for i in range(2):
        ci, si, ni, gi, qi = c[..., i], sig[..., i], nu[..., i], g[..., i], qh[..., i]
        P, R = 2 * i, 2 * i + 1
        B[..., :, P] = np.stack([ci, -ni * gi * si, ci, ni * gi * si], axis=-1)
        B[..., :, R] = np.stack([-si, gi * ci, si, gi * ci], axis=-1)
        F[..., :, P] = np.stack([qi * ni * si, -ni * gi * ci, qi * ni * si, ni * gi * ci], axis=-1)
        F[..., :, R] = np.stack([-qi * ci, gi * ni * si, qi * ci, gi * ni * si], axis=-1)
    # K = F B^-1  <=>  B^T K^T = F^T
    return np.swapaxes(np.linalg.solve(np.swapaxes(B, -1, -2), np.swapaxes(F, -1, -2)), -1, -2)


def _expm(A, theta=0.25, order=16):
    """Batched matrix exponential: Taylor series with scaling and squaring, shape (..., n, n)."""
    norm = np.abs(A).sum(axis=-1).max(axis=-1)
    with np.errstate(divide="ignore"):
        k = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / theta))).astype(int)
    X = A / (2.0**k)[..., None, None]
    eye = np.broadcast_to(np.eye(A.shape[-1]), A.shape)
    T = eye + X / order
    for i in range(order - 1, 0, -1):
        T = eye + (X @ T) / i
    for i in range(int(k.max()) if k.size else 0):
        sel = k > i
        T[sel] = T[sel] @ T[sel]
    return T


def _khat_transfer(eps, beta, gamma):
    """Non-dimensional stiffness from the transfer matrix expm(A_hat) (small |lambda| L).

    State ``[w, psi L, Q L^3/EI, M L^2/EI]`` along ``xi = x/L``:
    ``A_hat = [[0, 1, eps, 0], [0, 0, 0, 1], [beta, 0, 0, 0], [0, gamma, -1, 0]]`` with
    ``eps = EI/(kGA L^2)``, ``beta = m L^4/EI``, ``gamma = j L^2/EI``.
    """
    shape = np.shape(beta)
    A = np.zeros(shape + (4, 4), complex)
    A[..., 0, 1] = 1.0
    A[..., 0, 2] = eps
    A[..., 1, 3] = 1.0
    A[..., 2, 0] = beta
    A[..., 3, 1] = gamma
    A[..., 3, 2] = -1.0
    T = _expm(A)
    T11, T12, T21, T22 = T[..., :2, :2], T[..., :2, 2:], T[..., 2:, :2], T[..., 2:, 2:]
    T12i = np.linalg.inv(T12)
    X = T12i @ T11
    K = np.empty(shape + (4, 4), complex)
    K[..., :2, :2] = X
    K[..., :2, 2:] = -T12i
    K[..., 2:, :2] = T21 - T22 @ X
    K[..., 2:, 2:] = T22 @ T12i
    return K


def member_stiffness(s, length, EI, kGA, rhoA, rhoI, k_f=0.0, c_f=0.0):
    """Exact dynamic stiffness of a uniform damped Timoshenko member (building block of eq. 2).

    Nodal DOFs ``[w(0), psi(0), w(L), psi(L)]`` and the nodal forces conjugate to them
    (``[-Q(0), -M(0), Q(L), M(L)]``), so that the matrix is the exact counterpart of the FE
    element's ``K + K_f + s (C_f) + s^2 M`` and tends to the static Timoshenko stiffness as
    ``s -> 0`` without foundation.

    Parameters
    ----------
    s : array_like, complex
        Laplace variable(s) [1/s]; ``s = 1j * omega`` for a harmonic response. Broadcast
        against the member properties.
    length : array_like
        Member length L [m].
    EI, kGA : array_like
        Bending stiffness [N m^2] and shear stiffness kappa G A [N]; ``kGA = inf`` gives
        the Euler-Bernoulli member.
    rhoA, rhoI : array_like
        Mass [kg/m] and rotary inertia [kg m] per length (rhoI = 0: no rotary inertia).
    k_f, c_f : array_like
        Viscoelastic Winkler foundation along the member: stiffness [N/m per m] and
        viscous damping [N s/m per m].

    Returns
    -------
    ndarray, complex, shape broadcast(...) + (4, 4)
        Symmetric dynamic stiffness matrix.
    """
    s, L, EI, kGA, rhoA, rhoI, k_f, c_f = np.broadcast_arrays(
        np.asarray(s, complex), *(np.asarray(v, float) for v in (length, EI, kGA, rhoA, rhoI, k_f, c_f))
    )
    flex = _flex(kGA)
    mu1, mu2, m, j = _mu_roots(s, EI, flex, rhoA, rhoI, k_f, c_f)
    L2 = L * L
    nu = np.stack([mu1, mu2], axis=-1) * L2[..., None]
    Lam = np.sqrt(nu)
    eps = flex * EI / L2
    gamma = j * L2 / EI
    beta = m * L2 * L2 / EI
    # exponential basis unless all waves are long (|lambda| L small: basis degenerates) or
    # the two root pairs nearly coincide (double root of the Timoshenko dispersion relation)
    big = (np.abs(Lam).max(axis=-1) > EXPM_THRESHOLD) & (
        np.abs(nu[..., 0] - nu[..., 1]) > DOUBLE_ROOT_TOL * np.abs(nu).max(axis=-1)
    )
    Kh = np.empty(s.shape + (4, 4), complex)
    if big.any():
        e_, g_, nu_, La = eps[big][..., None], gamma[big][..., None], nu[big], Lam[big]
        g = 1.0 / (1.0 + e_ * (g_ - nu_))
        qh = (g_ - nu_) * g
        Kh[big] = _khat_exponential(La, nu_, g, qh)
    if (~big).any():
        Kh[~big] = _khat_transfer(eps[~big], beta[~big], gamma[~big])
    # un-scale: forces [Q L^3/EI, M L^2/EI], displacements [w, psi L]
    fs = np.stack([EI / (L2 * L), EI / L2, EI / (L2 * L), EI / L2], axis=-1)
    ds = np.stack([np.ones_like(L), L, np.ones_like(L), L], axis=-1)
    K = fs[..., :, None] * Kh * ds[..., None, :]
    return 0.5 * (K + np.swapaxes(K, -1, -2))


def pinned_pinned_frequency(spacing, EI, kGA, rhoA, rhoI):
    """Pinned-pinned frequency of a rail span S [Hz] (``docs/verification.md``).

    Euler-Bernoulli (``kGA = inf``, ``rhoI = 0``): ``f = pi/(2 S^2) sqrt(EI/m)``;
    Timoshenko: the lower root omega^2 of
    ``(rhoA rhoI/kGA) omega^4 - [rhoA + k^2 (rhoI + rhoA EI/kGA)] omega^2 + EI k^4 = 0``,
    ``k = pi/S``.
    """
    k = np.pi / spacing
    flex = float(_flex(kGA))
    a = rhoA * rhoI * flex
    b = rhoA + k**2 * (rhoI + rhoA * EI * flex)
    c = EI * k**4
    if a == 0:
        w2 = c / b
    else:
        w2 = 2 * c / (b + np.sqrt(b * b - 4 * a * c))  # lower root, cancellation-free
    return np.sqrt(w2) / (2 * np.pi)


# ---------------------------------------------------------------------------------- assembly
class ExactStructure:
    """Assembly of exact members, discrete complex springs and constraints into E(s), eq. (2).

    Parameters
    ----------
    n_full : int
        Number of DOFs before constraints.

    Notes
    -----
    Members are added with :meth:`add_member`, discrete elements (springs, dampers and
    point masses ``k + s c + s^2 m`` between DOFs) with :meth:`add_discrete`, constraints
    with :meth:`fix`; :meth:`finalise` fixes the free-DOF numbering. Members with equal
    properties share one stiffness evaluation.
    """

    def __init__(self, n_full: int):
        self.n_full = int(n_full)
        self._members = []  # (dofs(4), props tuple)
        self._discrete = []  # (dofs, matrix pattern, k, c, m)
        self._fixed = set()
        self._final = False

    def add_member(self, dofs, length, EI, kGA, rhoA, rhoI, k_f=0.0, c_f=0.0):
        """Add an exact member on full DOFs ``[w_i, psi_i, w_j, psi_j]``."""
        if not length > 0:
            raise ModelError(f"exact member length must be > 0, got {length!r}")
        self._members.append(
            (
                np.asarray(dofs, int),
                (float(length), float(EI), float(kGA), float(rhoA), float(rhoI), float(k_f), float(c_f)),
            )
        )

    def add_discrete(self, dofs, pattern, k=0.0, c=0.0, m=0.0):
        """Add ``(k + s c + s^2 m) * pattern`` on full DOFs ``dofs`` (a pad: pattern [[1,-1],[-1,1]])."""
        self._discrete.append((np.asarray(dofs, int), np.asarray(pattern, float), float(k), float(c), float(m)))

    def fix(self, dofs):
        """Constrain full DOFs to zero."""
        self._fixed.update(int(d) for d in np.atleast_1d(dofs))

    def finalise(self):
        """Number the free DOFs and prepare the scatter indices."""
        free = np.ones(self.n_full, bool)
        free[list(self._fixed)] = False
        self.free_index = np.full(self.n_full, -1)
        self.free_index[free] = np.arange(free.sum())
        self.n_dof = int(free.sum())
        keys = {}
        member_type = []
        for dofs, props in self._members:
            member_type.append(keys.setdefault(props, len(keys)))
        self._types = np.array(list(keys), float).reshape(-1, 7)
        self._member_type = np.array(member_type, int)
        n = self.n_dof
        rows, cols, src = [], [], []
        for e, (dofs, _) in enumerate(self._members):
            fi = self.free_index[dofs]
            a, b = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
            ok = (fi[a] >= 0) & (fi[b] >= 0)
            rows.append(fi[a][ok])
            cols.append(fi[b][ok])
            src.append(self._member_type[e] * 16 + (a * 4 + b)[ok])
        m_flat = (np.concatenate(rows) * n + np.concatenate(cols)) if rows else np.zeros(0, int)
        m_src = np.concatenate(src) if src else np.zeros(0, int)
        d_flat, d_kcm = [], []
        for dofs, pat, k, c, m in self._discrete:
            fi = self.free_index[dofs]
            for i in range(len(dofs)):
                for j in range(len(dofs)):
                    if fi[i] >= 0 and fi[j] >= 0:
                        d_flat.append(fi[i] * n + fi[j])
                        d_kcm.append((k * pat[i, j], c * pat[i, j], m * pat[i, j]))
        d_flat = np.array(d_flat, int)
        # common sparsity pattern in column-major (CSC) order
        flat = np.unique(np.concatenate([m_flat, d_flat]))
        order = np.lexsort((flat // n, flat % n))
        self._flat = flat[order]
        pos = np.empty(len(flat), int)
        pos[order] = np.arange(len(flat))
        self._m_pos = pos[np.searchsorted(flat, m_flat)]
        self._m_src = m_src
        self._d_pos = pos[np.searchsorted(flat, d_flat)]
        self._d_kcm = np.array(d_kcm, float).reshape(-1, 3)
        self._csc_indices = self._flat // n
        self._csc_indptr = np.searchsorted(self._flat % n, np.arange(n + 1), side="left", sorter=None)
        self._final = True
        return self

    # ------------------------------------------------------------------ evaluation
    @property
    def nnz(self) -> int:
        """Number of structural non-zeros of E(s)."""
        return len(self._flat)

    def _values(self, s):
        """Non-zero values of E(s) in the CSC pattern, shape (len(s), nnz) for a 1-d s."""
        t = self._types
        Km = member_stiffness(s[:, None], t[:, 0], t[:, 1], t[:, 2], t[:, 3], t[:, 4], t[:, 5], t[:, 6]).reshape(
            len(s), -1
        )
        ns, nnz = len(s), self.nnz
        idx = (self._m_pos[None, :] + nnz * np.arange(ns)[:, None]).ravel()
        w = Km[:, self._m_src].ravel()
        v = (
            np.bincount(idx, weights=w.real, minlength=ns * nnz)
            + 1j * np.bincount(idx, weights=w.imag, minlength=ns * nnz)
        ).reshape(ns, nnz)
        if len(self._d_pos):
            k, c, m = self._d_kcm.T
            d = k[None, :] + s[:, None] * c[None, :] + s[:, None] ** 2 * m[None, :]
            np.add.at(v, (slice(None), self._d_pos), d)
        return v

    def _to_sparse(self, v):
        return sp.csc_matrix((v, self._csc_indices, self._csc_indptr), shape=(self.n_dof, self.n_dof))

    def _to_dense(self, v):
        E = np.zeros(v.shape[:-1] + (self.n_dof * self.n_dof,), complex)
        E[..., self._flat] = v
        return E.reshape(v.shape[:-1] + (self.n_dof, self.n_dof))

    def matrix(self, s, sparse=False):
        """The exact dynamic structure stiffness matrix E(s) on the free DOFs (paper eq. 2).

        Parameters
        ----------
        s : complex or array_like
            Laplace variable(s); ``E_t(omega)`` of eq. (2) is ``matrix(1j * omega)``.
        sparse : bool
            Return a ``scipy.sparse.csc_matrix`` (scalar s only) instead of a dense array.

        Returns
        -------
        ndarray, complex, shape (n_dof, n_dof) or s.shape + (n_dof, n_dof); or csc_matrix
        """
        s = np.asarray(s, complex)
        v = self._values(s.reshape(-1))
        if sparse:
            if s.ndim:
                raise ValueError("sparse=True needs a scalar s")
            return self._to_sparse(v[0])
        return self._to_dense(v.reshape(s.shape + (self.nnz,)))

    def matrix_and_derivative(self, s, radius=None, n_points=8, sparse=False):
        """E(s) and dE/ds by the Cauchy integral on a small circle (E is holomorphic in s).

        The trapezoidal rule on ``n_points`` points has error O((radius/R)^n_points), R the
        distance to the nearest pole of a member stiffness (a clamped-clamped natural
        frequency of a single member); the default radius is 1e-3 max(|s|, 1).
        """
        s = complex(s)
        r = radius if radius is not None else 1e-3 * max(abs(s), 1.0)
        z = np.exp(2j * np.pi * np.arange(n_points) / n_points)
        v = self._values(np.concatenate([[s], s + r * z]))
        dv = (1.0 / z) @ v[1:] / (n_points * r)
        conv = self._to_sparse if sparse else self._to_dense
        return conv(v[0]), conv(dv)

    def solve(self, s, f):
        """Displacements x = E(s)^-1 f at one Laplace variable s (f on the free DOFs, vector or matrix).

        Sparse LU (SuperLU) of E(s).
        """
        return sla.splu(self.matrix(s, sparse=True)).solve(np.asarray(f, complex))
