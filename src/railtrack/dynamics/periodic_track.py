"""The infinite periodic track in the frequency domain: one bay, exact members, Floquet-Bloch.

The track is an infinite uniform rail on identical supports at x = j L (pad in series with a
half sleeper on its two-zone Winkler bed). One bay is cut into ``n_samples`` equal exact rail
members (:func:`railtrack.dynamics.exact.member_stiffness`, Timoshenko or Euler-Bernoulli) whose
nodes x_k = k L / n_samples are the positions where the moving wheel is sampled. A field that is
Bloch-periodic over a bay, u(x + L) = e^{i phi} u(x), is on this uniform chain of members a sum
of the ``n_samples`` sub-Bloch waves e^{i theta_p k}, theta_p = (phi + 2 pi p) / n_samples, each
carried by a 2 x 2 dynamic stiffness

    K_p = K_11 + K_22 + K_12 e^{i theta_p} + K_21 e^{-i theta_p}

(K_ab the 2 x 2 blocks of the member stiffness), so the free rail's Bloch receptance between
nodes is a discrete Fourier sum, and the one support per bay is a rank-one (Sherman-Morrison)
correction with its exact dynamic stiffness K_s(omega) = 1 / (1 / (k_pad + i omega c_pad) + alpha_s),
alpha_s the rail-seat receptance of the exact half sleeper (:func:`support`).

A distributed pad (``track.pad.model: distributed``) has no series stiffness K_s: its rail members and the
Woodbury correction over the pad zone are :mod:`railtrack.dynamics.periodic_pads`, which takes the half
sleeper from here (``support(..., pad=False)``: its rail-seat receptance alpha_s) and the whole 2 x 2 K_p^-1
(:meth:`BlochKernel.inverse`).

Nothing here is meshed: the members are exact at every frequency, the sleeper too (its own exact
members, one per interval between the segment edges, the centre-portion edge and the rail seat).
The sleeper's bending moments at the rail seat (sigma_A) and at the centre (sigma_B) come from
the end forces of those exact members, so they include the members' inertia.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from railtrack.errors import ModelError
from railtrack.model.sections import sleeper_segments
from railtrack.model.typed import Track
from railtrack.track.assembly import rigid_sleeper_properties, sleeper_element_properties, sleeper_stations
from railtrack.track.exact_members import ExactStructure, member_stiffness

__all__ = ["RailBeam", "Support", "rail_beam", "support", "support_on_grid", "BlochKernel", "point_receptance"]


@dataclass(frozen=True)
class RailBeam:
    """Rail properties per length (``kGA = inf``: Euler-Bernoulli) and an optional uniform foundation
    (``k_f`` [N/m^2], ``c_f`` [N s/m^2]; zero on the railway track, used for the closed-form check)."""

    EI: float
    kGA: float
    rhoA: float
    rhoI: float
    k_f: float = 0.0
    c_f: float = 0.0
    foot_modulus: float = np.inf  # W_foot [m^3]


def rail_beam(track: Track) -> RailBeam:
    """The rail of a typed track as a :class:`RailBeam` (same properties as the FE and exact tracks)."""
    r = track.rail
    sec = r.section
    timo = r.theory == "timoshenko"
    return RailBeam(
        EI=r.youngs_modulus * sec.second_moment,
        kGA=r.shear_coefficient * r.shear_modulus * sec.area if timo else np.inf,
        rhoA=sec.mass_per_length,
        rhoI=sec.density * sec.second_moment if timo else 0.0,
        foot_modulus=sec.section_modulus_foot,
    )


@dataclass
class Support:
    """One support (pad on a half sleeper) as seen from the rail, at a set of angular frequencies.

    ``stiffness`` K_s(omega) [N/m] relates the pad force to the rail deflection over the sleeper;
    ``sigma_rail_seat`` and ``sigma_sleeper_centre`` [Pa/N] are the sleeper's stresses per unit
    (downward) pad force (None for rigid sleepers or no sleepers).
    """

    stiffness: np.ndarray
    sigma_rail_seat: np.ndarray | None
    sigma_sleeper_centre: np.ndarray | None
    #: largest relative error of the interpolated sleeper response at its check frequencies (0: exact everywhere)
    interpolation_error: float = 0.0
    #: the half sleeper's rail-seat receptance alpha_s [m/N] (without the pad)
    seat_receptance: np.ndarray | None = None


class SleeperModel:
    """The exact half sleeper of a typed track: members between its stations, centre rotation fixed."""

    def __init__(self, track: Track):
        self.track = track
        segments = sleeper_segments(track)[0]
        s_ = track.sleeper
        self.beam = s_.model == "beam"
        if not self.beam:
            self.rigid = rigid_sleeper_properties(track, segments)
            return
        y = sleeper_stations(track, segments, 1)
        self.props = sleeper_element_properties(track, segments, y)
        n = len(y)
        self.structure = st = ExactStructure(2 * n)
        for e, (L, EIs, kGAs, rA, rI, kf, cf, _seg) in enumerate(self.props):
            st.add_member([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], L, EIs, kGAs, rA, rI, kf, cf)
        st.fix(1)  # symmetry plane at the sleeper centre: no rotation
        st.finalise()
        self.seat = int(np.argmin(abs(y - s_.rail_seat)))
        self.seat_dof = int(st.free_index[2 * self.seat])

    def _member(self, e, s):
        L, EIs, kGAs, rA, rI, kf, cf, _ = self.props[e]
        return member_stiffness(s, L, EIs, kGAs, rA, rI, kf, cf)

    def _end_dofs(self, e):
        return self.structure.free_index[np.arange(2 * e, 2 * e + 4)]

    def response(self, omega, recovery: str = "exact"):
        """Rail-seat receptance [m/N] and the stresses [Pa/N] per unit seat force at ``omega``.

        ``recovery``: ``exact`` takes the moments from the exact members' dynamic end forces;
        ``static`` from their static stiffness times the same displacements, i.e. without the members'
        inertia loads (as the FE stress operators do; for the sigma_B diagnosis, docs/periodic.md).
        """
        omega = np.asarray(omega, float)
        s = 1j * omega
        if not self.beam:
            m_s, k_s, c_s = self.rigid
            return 1.0 / (k_s + s * c_s + s * s * m_s), None, None
        st = self.structure
        # every member's exact stiffness once: assembled into E(s) and reused for the end moments
        p = np.array([q[:7] for q in self.props], float)
        unique, which = np.unique(p, axis=0, return_inverse=True)  # equal segments: one evaluation
        Km = member_stiffness(s[..., None], *unique.T)[..., which.ravel(), :, :]  # (..., n_members, 4, 4)
        n = st.n_dof
        E = np.zeros(s.shape + (n, n), complex)
        for e in range(len(self.props)):
            d = self._end_dofs(e)
            ok = np.flatnonzero(d >= 0)
            E[..., d[ok][:, None], d[ok][None, :]] += Km[..., e, ok[:, None], ok[None, :]]
        f = np.zeros(n, complex)
        f[self.seat_dof] = 1.0
        u = np.linalg.solve(E, np.broadcast_to(f, E.shape[:-1])[..., None])[..., 0]
        Kr = Km if recovery == "exact" else np.broadcast_to(member_stiffness(0.0, *p.T), Km.shape)

        def moment(e, row):
            d = self._end_dofs(e)
            vals = np.where(d >= 0, u[..., np.maximum(d, 0)], 0.0)
            return np.einsum("...j,...j->...", Kr[..., e, row, :], vals)

        i = self.seat
        # sagging moment at the seat: the average of -(end moment) on its left and +(start moment) on its right
        sag_seat = 0.5 * (-moment(i - 1, 3) + moment(i, 1))
        sigma_A = sag_seat / self.props[i][7].section_modulus_bottom
        sigma_B = -moment(0, 1) / self.props[0][7].section_modulus_top  # top fibre tension = -sagging / W_top
        return u[..., self.seat_dof], sigma_A, sigma_B


def _refuse_series_pad(track: Track):
    """A distributed pad has no point-pad series stiffness K_s: the callers that need one refuse it."""
    if track.pad.model != "point":
        raise ModelError(
            f"solver.method = periodic: this code path needs track.pad.model = point, got {track.pad.model!r}: a "
            "distributed pad spreads the support over track.pad.width of rail, so there is no series stiffness K_s "
            "of a point support; the single-wheel periodic steady state runs distributed pads through "
            "railtrack.dynamics.periodic_pads, other paths (several wheels) need solver.method = modal or direct"
        )


def _with_pad(track: Track, omega, alpha, sA, sB, error=0.0) -> Support:
    """The point pad in series with the half sleeper of receptance ``alpha``."""
    pad = track.pad.stiffness + 1j * np.asarray(omega, float) * track.pad.damping
    return Support(1.0 / (1.0 / pad + alpha), sA, sB, interpolation_error=error, seat_receptance=alpha)


def support(track: Track, omega, recovery: str = "exact", pad: bool = True) -> Support:
    """Dynamic stiffness of the pad on the half sleeper, and the sleeper stresses per pad force.

    ``pad=False``: the half sleeper alone (``seat_receptance`` alpha_s, ``stiffness`` None), for any
    ``track.pad.model`` (the distributed pad enters through :mod:`railtrack.dynamics.periodic_pads`);
    ``pad=True`` needs point pads.
    """
    if pad:
        _refuse_series_pad(track)
    alpha, sA, sB = SleeperModel(track).response(omega, recovery)
    if not pad:
        return Support(None, sA, sB, seat_receptance=alpha)
    return _with_pad(track, omega, alpha, sA, sB)


#: largest spacing of the frequencies [Hz] at which the sleeper is evaluated exactly when it is interpolated
SLEEPER_GRID_HZ = 6.0
#: largest relative error of the interpolated sleeper response (at its check frequencies) kept; above: a finer grid
SLEEPER_INTERPOLATION_TOLERANCE = 1e-5
#: nodes of the local Lagrange interpolant of the sleeper response (even: as many on each side of the interval)
SLEEPER_STENCIL = 8


def _lagrange_weights(step, points=SLEEPER_STENCIL):
    """Lagrange weights of the nodes j - points/2 + 1 .. j + points/2 for the points j + q/step, q = 0..step-1:
    shape (step, points)."""
    u = np.arange(step)[:, None] / step
    x = np.arange(points) - (points // 2 - 1)  # node offsets
    W = np.ones((step, points))
    for a in range(points):
        for b in range(points):
            if a != b:
                W[:, a] *= (u[:, 0] - x[b]) / (x[a] - x[b])
    return W


def _interpolated_sleeper(sleeper, d_omega, n, step, recovery):
    """The sleeper's (receptance, sigma_A, sigma_B) at r d_omega, r < n, from every ``step``-th frequency; and the
    largest relative error at the check frequencies (midpoints of every fourth coarse interval)."""
    P = SLEEPER_STENCIL
    left = P // 2 - 1  # nodes left of an interval's start; the response at -omega is the conjugate of +omega
    J = -(-n // step)  # intervals 0..J-1 cover r = 0..n-1; nodes 0..J + P/2 - 1
    nodes = np.arange(J + P // 2) * step
    checks = np.arange(0, J, 4) * step + step // 2
    exact = sleeper.response(np.r_[nodes, checks] * d_omega, recovery)
    W = _lagrange_weights(step, P)
    out, error = [], 0.0
    for q in exact:
        if q is None:
            out.append(None)
            continue
        v = np.r_[np.conj(q[left:0:-1]), q[: len(nodes)]]  # nodes -left .. J + P/2 - 1
        stencil = np.stack([v[i : i + J] for i in range(P)], axis=1)  # (J, P): the nodes of interval j
        full = (stencil @ W.T).ravel()  # r = j step + q', r = 0..J step - 1
        err = np.abs(full[checks] - q[len(nodes) :]).max() / np.abs(q[: len(nodes)]).max()
        error = max(error, float(err))
        out.append(full[:n])
    return out, error


def support_on_grid(track: Track, d_omega: float, n: int, recovery: str = "exact", pad: bool = True) -> Support:
    """:func:`support` at omega_r = r d_omega, r = 0..n-1, with the sleeper interpolated where that is safe.

    The half sleeper's response (rail-seat receptance and stresses per unit force) is smooth in frequency
    (its modes are damped by the ballast). When the grid is finer than ``SLEEPER_GRID_HZ``, the sleeper
    is evaluated exactly on every ``step``-th frequency (step a power of two, the coarse spacing at most
    ``SLEEPER_GRID_HZ``) and interpolated by local Lagrange polynomials (``SLEEPER_STENCIL`` nodes; the
    response at -omega is the conjugate). The interpolation is checked against the exact response at the
    midpoints of every fourth coarse interval; if any quantity is off there by more than
    ``SLEEPER_INTERPOLATION_TOLERANCE`` of its largest magnitude, the step is halved (down to the exact
    sleeper at every frequency). The pad enters exactly; ``pad=False``: the sleeper alone (:func:`support`).
    """
    if pad:
        _refuse_series_pad(track)
    step = 1
    while 2 * step * d_omega <= 2 * np.pi * SLEEPER_GRID_HZ and 2 * step < n // SLEEPER_STENCIL:
        step *= 2
    omega = np.arange(n) * d_omega
    sleeper = SleeperModel(track)
    if not sleeper.beam:  # a rigid sleeper costs nothing to evaluate exactly
        return support(track, omega, recovery, pad)
    while step >= 2:
        (alpha, sA, sB), error = _interpolated_sleeper(sleeper, d_omega, n, step, recovery)
        if error <= SLEEPER_INTERPOLATION_TOLERANCE:
            if not pad:
                return Support(None, sA, sB, interpolation_error=error, seat_receptance=alpha)
            return _with_pad(track, omega, alpha, sA, sB, error)
        step //= 2
    return support(track, omega, recovery, pad)


class BlochKernel:
    """The free rail's sub-Bloch stiffnesses K_p of one bay at frequencies ``omega`` and Bloch phases ``phi``.

    Parameters
    ----------
    rail : RailBeam
    spacing : float
        Bay length L [m].
    n_samples : int
        Exact rail members (and sample nodes) per bay.
    omega, phi : ndarray, shape (n,)
        Angular frequency [rad/s] and Bloch phase per bay [rad] of each evaluation.

    Attributes
    ----------
    G : ndarray, complex, shape (n, n_samples, 2, 2)
        K_p^-1 for every sub-Bloch wave p: the (w, psi) response per unit (force, moment).
    K : ndarray, shape (n, 4, 4)
        The member stiffness (for end moments).
    theta : ndarray, shape (n, n_samples)
    """

    def __init__(self, rail: RailBeam, spacing: float, n_samples: int, omega, phi):
        self.n = n = int(n_samples)
        self.h = spacing / n
        omega = np.asarray(omega, float)
        self.phi = np.asarray(phi, float)
        K = member_stiffness(1j * omega, self.h, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f, rail.c_f)
        self.K = K
        self.theta = (self.phi[:, None] + 2 * np.pi * np.arange(n)[None, :]) / n
        e = np.exp(1j * self.theta)
        ie = 1.0 / e

        def entry(i, j):  # entry (i, j) of K_p = K11 + K22 + K12 e^{i theta} + K21 e^{-i theta}
            k = K[:, None, :, :]
            return k[..., i, j] + k[..., 2 + i, 2 + j] + k[..., i, 2 + j] * e + k[..., 2 + i, j] * ie

        a, b, c, d = entry(0, 0), entry(0, 1), entry(1, 0), entry(1, 1)
        det = a * d - b * c
        # the point pad needs only the response to a force: the first column of K_p^-1
        self.Gw = d / det
        self.Gpsi = -c / det
        self._entries = (a, b, c, d, det)
        # size of the free rail's response against its Bloch sum: the digits the support correction may cancel
        self.largest = np.abs(self.Gw).max(axis=-1)

    def inverse(self):
        """The whole K_p^-1, shape (n_freq, n_samples, 2, 2): (w, psi) per unit (force, moment)."""
        a, b, c, d, det = self._entries
        return np.stack([np.stack([d, -b], axis=-1), np.stack([-c, a], axis=-1)], axis=-2) / det[..., None, None]

    @property
    def G(self):
        """K_p^-1[:, 0] as shape (n_freq, n_samples, 2, 1)-compatible view: ``G[..., i, 0]``."""
        return np.stack([self.Gw, self.Gpsi], axis=-1)[..., None]

    def free_all(self, load_hat):
        """Free-rail (w, psi) at every node for the sub-Bloch load amplitudes ``load_hat`` (n_freq, n_samples).

        u_k = (1/n) sum_p e^{i theta_p k} K_p^-1 f_p, with e^{i theta_p k} = e^{i phi k / n} e^{2 pi i p k / n}:
        one inverse FFT over p. Returns shape (n_freq, n_samples, 2).
        """
        X = np.stack([self.Gw * load_hat, self.Gpsi * load_hat], axis=-1)
        twist = np.exp(1j * self.phi[:, None] * np.arange(self.n)[None, :] / self.n)
        return np.fft.ifft(X, axis=1) * twist[..., None]

    def free_nodes(self, nodes, load_hat):
        """:meth:`free_all` at the listed ``nodes`` only: shape (n_freq, len(nodes), 2).

        The same sum over p, as one small matrix product per component instead of an FFT over
        every node (the passage histories need three nodes of the bay).
        """
        k = np.asarray(nodes)
        E = np.exp(2j * np.pi * np.arange(self.n)[:, None] * k[None, :] / self.n) / self.n  # (n, K)
        twist = np.exp(1j * self.phi[:, None] * k[None, :] / self.n)
        return np.stack([((self.Gw * load_hat) @ E) * twist, ((self.Gpsi * load_hat) @ E) * twist], axis=-1)

    def green(self):
        """Free-rail (w, psi) at node k per unit force at node 0 of the same bay, every k: (n_freq, n_samples, 2)."""
        return self.free_all(np.ones_like(self.Gw))

    def free_node(self, k, load_hat):
        """Free-rail (w, psi) at node k for the sub-Bloch load amplitudes ``load_hat`` (n_freq, n_samples)."""
        ph = np.exp(1j * self.theta * k) / self.n
        return np.stack([(ph * self.Gw * load_hat).sum(axis=1), (ph * self.Gpsi * load_hat).sum(axis=1)], axis=-1)

    def free_column(self, k):
        """Free-rail (w, psi) at node k per unit force at node 0 of the same bay: shape (n_freq, 2)."""
        return self.free_node(k, np.ones_like(self.Gw))


@lru_cache(maxsize=16)
def direct_cell(rail: RailBeam, spacing: float, n_samples: int, omega: float, K_s: complex):
    """Bloch-periodic bay with phase 0 (every bay alike) at one frequency by a dense solve.

    Returns the (w, psi) at every node per unit force at every node, shape (n_samples, 2, n_samples)
    (cached: read only). Used at omega = 0, where the free rail's uniform translation (p = 0) is
    singular and only the support holds the bay.
    """
    n, h = n_samples, spacing / n_samples
    K = member_stiffness(1j * omega, h, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f, rail.c_f)
    k = np.arange(n)
    idx = np.stack([2 * k, 2 * k + 1, (2 * k + 2) % (2 * n), (2 * k + 3) % (2 * n)], axis=1)  # (n, 4)
    A = np.zeros((2 * n, 2 * n), complex)
    np.add.at(A, (idx[:, :, None], idx[:, None, :]), np.broadcast_to(K, (n, 4, 4)))
    A[0, 0] += K_s
    F = np.zeros((2 * n, n), complex)
    F[2 * k, k] = 1.0
    out = np.linalg.solve(A, F).reshape(n, 2, n)
    out.setflags(write=False)
    return out


def point_receptance(rail: RailBeam, spacing: float, sup_stiffness, omega, node: int, n_samples=64, n_phases=256):
    """Point receptance w(x_k)/F(x_k) [m/N] of the infinite periodic track at x_k = node L / n_samples.

    The Bloch receptance of the bay integrated over the Brillouin zone (trapezoidal rule on ``n_phases``
    phases, exponentially convergent for a damped track): the exact receptance of the infinite track,
    against which a long finite track is compared. ``sup_stiffness`` holds K_s at each ``omega``.
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    if np.any(omega <= 0):
        raise ModelError("point_receptance needs omega > 0 (the free rail's translation is singular at omega = 0)")
    phi = 2 * np.pi * np.arange(n_phases) / n_phases
    W, P = np.repeat(omega, n_phases), np.tile(phi, len(omega))
    ker = BlochKernel(rail, spacing, n_samples, W, P)
    Ks = np.repeat(np.asarray(sup_stiffness), n_phases)
    load = np.exp(-1j * ker.theta * node)  # unit force at node `node`
    w_k = ker.free_node(node, load)[:, 0]
    g_k0 = ker.free_node(node, np.ones_like(load))[:, 0]  # w(node) per unit force at 0
    g_0k = ker.free_node(0, load)[:, 0]  # w(0) per unit force at node
    g00 = ker.free_column(0)[:, 0]
    H = w_k - g_k0 * Ks / (1.0 + Ks * g00) * g_0k
    return H.reshape(len(omega), n_phases).mean(axis=1)
