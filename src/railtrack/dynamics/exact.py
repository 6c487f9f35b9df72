"""Exact, transcendentally frequency-dependent beam elements: the dynamic stiffness method.

The paper (section 4) describes the track by its exact dynamic structure stiffness matrix,
eq. (2), ``E_t(omega) x_t = F_t``, assembled from one exact member per uniform beam
interval, and finds the complex modes from the non-linear eigenvalue problem, eq. (3),
``E_t(omega_n) q_n = 0``. This module builds that second description of the same half
track as :class:`railtrack.track.assembly.TrackModel` (same topology, boundary conditions and
parameters) and uses it to verify the finite-element model:

* :func:`member_stiffness` -- the exact 4x4 dynamic stiffness of a uniform damped
  Timoshenko (or Euler-Bernoulli) member, optionally on a viscoelastic Winkler
  foundation (Hetényi, Beams on Elastic Foundation, 1946; Timoshenko beam theory);
* :class:`ExactStructure` -- generic assembly of members, discrete complex springs and
  constraints into ``E(s)``; :class:`ExactTrack` -- the half track;
* :meth:`ExactTrack.receptance` -- rail receptance without a mesh;
* :func:`solve_eigen` / :func:`exact_modes` -- the complex eigenvalues of eq. (3) by
  Newton's method on ``[E(s) x = 0, e_k^T x = 1]`` started from the FE modes, with the
  normalisation ``a_n = x_n^T E'(s_n) x_n`` of the non-linear problem;
* :func:`fe_receptance` / :func:`receptance_comparison` -- the FE receptance at rail
  positions and the exact-vs-FE comparison (drawn by :mod:`railtrack.plotting.receptance`).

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

import copy
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from railtrack.dynamics.modal import EigenvalueProperties
from railtrack.errors import ModelError
from railtrack.model.typed import Model, parse_model
from railtrack.track.assembly import rigid_sleeper_properties, sleeper_element_properties, sleeper_stations
from railtrack.track.receptance import receptance

__all__ = [
    "wavenumbers",
    "member_stiffness",
    "pinned_pinned_frequency",
    "ExactStructure",
    "ExactTrack",
    "ExactModes",
    "solve_eigen",
    "exact_modes",
    "fe_receptance",
    "receptance_comparison",
]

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

    def dynamic_stiffness(self, omega, sparse=False):
        """E_t(omega) of eq. (2) at real angular frequency/ies omega [rad/s]."""
        return self.matrix(1j * np.asarray(omega, float), sparse=sparse)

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


# ---------------------------------------------------------------------------------- the track
def _complete_model(model) -> Model:
    """Parsed model; a track-only mapping gets wheel/evaluation settings fitting its n_bays."""
    from railtrack.track.assembly import TrackModel

    if isinstance(model, TrackModel):
        return model.model
    if isinstance(model, Model):
        return model
    model = copy.deepcopy(model) if model is not None else {}
    n = (model.get("track") or {}).get("n_bays", 25)
    if isinstance(n, int) and "wheel" not in model and "evaluation" not in model and n < 22:
        model["wheel"] = {"entry_bay": 0.0, "exit_bay": float(n)}
        model["evaluation"] = {"first_sleeper": 1, "last_sleeper": n}
    return parse_model(model)


def _with_mesh(model, elements_per_bay=None, elements_per_segment=None):
    """The (parsed) model with another FE mesh density."""
    values = {}
    if elements_per_bay is not None:
        values["track.rail.elements_per_bay"] = int(elements_per_bay)
    if elements_per_segment is not None:
        values["track.sleeper.elements_per_segment"] = int(elements_per_segment)
    return _complete_model(model).with_values(values)


class ExactTrack(ExactStructure):
    """Exact dynamic-stiffness model of the FE half track (paper section 2 and eq. 2).

    The same structure as :class:`railtrack.track.assembly.TrackModel`, but every uniform beam
    interval is one exact member, so the model has no mesh: rail nodes at the sleepers
    and midway between them (plus any ``rail_points``), one rail member between
    consecutive nodes; each half sleeper has nodes at its centre, the segment
    boundaries, the centre-portion edge, the rail seat and its end, one member per
    interval with that interval's Winkler bed (k_centre / k_end, c_ball; the rightmost
    sleeper's bed stiffness times ``end_sleeper_stiffness_factor``); pads are complex
    springs ``k_pad + s c_pad``; rail end conditions from ``track.rail.left_end/right_end``;
    sleeper rotation fixed at its centre (symmetry). Rigid sleepers become point masses
    on a spring-damper, as in the FE model.

    Parameters
    ----------
    model : Model, mapping or TrackModel
        Model mapping (only ``track`` is used; a track-only mapping of a short track is
        completed with matching wheel/evaluation settings) or an FE track model.
    rail_points : sequence of float
        Extra rail positions [m] to carry nodes (receptance or load points).

    Attributes
    ----------
    rail_x : ndarray
        Rail node positions [m].
    rail_w_dofs, rail_psi_dofs : ndarray of int
        Free-DOF indices of the rail nodes (-1 where constrained).
    sleeper_y : ndarray or None
        Sleeper node positions from the centre [m] (beam sleepers).
    seat_dofs : ndarray of int
        Free DOF of each sleeper's rail-seat deflection.
    """

    def __init__(self, model, rail_points=()):
        from railtrack.model.sections import sleeper_segments

        self.model = _complete_model(model)
        t = self.params = self.model.track
        n = self.n_bays = t.n_bays
        S = self.spacing = t.sleeper_spacing
        r = t.rail
        self.rail = rail = r.section
        if t.pad.model != "point":
            raise ModelError(
                f"the exact dynamic-stiffness track supports track.pad.model = point only, got {t.pad.model!r}: "
                "a distributed pad couples the rail members to the moving rail seat, which its members do not model; "
                "use the finite-element TrackModel (fe_receptance) for distributed pads"
            )
        self.segments = sleeper_segments(t)[0]
        timo = r.theory == "timoshenko"
        self.rail_EI = r.youngs_modulus * rail.second_moment
        self.rail_kGA = r.shear_coefficient * r.shear_modulus * rail.area if timo else np.inf
        self.rail_rhoA = rail.mass_per_length
        self.rail_rhoI = rail.density * rail.second_moment if timo else 0.0
        xs = np.concatenate([np.arange(2 * n + 1) * 0.5 * S, np.asarray(rail_points, float).ravel()])
        if np.any(xs < -1e-12) or np.any(xs > n * S + 1e-12):
            raise ModelError(f"rail_points must lie on the rail 0..{n * S:g} m, got {list(rail_points)}")
        x = np.unique(np.round(xs, 12))
        self.rail_x = x = x[np.concatenate([[True], np.diff(x) > 1e-9])]
        nr = len(x)
        s_, b = t.sleeper, t.ballast
        self.sleeper_model = s_.model
        if s_.model == "beam":
            self.sleeper_y = y = sleeper_stations(t, self.segments, 1)
            n_sn = len(y)
            n_full = 2 * nr + n * 2 * n_sn
        else:
            self.sleeper_y = None
            n_full = 2 * nr + n
        super().__init__(n_full)
        kGA, rhoI, EI, rhoA = self.rail_kGA, self.rail_rhoI, self.rail_EI, self.rail_rhoA
        for i in range(nr - 1):
            self.add_member([2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3], x[i + 1] - x[i], EI, kGA, rhoA, rhoI)
        for end, node in (("left_end", 0), ("right_end", nr - 1)):
            if getattr(r, end) == "clamped":
                self.fix([2 * node, 2 * node + 1])
            elif getattr(r, end) == "pinned":
                self.fix([2 * node])
        self.rail_seat_nodes = np.array([self._node_at(j * S) for j in range(1, n + 1)])
        seat_full = []
        if s_.model == "beam":
            self.seat_node = int(np.argmin(abs(y - s_.rail_seat)))
            props = sleeper_element_properties(t, self.segments, y)
            for j in range(n):
                base = 2 * nr + j * 2 * n_sn
                factor = b.end_sleeper_stiffness_factor if j == n - 1 else 1.0
                self.fix(base + 1)
                for e, (L, EIs, kGAs, rA, rI, kf, cf, _W) in enumerate(props):
                    self.add_member(
                        [base + 2 * e, base + 2 * e + 1, base + 2 * e + 2, base + 2 * e + 3],
                        L,
                        EIs,
                        kGAs,
                        rA,
                        rI,
                        kf * factor,
                        cf,
                    )
                seat_full.append(base + 2 * self.seat_node)
        else:
            m_s, k_s, c_s = rigid_sleeper_properties(t, self.segments)
            for j in range(n):
                factor = b.end_sleeper_stiffness_factor if j == n - 1 else 1.0
                d = 2 * nr + j
                self.add_discrete([d], [[1.0]], k=k_s * factor, c=c_s, m=m_s)
                seat_full.append(d)
        pad = t.pad
        for j in range(n):
            self.add_discrete(
                [2 * self.rail_seat_nodes[j], seat_full[j]],
                [[1.0, -1.0], [-1.0, 1.0]],
                k=pad.stiffness,
                c=pad.damping,
            )
        self.finalise()
        self._seat_full = np.array(seat_full)
        self.seat_dofs = self.free_index[self._seat_full]
        self.rail_w_dofs = self.free_index[2 * np.arange(nr)]
        self.rail_psi_dofs = self.free_index[2 * np.arange(nr) + 1]
        self._rail_points = tuple(np.asarray(rail_points, float).ravel())

    def _node_at(self, x):
        i = int(np.argmin(abs(self.rail_x - x)))
        if abs(self.rail_x[i] - x) > 1e-9:
            return -1
        return i

    @property
    def pinned_pinned_frequency(self):
        """Pinned-pinned frequency of the rail span [Hz] (Timoshenko or Euler, per the rail theory)."""
        return float(pinned_pinned_frequency(self.spacing, self.rail_EI, self.rail_kGA, self.rail_rhoA, self.rail_rhoI))

    def with_rail_points(self, xs):
        """A copy of this track with nodes also at rail positions ``xs``."""
        return ExactTrack(self.model, rail_points=tuple(self._rail_points) + tuple(np.atleast_1d(xs)))

    def rail_dof(self, x):
        """Free DOF of the rail deflection at node x (ModelError if x is not a free node)."""
        i = self._node_at(x)
        if i < 0:
            raise ModelError(f"x = {x} m is not a rail node of the exact model: create it with rail_points=[{x}]")
        d = self.rail_w_dofs[i]
        if d < 0:
            raise ModelError(f"the rail deflection at x = {x} m is constrained")
        return int(d)

    def receptance(self, omega, x, x_response=None):
        """Exact rail receptance w(x_response) / F(x) [m/N] from eq. (2), no mesh.

        Parameters
        ----------
        omega : array_like
            Angular frequencies [rad/s] (``omega = 0`` gives the static flexibility).
        x : float
            Position of the vertical unit force on the rail [m].
        x_response : float or sequence of float, optional
            Response positions (default: the load point, the point receptance).

        Returns
        -------
        ndarray, complex, shape (n_omega,) or (n_omega, n_response)
        """
        xr = x if x_response is None else x_response
        pts = np.concatenate([[x], np.atleast_1d(xr)])
        model = self if all(self._node_at(p) >= 0 for p in pts) else self.with_rail_points(pts)
        load = model.rail_dof(x)
        rows = [model.rail_dof(p) for p in np.atleast_1d(xr)]
        omega = np.atleast_1d(np.asarray(omega, float))
        out = np.empty((len(omega), len(rows)), complex)
        f = np.zeros(model.n_dof, complex)
        f[load] = 1.0
        for k, w in enumerate(omega):
            out[k] = model.solve(1j * w, f)[rows]
        return out[:, 0] if np.ndim(xr) == 0 else out

    # ------------------------------------------------------------------ FE correspondence
    def fe_dof_map(self, fe_track):
        """Free FE DOF index of every free exact DOF (the exact nodes are FE nodes).

        Raises
        ------
        ModelError
            If an exact node has no FE counterpart (mesh not aligned).
        """
        full = np.empty(self.n_full, int)
        nr_fe = len(fe_track.rail_x)
        for i, xi in enumerate(self.rail_x):
            k = int(np.argmin(abs(fe_track.rail_x - xi)))
            if abs(fe_track.rail_x[k] - xi) > 1e-9:
                raise ModelError(f"exact rail node x = {xi} m is not an FE node")
            full[2 * i], full[2 * i + 1] = 2 * k, 2 * k + 1
        nr = len(self.rail_x)
        if self.sleeper_model == "beam":
            n_sn_fe = len(fe_track.sleeper_y)
            n_sn = len(self.sleeper_y)
            for p, yp in enumerate(self.sleeper_y):
                k = int(np.argmin(abs(fe_track.sleeper_y - yp)))
                if abs(fe_track.sleeper_y[k] - yp) > 1e-9:
                    raise ModelError(f"exact sleeper node y = {yp} m is not an FE node")
                for j in range(self.n_bays):
                    full[2 * nr + j * 2 * n_sn + 2 * p] = 2 * nr_fe + j * 2 * n_sn_fe + 2 * k
                    full[2 * nr + j * 2 * n_sn + 2 * p + 1] = 2 * nr_fe + j * 2 * n_sn_fe + 2 * k + 1
        else:
            for j in range(self.n_bays):
                full[2 * nr + j] = 2 * nr_fe + j
        free = self.free_index >= 0
        out = np.full(self.n_dof, -1)
        out[self.free_index[free]] = fe_track.free_index[full[free]]
        if np.any(out < 0):
            raise ModelError("FE and exact models constrain different DOFs (boundary conditions differ)")
        return out

    def modes(self, n_modes=20, start=None, fe_mesh=(8, 4), **kw):
        """Complex eigenvalues of eq. (3) for this track; see :func:`exact_modes`."""
        return exact_modes(self, n_modes=n_modes, start=start, fe_mesh=fe_mesh, **kw)


# ---------------------------------------------------------------------------------- eigen-solution
@dataclass
class ExactModes(EigenvalueProperties):
    """Complex modes of the exact track, the roots of det E_t(s) = 0 (paper eq. 3).

    Attributes
    ----------
    lam : ndarray, complex
        Eigenvalues s_n (one per conjugate pair, Im >= 0), comparable with ModalBasis.lam [1/s].
    phi : ndarray, complex, shape (n_dof, n)
        Eigenvectors (nodal amplitudes on the exact model's free DOFs), largest entry 1.
    a : ndarray, complex
        Normalisation constants of the non-linear problem, a_n = phi_n^T E'(s_n) phi_n
        (equal to psi_n^T A psi_n of the FE first-order form in the limit of a fine mesh).
    weight : ndarray
        2 for a conjugate pair, 1 for a real eigenvalue.
    start : ndarray, complex
        The FE eigenvalues the iterations started from.
    iterations : ndarray of int
    residual : ndarray
        ||E(s_n) phi_n|| / (||E(s_n)||_F ||phi_n||).
    """

    lam: np.ndarray
    phi: np.ndarray
    a: np.ndarray
    weight: np.ndarray
    start: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    timings: dict = field(default_factory=dict)


def solve_eigen(structure, s0, x0=None, tol=1e-12, maxit=30, n_start=8, max_step=0.1):
    """One complex eigenpair of the non-linear eigenvalue problem E(s) x = 0 (paper eq. 3).

    Newton's method on ``F(x, s) = [E(s) x; e_k^T x - 1] = 0`` (Jacobian
    ``[[E(s), E'(s) x], [e_k^T, 0]]``), quadratically convergent to a simple eigenvalue
    near the start; ``k`` is the largest entry of the start vector.

    Parameters
    ----------
    structure : ExactStructure
    s0 : complex
        Starting eigenvalue (e.g. an FE eigenvalue, ``ModalBasis.lam``).
    x0 : ndarray, optional
        Starting eigenvector on the structure's free DOFs; default: ``n_start`` steps of
        inverse iteration on the linearised pencil ``E(s0) x = -d E'(s0) x`` (the
        eigenvector whose eigenvalue is nearest ``s0``) and the Rayleigh-functional update
        ``s0 - x^T E x / x^T E' x``.
    tol : float
        Relative tolerance on the eigenvalue update.
    maxit : int
    n_start : int
        Inverse-iteration steps for the default start vector.
    max_step : float
        Newton steps are shortened to at most ``max_step |s|`` (keeps the iteration near its start).

    Returns
    -------
    s : complex
        Eigenvalue.
    x : ndarray, complex
        Eigenvector, largest entry 1.
    a : complex
        Normalisation constant ``x^T E'(s) x`` (generalises ``psi^T A psi``).
    info : dict
        ``iterations``, ``residual``, ``converged``.
    """
    s = complex(s0)
    n = structure.n_dof
    if x0 is None:
        # inverse iteration on the linearised pencil E(s0) + d E'(s0): converges to the
        # eigenvector of the increment d nearest 0, i.e. of the eigenvalue nearest s0
        E0, dE0 = structure.matrix_and_derivative(s, sparse=True)
        lu = sla.splu(E0)
        x0 = np.random.default_rng(0).standard_normal(n) + 0j
        for _ in range(n_start):
            x0 = lu.solve(dE0 @ x0)
            x0 /= np.linalg.norm(x0)
        s = s - (x0 @ (E0 @ x0)) / (x0 @ (dE0 @ x0))
    x = np.asarray(x0, complex).copy()
    k = int(np.argmax(np.abs(x)))
    x = x / x[k]
    row = sp.csr_matrix(([1.0], ([0], [k])), shape=(1, n))
    converged = False
    for it in range(1, maxit + 1):
        E, dE = structure.matrix_and_derivative(s, sparse=True)
        J = sp.bmat([[E, sp.csc_matrix((dE @ x)[:, None])], [row, None]], format="csc")
        rhs = np.concatenate([-(E @ x), [0.0]])
        d = sla.splu(J).solve(rhs)
        if abs(d[n]) > max_step * abs(s):
            d *= max_step * abs(s) / abs(d[n])
        x = x + d[:n]
        s = s + d[n]
        if abs(d[n]) <= tol * max(abs(s), 1.0) and np.max(np.abs(d[:n])) <= 1e3 * tol:
            converged = True
            break
    E, dE = structure.matrix_and_derivative(s, sparse=True)
    j = int(np.argmax(np.abs(x)))
    x = x / x[j]
    a = x @ (dE @ x)
    res = np.linalg.norm(E @ x) / (sla.norm(E) * np.linalg.norm(x))
    return s, x, a, {"iterations": it, "residual": float(res), "converged": converged}


def exact_modes(model, n_modes=20, start=None, fe_mesh=(8, 4), tol=1e-12, maxit=30):
    """Lowest complex modes of the exact track (roots of det E_t(s) = 0, paper eq. 3).

    The FE model (:func:`railtrack.dynamics.modal.modal_analysis`) on a fine mesh gives the starting
    eigenvalues and eigenvectors (restricted to the exact nodes); Newton's method
    (:func:`solve_eigen`) converges each to the exact eigenpair.

    Parameters
    ----------
    model : Model, mapping, TrackModel or ExactTrack
    n_modes : int
        Number of FE mode pairs to start from.
    start : ModalBasis, optional
        FE modes to start from, with the FE track as ``(track, basis)``; default: a new
        FE model with ``fe_mesh = (elements_per_bay, elements_per_segment)``.
    fe_mesh : tuple of int

    Returns
    -------
    ExactModes

    Raises
    ------
    ModelError
        If an iteration fails to converge or two starts converge to the same eigenvalue.
    """
    from railtrack.dynamics.modal import modal_analysis
    from railtrack.track.assembly import TrackModel

    t0 = time.perf_counter()
    ex = model if isinstance(model, ExactTrack) else ExactTrack(model)
    if start is None:
        fe = TrackModel(_with_mesh(ex.model, *fe_mesh))
        basis = modal_analysis(fe, n_modes=n_modes)
    else:
        fe, basis = start
    t1 = time.perf_counter()
    dof_map = ex.fe_dof_map(fe)
    lam, vec, a, its, res = [], [], [], [], []
    for i, s0 in enumerate(basis.lam):
        s, x, an, info = solve_eigen(ex, s0, basis.phi[dof_map, i], tol=tol, maxit=maxit)
        if not info["converged"]:
            raise ModelError(f"exact eigenvalue iteration from FE mode {i} (s = {s0:.6g}) did not converge")
        if basis.weight[i] == 1 and abs(s.imag) <= 1e-9 * abs(s):
            s, x = complex(s.real), x.real + 0j
        lam.append(s)
        vec.append(x)
        a.append(an)
        its.append(info["iterations"])
        res.append(info["residual"])
    lam = np.array(lam)
    for i in range(len(lam)):
        close = np.abs(lam - lam[i]) <= 1e-8 * np.abs(lam[i])
        if close.sum() > 1:
            raise ModelError(
                f"FE modes {np.flatnonzero(close).tolist()} converged to the same exact eigenvalue {lam[i]:.8g}"
            )
    t2 = time.perf_counter()
    return ExactModes(
        lam=lam,
        phi=np.array(vec).T,
        a=np.array(a),
        weight=np.asarray(basis.weight),
        start=np.asarray(basis.lam),
        iterations=np.array(its),
        residual=np.array(res),
        timings={"fe_start": t1 - t0, "newton": t2 - t1},
    )


# ---------------------------------------------------------------------------------- FE comparison
def _fe_rail_row(fe, p):
    k = int(np.argmin(abs(fe.rail_x - p)))
    if abs(fe.rail_x[k] - p) > 1e-9:
        raise ModelError(
            f"x = {p} m is not a rail node of the FE mesh ({fe.params.rail.elements_per_bay} elements per bay)"
        )
    return fe.rail_w_dofs[k]


def fe_receptance(model, omega, x, x_response=None, elements_per_bay=None, elements_per_segment=None):
    """FE rail receptance (:func:`railtrack.track.receptance.receptance`) at rail nodes, for comparison.

    Parameters
    ----------
    model : Model, mapping or TrackModel
    omega : array_like
        Angular frequencies [rad/s].
    x : float
        Load position (an FE rail node) [m].
    x_response : float or sequence of float, optional
        Response positions (FE rail nodes; default the load point).
    elements_per_bay, elements_per_segment : int, optional
        Override the model's FE mesh density.

    Returns
    -------
    ndarray, complex, shape (n_omega,) or (n_omega, n_response)
    """
    from railtrack.track.assembly import TrackModel

    fe = TrackModel(_with_mesh(model, elements_per_bay, elements_per_segment))
    xr = x if x_response is None else x_response
    rows = [_fe_rail_row(fe, p) for p in np.atleast_1d(xr)]
    H = receptance(fe, omega, fe.load_vector(x), rows)
    return H[:, 0] if np.ndim(xr) == 0 else H


def _exact_point_receptances(ex, omega, points):
    ex = ex if all(ex._node_at(p) >= 0 for p in points) else ex.with_rail_points(points)
    dofs = [ex.rail_dof(p) for p in points]
    F = np.zeros((ex.n_dof, len(points)), complex)
    F[dofs, np.arange(len(points))] = 1.0
    return np.array([ex.solve(1j * w, F)[dofs, np.arange(len(points))] for w in omega])


def receptance_comparison(model, f_max=3000.0, n_freq=600, meshes=((4, 2), (16, 8)), sleeper=None, f_min=5.0):
    """Rail point receptances, exact (eq. 2) and FE for several mesh densities, 0 to f_max.

    Two points near the middle of the track: over sleeper ``sleeper`` (1-based; default
    the middle one) and midway between it and the next.

    Parameters
    ----------
    model : dict
        Model mapping (see :mod:`railtrack.model.parameters`).
    f_max, f_min : float
        Frequency range [Hz].
    n_freq : int
        Number of frequencies (linearly spaced).
    meshes : sequence of (elements_per_bay, elements_per_segment)
        FE mesh densities to compare.
    sleeper : int, optional

    Returns
    -------
    dict
        ``frequency`` [Hz], ``exact`` (n_freq, 2) and ``fe`` {mesh: (n_freq, 2)} receptances [m/N],
        ``f_pp`` (pinned-pinned frequency [Hz]), ``points`` [m], ``sleeper`` and ``track`` (the
        :class:`ExactTrack`).
    """
    from railtrack.track.assembly import TrackModel

    ex = ExactTrack(model)
    n, S = ex.n_bays, ex.spacing
    j = sleeper if sleeper is not None else max(1, n // 2)
    if not 1 <= j < n:
        raise ModelError(f"sleeper must be in 1..{n - 1} (a midspan follows it), got {sleeper}")
    points = (j * S, (j + 0.5) * S)
    f = np.linspace(f_min, f_max, n_freq)
    w = 2 * np.pi * f
    H_fe = {}
    for m in meshes:
        fe = TrackModel(_with_mesh(ex.model, *m))
        loads = np.stack([fe.load_vector(p) for p in points], axis=1)
        H = receptance(fe, w, loads, [_fe_rail_row(fe, p) for p in points])
        H_fe[tuple(m)] = H[:, np.arange(len(points)), np.arange(len(points))]
    return {
        "frequency": f,
        "exact": _exact_point_receptances(ex, w, points),
        "fe": H_fe,
        "f_pp": ex.pinned_pinned_frequency,
        "points": points,
        "sleeper": j,
        "track": ex,
    }
