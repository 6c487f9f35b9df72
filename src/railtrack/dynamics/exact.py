"""Eigen-solutions of the exact dynamic-stiffness track and its comparison with the finite elements.

The exact track (:class:`railtrack.track.exact.ExactTrack`, paper eq. 2) is the second,
mesh-free description of the half track. Here:

* :func:`solve_eigen` / :func:`exact_modes` -- the complex eigenvalues of eq. (3) by
  Newton's method on ``[E(s) x = 0, e_k^T x = 1]`` started from the FE modes, with the
  normalisation ``a_n = x_n^T E'(s_n) x_n`` of the non-linear problem;
* :func:`fe_receptance` / :func:`receptance_comparison` -- the FE receptance at rail
  positions and the exact-vs-FE comparison (drawn by :mod:`railtrack.plotting.receptance`).

Time factor ``e^{st}``: the roots ``s_n`` are directly comparable with
:attr:`railtrack.dynamics.modal.ModalBasis.lam`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from railtrack.dynamics.modal import EigenvalueProperties, modal_analysis
from railtrack.errors import ModelError
from railtrack.track.assembly import TrackModel
from railtrack.track.exact import ExactTrack, with_mesh
from railtrack.track.receptance import receptance

__all__ = ["ExactModes", "solve_eigen", "exact_modes", "fe_receptance", "receptance_comparison"]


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
    model : Model, TrackModel or ExactTrack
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
    t0 = time.perf_counter()
    ex = model if isinstance(model, ExactTrack) else ExactTrack(model)
    if start is None:
        fe = TrackModel(with_mesh(ex.model, *fe_mesh))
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
    model : Model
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

    fe = TrackModel(with_mesh(model, elements_per_bay, elements_per_segment))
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
    model : Model
        The parsed model (only ``track`` is used).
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
        fe = TrackModel(with_mesh(ex.model, *m))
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
