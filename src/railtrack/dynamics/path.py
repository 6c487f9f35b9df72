"""The wheel's path over the track: time grid, positions, interpolation and the flexibilities along it.

Element-interior flexibility: the rail elements' shape functions solve the homogeneous
beam equations, so N(X) u misses the local deflection of the element under a load
inside it, that of a clamped-clamped beam of the element length loaded at X (for a
Timoshenko rail up to L/(4 kappa G A) at midspan). Besides the (small) bias, that makes
the wheel's path N(X) u(X) kink by about 2 F/(kappa G A) at every rail node, so each
node crossing hits the wheel with a velocity jump ~ 2 v F/(kappa G A): spurious
contact-force ripple at v/L_e, growing with speed and not vanishing with mesh
refinement. The exact local flexibility g_e(X) is added in series with the contact
(static references included), which makes the path smooth and the maxima mesh-converged.
It is applied with every contact law (for an Euler-Bernoulli rail g_e <= L^3/(192 EI) is
negligible).
"""

from __future__ import annotations

import math

import numpy as np

from railtrack.dynamics.irregularity import contact_irregularity
from railtrack.model.typed import Model
from railtrack.runtime.lazy import lazy_module
from railtrack.track.assembly import TrackModel, unit_columns

sp = lazy_module("scipy.sparse")


class WheelPath:
    """Time grid, wheel positions and interpolation vectors along the run."""

    def __init__(self, track: TrackModel, model: Model):
        w, s = model.wheel, model.solver
        S = track.spacing
        self.x_start, self.x_end = w.entry_bay * S, w.exit_bay * S
        self.speed = w.speed
        duration = (self.x_end - self.x_start) / self.speed
        n = max(1, int(math.ceil(duration / s.time_step - 1e-9)))
        self.dt = duration / n
        self.time = np.arange(n + 1) * self.dt
        self.x = np.minimum(self.x_start + self.speed * self.time, self.x_end)
        self.dofs, self.N, self.dN, self.d2N = track.interpolation(self.x, derivatives=True)
        # element-interior flexibility under the wheel (module docstring), with every contact law
        self.g_elem = element_flexibility(track, self.x)
        self.model = model
        self.r = self.irregularity(self.x)
        self.load_factor = load_ramp(self.x - self.x_start, s.ramp_length * S if s.start == "ramp" else 0.0)

    def irregularity(self, x):
        """Rail dip plus wheel radius loss at the contact [m] (railtrack.dynamics.irregularity)."""
        return contact_irregularity(self.model, x, self.x_start)

    def __len__(self):
        return len(self.time)


def load_ramp(distance, length):
    """Fraction of the static wheel load applied after rolling ``distance`` [m] (``solver.start: ramp``).

    The load rises from 0 to 1 over ``length`` [m] as the integral of a Blackman window:
    every derivative is continuous at both ends and the spectrum of its rate falls below
    1e-3 of its mean beyond three times the inverse ramp duration, so a ramp long against
    the periods of the wheel-on-track mode and of its beat with the sleeper passing
    (about 26 ms and 60 ms on the centre-point track at 100 km/h) builds up the steady
    moving-load response with almost no free vibration. ``length`` 0: the full load at once.
    """
    d = np.asarray(distance, dtype=float)
    if length <= 0.0:
        return np.ones_like(d)
    tau = np.clip(d / length, 0.0, 1.0)
    two_pi = 2.0 * np.pi
    return (0.42 * tau - 0.5 * np.sin(two_pi * tau) / two_pi + 0.08 * np.sin(2 * two_pi * tau) / (2 * two_pi)) / 0.42


def element_flexibility(track: TrackModel, x) -> np.ndarray:
    """Local flexibility [m/N] of the rail element at x: clamped-clamped deflection under a unit load at x.

    Condenses the exact (Timoshenko or Euler-Bernoulli) stiffness of the two parts of the
    element, lengths a = xi L and b = (1 - xi) L, on the loaded point; zero at the nodes.
    Euler-Bernoulli: a^3 b^3 / (3 EI L^3).
    """
    _, xi = track.rail_element_at(np.atleast_1d(x))
    L, EI, kGA = track.rail_element_length, track.rail_EI, track.rail_kGA
    out = np.zeros(xi.shape)
    inside = (xi > 1e-9) & (xi < 1.0 - 1e-9)
    a, b = xi[inside] * L, (1.0 - xi[inside]) * L

    def end_block(l, sign):
        phi = 12.0 * EI / (kGA * l * l) if np.isfinite(kGA) else 0.0 * l
        c = EI / ((1.0 + phi) * l**3)
        return 12.0 * c, sign * 6.0 * l * c, (4.0 + phi) * l * l * c

    kww_a, kwp_a, kpp_a = end_block(a, -1.0)  # right end of the left part
    kww_b, kwp_b, kpp_b = end_block(b, 1.0)  # left end of the right part
    kww, kwp, kpp = kww_a + kww_b, kwp_a + kwp_b, kpp_a + kpp_b
    out[inside] = kpp / (kww * kpp - kwp * kwp)
    return out


class PathFlexibility:
    """Static flexibility K^-1 as seen by the wheel along its path and by the evaluated sections.

    For a symmetric flexibility G (K^-1, or the residual flexibility G_res of the truncated
    modes) the wheel at step k sees N_k^T G[d_k, d_k] N_k, d_k the four DOFs of the rail
    element under it, and stress section s sees (D G)[s, d_k] N_k = (G D^T)[d_k, s] N_k.
    So only the diagonal 4x4 element blocks of G along the path and the columns G D^T of
    the evaluated sections are formed (K^-1 in batches of ``batch`` columns): memory
    O(n_dof x batch), never G's columns on every rail DOF.

    Attributes
    ----------
    elem_dofs : ndarray, shape (n_el, 4)
        DOFs of the rail elements the wheel passes; ``step_elem`` maps step -> row.
    Kinv_blocks : ndarray, shape (n_el, 4, 4)
        K^-1[d, d] for each of them.
    Kinv_DT : dict
        K^-1 D^T (n_dof, n_sections) per stress operator.
    """

    def __init__(self, track: TrackModel, path: WheelPath, ops: dict, sections: dict, batch: int = 256):
        self.path, self.ops = path, ops
        self.bays = sections["bay"]
        self.side = track.wheel_side(path.x, self.bays)  # which element of each bay carries the wheel
        self.elem_dofs, self.step_elem = np.unique(path.dofs, axis=0, return_inverse=True)
        self.step_elem = self.step_elem.ravel()
        self._index = {tuple(d): i for i, d in enumerate(self.elem_dofs)}
        self.Kinv_blocks = self.element_blocks(track.K_factor.solve, track.n_dof, self.elem_dofs, batch)
        self.Kinv_DT = {name: track.K_factor.solve(op.D.T.toarray()) for name, op in ops.items()}

    @staticmethod
    def element_blocks(solve, n_dof, elem_dofs, batch=256):
        """G[d, d] for each row d of ``elem_dofs``; ``solve(X)`` = G X for dense X (n_dof, m)."""
        out = np.empty((len(elem_dofs), 4, 4))
        for b0 in range(0, len(elem_dofs), batch):
            d = elem_dofs[b0 : b0 + batch]
            cols = np.unique(d)
            Y = solve(unit_columns(n_dof, cols))
            out[b0 : b0 + batch] = Y[d[:, :, None], np.searchsorted(cols, d)[:, None, :]]
        return out

    def point(self, blocks):
        """N_k^T G[d_k, d_k] N_k at every step, from element blocks of G."""
        N = self.path.N
        return np.einsum("ki,kij,kj->k", N, blocks[self.step_elem], N)

    def influence(self, GDT):
        """Stress per unit wheel load at every step, (n_t, n_sections), from G D^T."""
        return np.einsum("kjs,kj->ks", GDT[self.path.dofs], self.path.N)

    def residual(self, basis):
        """Element blocks and G_res D^T of the residual flexibility of a modal basis.

        G_res = K^-1 + sum_kept weight Re(phi phi^T / (lambda a)) (ModalBasis.residual_static).
        """
        d = basis.weight / (basis.lam * basis.a)
        P = basis.phi[self.elem_dofs]  # (n_el, 4, r)
        blocks = self.Kinv_blocks + np.einsum("eir,r,ejr->eij", P, d, P).real
        GDT = {
            name: KD + ((basis.phi * d) @ (basis.phi.T @ self.ops[name].D.T.toarray())).real
            for name, KD in self.Kinv_DT.items()
        }
        return blocks, GDT

    def residual_block_at(self, dofs, blocks, basis):
        """G_res[dofs, dofs] of one element (LSODA's positions between the steps)."""
        i = self._index.get(tuple(dofs))
        if i is not None:
            return blocks[i]
        return self.element_blocks(basis.residual_static, basis.phi.shape[0], np.asarray(dofs)[None])[0]


def path_interpolation(dofs, *shapes):
    """Sparse (m, n_used) matrices of shape-function values s (m, 4) of m steps on the DOFs they touch.

    ``S @ X[used]`` is sum_i s[k, i] X[dofs[k, i]] at every step k (``on_path``): no (m, 4, r)
    gather of the mode shapes (gathering rows of phi step by step, from ARPACK's column-major array,
    cost more than all else of a modal step).

    Returns
    -------
    used : ndarray
        The DOFs the steps touch.
    matrices : list of scipy.sparse.csr_matrix
        One per shape array.
    """
    used, local = np.unique(dofs, return_inverse=True)
    rows = np.arange(0, dofs.size + 1, dofs.shape[1])
    shape = (len(dofs), len(used))
    return used, [sp.csr_matrix((s.ravel(), local.ravel(), rows), shape=shape) for s in shapes]


def on_path(S, X):
    """S @ X for a real sparse S and complex X, as one real product on X's (real, imaginary) pairs."""
    return (S @ np.ascontiguousarray(X).view(float)).view(complex)


def contact_vectors(basis, path, k0, k1):
    """g = N^T phi / a (modal load per unit contact force) and c = N^T phi w (rail deflection
    under the wheel = Re(c . z)) of steps k0..k1-1 of a wheel path."""
    used, (S,) = path_interpolation(path.dofs[k0:k1], path.N[k0:k1])
    P = basis.phi[used]
    r = P.shape[1]
    gc = on_path(S, np.hstack([P / basis.a, P * basis.weight]))  # scaled on the few DOFs, not per step
    return gc[:, :r], gc[:, r:]


def chunks(n, size):
    """Consecutive step ranges [k0, k1) covering 0..n."""
    return [(k0, min(n, k0 + size)) for k0 in range(0, n, size)]
