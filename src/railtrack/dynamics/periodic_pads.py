"""Distributed pads on the infinite periodic track (``solver.method: periodic``, ``track.pad.model: distributed``).

The time domain spreads each pad over ``track.pad.width`` of rail centred on its sleeper: a Winkler layer
k~ = (k_pad + i omega c_pad) / width per metre between the rail deflection w(x) and the rigid rail seat's
deflection w_s (docs/sleeper-and-pads.md, section 3). Its exact periodic counterpart (docs/periodic.md,
"Distributed pads"):

* The bay is the same uniform chain of ``n_samples`` exact rail members (nodes x_k = k L / n, the wheel's
  samples). Inside the pad zone [-width/2, width/2] around the sleeper at x = 0 a member carries the
  foundation k~ relative to w_s. A constant w_p = k~ w_s / (k~ + rhoA s^2) (psi_p = 0) solves the member's
  equations with that base (Timoshenko and Euler: Q = M = 0 for a constant w with psi = 0), so its end forces
  are K_m(s; k_f = k~) (d - d_p), d_p = w_p [1, 0, 1, 0], and the pad force on the seat, the integral of
  k~ (w - w_s), follows from the member's vertical equilibrium (sum of the end shear forces = integral of
  (k~ + rhoA s^2) (w - w_p)):

      P = a e.K_m.(d - a e w_s) - h a rhoA s^2 w_s,   a = k~ / (k~ + rhoA s^2),   e = [1, 0, 1, 0].

  So the member on its pad is the symmetric 5 x 5 dynamic stiffness (:func:`pad_piece`) on (d, w_s). A member
  that straddles a pad edge is two exact sub-members condensed onto its end nodes (:func:`pad_member`): the
  pad edges need not fall on nodes.
* The cell is the uniform free chain (:class:`railtrack.dynamics.periodic_track.BlochKernel`, its sub-Bloch
  Fourier sum) plus the pad members' change of stiffness on the nodes of the pad zone and the seat, whose
  half sleeper enters by its exact rail-seat receptance alpha_s. The seat is condensed (it carries no load):
  the rail-only change dK on the 2 x (nodes of the zone) rail DOFs is a Woodbury correction of the free
  chain per frequency, (K + P^H dK P)^-1 = G - G_J dK (I + G_JJ dK)^-1 G_J (:class:`PadBay`). The pad force
  is the seat's, P = w_s / alpha_s; the sleeper stresses per unit pad force are the point pad's.

Units: SI (N, m, s); receptances m/N, stiffnesses N/m.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from railtrack.errors import ModelError
from railtrack.track.exact_members import member_stiffness

__all__ = ["PadZone", "PadBay", "pad_piece", "pad_member", "pad_zone", "dense_cell", "EDGE_SNAP"]

#: a pad edge closer to a node than this share of a member is put on the node (a sub-member much shorter than
#: its neighbour costs the condensation digits, about (h / sub-length)^3); the pad width then moves by at most
#: 2 EDGE_SNAP L / n_samples, its total stiffness and damping stay k_pad and c_pad
EDGE_SNAP = 1e-3

#: |k~ + rhoA s^2| below this share of |k~| is the rail-on-pad resonance of an undamped pad (refused)
PAD_RESONANCE_TOLERANCE = 1e-9

_E = np.array([1.0, 0.0, 1.0, 0.0])  # the rigid translation of a member's end DOFs


def pad_piece(s, length, rail, k_f, c_f):
    """Exact 5 x 5 dynamic stiffness of a rail member of ``length`` on a pad layer (``k_f`` [N/m^2], ``c_f``
    [N s/m^2]) relative to the seat displacement w_s, on the DOFs [w(0), psi(0), w(h), psi(h), w_s].

    The rail's own foundation (``rail.k_f``, zero on the railway track) is fixed to the ground. Rows 0-3 are the
    end forces conjugate to the rail DOFs, row 4 minus the pad force on the seat (compression positive).
    """
    s = np.asarray(s, complex)
    k_t = k_f + s * c_f
    k_r = rail.k_f + s * rail.c_f + rail.rhoA * s * s  # what holds the rail besides the pad: inertia, own bed
    near = np.abs(k_t + k_r) <= PAD_RESONANCE_TOLERANCE * np.abs(k_t)
    if np.any(near):  # an undamped pad: the rail mass on the pad layer resonates, w_p / w_s is unbounded
        f = float(np.abs(np.asarray(s)[near].flat[0]) / (2 * np.pi))
        raise ModelError(
            f"track.pad.damping (here {c_f:g} N s/m per metre of pad): the rail on its undamped distributed pad "
            f"resonates at {f:.6g} Hz, a frequency of the periodic window, where the exact pad member is singular; "
            "allowed: track.pad.damping > 0 (or another wheel.speed)"
        )
    K = member_stiffness(s, length, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f + k_f, rail.c_f + c_f)
    a = k_t / (k_t + k_r)  # w_p / w_s: the particular solution under a moving seat
    Ke = K @ _E
    D = np.empty(s.shape + (5, 5), complex)
    D[..., :4, :4] = K
    D[..., :4, 4] = D[..., 4, :4] = -a[..., None] * Ke
    D[..., 4, 4] = a * a * (Ke @ _E) + length * a * k_r
    return D


def pad_member(s, pieces, rail, k_f, c_f):
    """5 x 5 dynamic stiffness of a rail member made of ``pieces`` ((length, on_pad) from its first node) on
    [w(0), psi(0), w(h), psi(h), w_s]: the exact sub-members condensed onto the end nodes (exact at every s)."""
    s = np.asarray(s, complex)
    if len(pieces) == 1:
        length, on = pieces[0]
        if on:
            return pad_piece(s, length, rail, k_f, c_f)
    P = len(pieces)
    nd = 2 * (P + 1) + 1
    seat = nd - 1
    A = np.zeros(s.shape + (nd, nd), complex)
    for i, (length, on) in enumerate(pieces):
        idx = np.array([2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3, seat])
        if on:
            A[..., idx[:, None], idx[None, :]] += pad_piece(s, length, rail, k_f, c_f)
        else:
            i4 = idx[:4]
            A[..., i4[:, None], i4[None, :]] += member_stiffness(
                s, length, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f, rail.c_f
            )
    keep = np.array([0, 1, 2 * P, 2 * P + 1, seat])
    inner = np.arange(2, 2 * P)
    if not len(inner):
        return A[..., keep[:, None], keep[None, :]]
    Aki = A[..., keep[:, None], inner[None, :]]
    Aii = A[..., inner[:, None], inner[None, :]]
    return A[..., keep[:, None], keep[None, :]] - Aki @ np.linalg.solve(Aii, np.swapaxes(Aki, -1, -2))


@dataclass(frozen=True)
class PadZone:
    """The rail members of the bay's chain under the pad of the sleeper at x = 0.

    ``members``: (member index j, pieces) for the members j = -m .. m-1 (member j spans [j h, (j + 1) h],
    negative j lie in the previous bay), pieces ((length, on_pad), ...) from its first node; ``nodes`` the
    nodes -m .. m they join; ``k_f``, ``c_f`` the pad layer per metre [N/m^2, N s/m^2] over ``width`` (the
    pad width with its edges snapped, :data:`EDGE_SNAP`).
    """

    spacing: float
    n_samples: int
    width: float
    k_f: float
    c_f: float
    members: tuple
    nodes: np.ndarray

    @property
    def q(self) -> int:
        """Rail DOFs of the zone (w, psi per node)."""
        return 2 * len(self.nodes)


@lru_cache(maxsize=32)
def pad_zone(spacing: float, n_samples: int, width: float, stiffness: float, damping: float) -> PadZone:
    """The :class:`PadZone` of a pad of ``width`` [m], ``stiffness`` k_pad [N/m], ``damping`` c_pad [N s/m]."""
    if not 0 < width <= spacing * (1 + 1e-12):
        raise ModelError(
            f"track.pad.width = {width:g} m: a distributed pad needs 0 < width <= track.sleeper_spacing = {spacing:g} m"
        )
    n = int(n_samples)
    h = spacing / n
    half = min(0.5 * width, 0.5 * spacing) / h  # in members
    if abs(half - round(half)) < EDGE_SNAP:
        half = float(round(half))
    half = max(half, EDGE_SNAP)  # a pad narrower than 2e-3 of a member is that narrow pad on its node
    m = int(np.ceil(half - 1e-12))
    members = []
    for j in range(-m, m):
        lo, hi = max(j, -half), min(j + 1, half)
        pieces = [(lo - j, False), (hi - lo, True), (j + 1 - hi, False)]
        members.append((j, tuple((length * h, on) for length, on in pieces if length > 1e-12)))
    w = 2 * half * h
    return PadZone(spacing, n, w, stiffness / w, damping / w, tuple(members), np.arange(-m, m + 1))


def zone_perturbation(zone: PadZone, rail, s, alpha, K_free):
    """The zone's change of stiffness with the seat condensed, at Laplace variables ``s`` (R,).

    ``alpha`` (R,) the half sleeper's rail-seat receptance, ``K_free`` (R, 4, 4) the free rail member.
    Returns ``dK`` (R, q, q) on the zone's rail DOFs (node-major, w then psi), ``seat`` (R, q) the pad force
    per zone displacement (P = seat . u_J, compression positive) and ``D`` {member: (R, 5, 5)}.
    """
    s = np.asarray(s, complex)
    q = zone.q
    m = -int(zone.nodes[0])
    Dz = np.zeros(s.shape + (q + 1, q + 1), complex)
    D, cache = {}, {}
    for j, pieces in zone.members:
        if pieces not in cache:
            cache[pieces] = pad_member(s, pieces, rail, zone.k_f, zone.c_f)
        D[j] = d = cache[pieces]
        rail_dofs = slice(2 * (j + m), 2 * (j + m) + 4)  # the member's end DOFs are consecutive: views, no gather
        Dz[..., rail_dofs, rail_dofs] += d[..., :4, :4] - K_free
        Dz[..., rail_dofs, q] += d[..., :4, 4]
        Dz[..., q, rail_dofs] += d[..., 4, :4]
        Dz[..., q, q] += d[..., 4, 4]
    alpha = np.asarray(alpha, complex)
    den = 1.0 + alpha * Dz[..., q, q]
    dK = Dz[..., :q, :q] - (alpha / den)[..., None, None] * Dz[..., :q, q, None] * Dz[..., None, q, :q]
    seat = -Dz[..., q, :q] / den[..., None]
    return dK, seat, D


class PadBay:
    """The bay with its distributed pad at frequencies ``omega`` and Bloch phases ``ker.phi`` (Woodbury).

    ``ker`` the free chain (:class:`~railtrack.dynamics.periodic_track.BlochKernel`) at ``omega``; ``alpha``
    (R,) the seat receptance. Node indices may be any integers (the Bloch field continues the bay).
    """

    def __init__(self, ker, zone: PadZone, rail, omega, alpha):
        self.ker, self.zone, self.n = ker, zone, ker.n
        self.phi = ker.phi
        self.dK, self.seat, self.D = zone_perturbation(zone, rail, 1j * np.asarray(omega, float), alpha, ker.K)
        self.X = np.fft.ifft(ker.inverse(), axis=1)  # (R, n, 2, 2): (1/n) sum_p e^{2 pi i p d / n} K_p^-1
        nodes = zone.nodes
        GJJ = self.green(nodes, nodes)  # (R, J, J, 2, 2)
        R, J = GJJ.shape[0], len(nodes)
        GJJ = GJJ.transpose(0, 1, 3, 2, 4).reshape(R, 2 * J, 2 * J)
        self.M = np.eye(2 * J) + GJJ @ self.dK

    def _twist(self, nodes):
        """e^{i phi k / n} at the nodes k: (R, len(nodes))."""
        return np.exp(1j * self.phi[:, None] * np.asarray(nodes, float)[None, :] / self.n)

    def green(self, k, l, rows=slice(None), cols=slice(None), left=None, right=None):
        """Free rail's (w, psi) at nodes ``k`` per unit (force, moment) at nodes ``l`` (any integers):
        (R, len(k), len(l), 2, 2), or the ``rows``/``cols`` components. The Bloch twist e^{i phi (k - l) / n}
        is the product of ``left`` (R, len(k)) and ``right`` (R, len(l)) factors (default e^{i phi k / n} and
        e^{-i phi l / n}; the moving frame passes its own)."""
        k, l = np.atleast_1d(k), np.atleast_1d(l)
        X = self.X[..., rows, cols]
        left = self._twist(k) if left is None else left
        right = 1.0 / self._twist(l) if right is None else right
        tw = left[:, :, None] * right[:, None, :]
        G = X[:, (k[:, None] - l[None, :]) % self.n]
        G *= tw.reshape(tw.shape + (1,) * (X.ndim - 2))
        return G

    def columns(self, time_phase=None):
        """U^T (R, q, n): w at node k per unit load on zone DOF a, stored [a, k]; V (R, q, n): zone DOF b per unit
        force at node l.

        ``time_phase`` (R, n) = e^{i omega_r t_k}: in the moving frame U is multiplied by it at k and V divided by
        it at l (the load at x_l = v t_l); None: the fixed bay. Both are shifted copies of one column of the free
        chain's receptance per zone node (it depends on k - l only): windows of it, not a gather.
        """
        n, nodes = self.n, self.zone.nodes
        m = -int(nodes[0])
        k = np.arange(n)
        tk, tj = self._twist(k), self._twist(nodes)
        out = tk if time_phase is None else tk * time_phase
        win = np.lib.stride_tricks.sliding_window_view

        def shifted(col):  # col (R, n, 2) over d = k - l mod n -> [r, node j, comp, k] = col[r, (k - j) mod n, comp]
            ext = np.moveaxis(col[:, np.arange(-m, n + m) % n], 1, -1)  # (R, 2, n + 2m): d = -m .. n + m - 1
            w = win(ext, n, axis=-1)  # (R, 2, 2m + 1, n): [..., s, k] is d = s + k - m, i.e. node j = m - s
            return np.moveaxis(w[:, :, ::-1], 1, 2)  # nodes -m .. m: s = 2m .. 0

        # U^T[a, k] = X[(k - j_a) mod n, 0, c_a] tw, V[b, l] = X[(j_b - l) mod n, c_b, 0] tw: the second is the
        # first for the reversed column X'(d) = X(-d)
        Ut = shifted(self.X[..., 0, :]) * (out[:, None, None, :] / tj[:, :, None, None])
        rev = self.X[..., :, 0][:, (-k) % n]
        V = shifted(rev) * (tj[:, :, None, None] / out[:, None, None, :])
        R = Ut.shape[0]
        return Ut.reshape(R, -1, n), V.reshape(R, -1, n)

    def rail_at(self, node, dK_uJ):
        """The correction of the rail's (w, psi) at ``node`` for the zone forces ``dK_uJ`` (R, q) or (R, q, l):
        -G(node, J) dK u_J, shape (R, 2) or (R, 2, l)."""
        G = self.green([node], self.zone.nodes)[:, 0]  # (R, J, 2, 2)
        G = G.transpose(0, 2, 1, 3).reshape(G.shape[0], 2, -1)  # (R, 2, q)
        return -(G @ dK_uJ) if dK_uJ.ndim == 3 else -np.einsum("rij,rj->ri", G, dK_uJ)

    def midspan_moment_member(self):
        """The zone member that is member n/2 of the bay (the next sleeper's pad, index n/2 - n), or None."""
        j = self.n // 2 - self.n
        return j if j in self.D else None

    def member_moment(self, j, uJ, P, alpha):
        """Start moment (row 1) of zone member ``j`` from the zone's displacements ``uJ`` (R, q[, l]) and the pad
        force ``P`` (R[, l]): w_s = alpha P enters through the member's pad."""
        m = -int(self.zone.nodes[0])
        cols = 2 * (j + m) + np.arange(4)
        row = self.D[j][:, 1, :]  # (R, 5)
        if uJ.ndim == 3:
            return np.einsum("ri,ril->rl", row[:, :4], uJ[:, cols]) + (row[:, 4] * alpha)[:, None] * P
        return np.einsum("ri,ri->r", row[:, :4], uJ[:, cols]) + row[:, 4] * alpha * P


def dense_cell(rail, zone: PadZone, omega: float, alpha: complex):
    """The phase-0 bay (every bay alike) with its distributed pad at one frequency by a dense solve.

    Returns ``u`` (n, 2, n): (w, psi) at every node per unit force at every node, ``pad`` (n,) the pad force
    per unit force at each node, and ``moment`` (n,) the start moment of member n/2 (sigma_C's section) per
    unit force at each node. Used at omega = 0, where the free chain's translation is singular.
    """
    n, h = zone.n_samples, zone.spacing / zone.n_samples
    s = np.array([1j * omega])
    K = member_stiffness(s, h, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f, rail.c_f)
    dK, seat, D = zone_perturbation(zone, rail, s, np.array([alpha]), K)
    k = np.arange(n)
    idx = np.stack([2 * k, 2 * k + 1, (2 * k + 2) % (2 * n), (2 * k + 3) % (2 * n)], axis=1)
    A = np.zeros((2 * n, 2 * n), complex)
    np.add.at(A, (idx[:, :, None], idx[:, None, :]), np.broadcast_to(K[0], (n, 4, 4)))
    dof = (2 * np.repeat(zone.nodes, 2) + np.tile([0, 1], len(zone.nodes))) % (2 * n)  # zone DOF -> bay DOF
    np.add.at(A, (dof[:, None], dof[None, :]), dK[0])
    F = np.zeros((2 * n, n), complex)
    F[2 * k, k] = 1.0
    u = np.linalg.solve(A, F)
    uJ = u[dof]
    pad = seat[0] @ uJ
    s_ = n // 2
    j = s_ - n
    if j in D:  # member n/2 lies on the next sleeper's pad (phase 0: the same displacements)
        m = -int(zone.nodes[0])
        row = D[j][0, 1]
        moment = row[:4] @ uJ[2 * (j + m) + np.arange(4)] + row[4] * alpha * pad
    else:
        moment = K[0, 1] @ u[2 * s_ + np.arange(4)]
    return u.reshape(n, 2, n), pad, moment
