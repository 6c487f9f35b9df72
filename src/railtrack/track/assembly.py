"""Finite-element half track: rail, discrete pads, five-segment half sleepers on Winkler ballast.

The structure of the paper's section 2 (Fig. 1): one rail along x from 0 to n*S, clamped
at x = 0; sleepers at x = S, 2S, ..., nS, each a half sleeper along y from its centre
(symmetry, y = 0) to its end; pads as massless spring-dampers between the rail node over
each sleeper and the sleeper's rail-seat node (or, with ``track.pad.model: distributed``, as
a uniform Winkler layer over ``track.pad.width`` of rail around each sleeper, between the
rail and the rail seat); ballast as a viscously damped Winkler bed,
k_centre on 0 <= y < centre_portion and k_end on the rest; the rightmost sleeper rests on
a bed of doubled stiffness. The assembled sparse M, C, K describe
``M u'' + C u' + K u = f`` with non-proportional C.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railtrack.errors import ModelError
from railtrack.model.sections import RailSection, SleeperSegment, sleeper_segments
from railtrack.model.typed import Model, Track
from railtrack.runtime.lazy import lazy_module
from railtrack.track.beam import element_matrices, shape_functions, shear_parameter

sp = lazy_module("scipy.sparse")
sla = lazy_module("scipy.sparse.linalg")


@dataclass
class StressOperator:
    """Linear map from the track state to bending stresses, tension positive [Pa].

    ``sigma = D @ u + V @ u_dot`` for each section (row).
    """

    D: sp.csr_matrix
    V: sp.csr_matrix

    def __call__(self, u, u_dot=None):
        s = self.D @ u
        if u_dot is not None and self.V.nnz:
            s = s + self.V @ u_dot
        return s

    def rows(self, index):
        """The operator of the sections ``index`` (0-based rows) only."""
        return StressOperator(self.D[index], self.V[index])


def _cat(parts):
    """One sparse row (columns, values) from several (a section output with contributions of several elements)."""
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


@dataclass
class SidedOperator:
    """A section output recovered from either side of a node (sigma_C at midspan: the rail element left
    and right of the midspan node); the side not carrying the wheel is used (:func:`combine_rail_sides`)."""

    left: StressOperator
    right: StressOperator

    def rows(self, index):
        return SidedOperator(self.left.rows(index), self.right.rows(index))


class TrackModel:
    """Assembled finite-element half-track model.

    Parameters
    ----------
    model : Model
        A parsed :class:`~railtrack.model.typed.Model` (``parse_model`` at the edges: the model
        file reader, the CLI, the study, ``simulate``). Only the ``track`` section is used.

    Attributes
    ----------
    M, C, K : scipy.sparse.csc_matrix
        Mass, damping and stiffness on the free DOFs.
    n_dof : int
        Number of free DOFs.
    rail_x : ndarray
        x coordinates of the rail nodes [m].
    section_operators : dict
        The section outputs, keyed by response name (:data:`railtrack.model.responses.RESPONSES`),
        one row per sleeper or bay: ``sigma_rail_seat`` and ``sigma_sleeper_centre`` (sigma_A, bottom
        fibre at the rail seat, and sigma_B, top fibre at the centre, of every sleeper; beam sleepers
        only) as :class:`StressOperator`, ``sigma_rail`` (sigma_C, rail foot midway between sleepers,
        of every bay) as a :class:`SidedOperator` of the elements left and right of the midspan node.
    """

    def __init__(self, model: Model):
        if not isinstance(model, Model):
            raise TypeError(
                f"TrackModel takes a parsed Model (railtrack.model.typed.parse_model), got {type(model).__name__}"
            )
        self.model = model
        t = self.model.track
        self.params = t
        self.n_bays = t.n_bays
        self.spacing = t.sleeper_spacing
        self.rail: RailSection = t.rail.section
        self.segments: tuple[SleeperSegment, ...] = sleeper_segments(t)[0]
        self._rows, self._cols = [], []
        self._vals = {"M": [], "C": [], "K": []}
        self._build()

    # ------------------------------------------------------------------ assembly
    def _add(self, which, dofs, mat):
        """Append blocks to the COO triplets: ``mat[b]`` on ``dofs[b]`` of matrix ``which[b]`` ("M", "C", "K").

        ``dofs`` (n_blocks, m) or (m,), ``mat`` (n_blocks, m, m) or (m, m), ``which`` one key or one per
        block. The entries keep the order of one block after the other (with zeros in the other two
        matrices), so duplicates are summed in the same order whether the blocks come one by one or
        stacked.
        """
        dofs = np.asarray(dofs).reshape(-1, np.shape(dofs)[-1])
        nb, m = dofs.shape
        mat = np.broadcast_to(mat, (nb, m, m)).reshape(nb, m * m)
        which = np.broadcast_to(np.asarray(which), (nb,))
        self._rows.append(np.repeat(dofs, m, axis=1).ravel())
        self._cols.append(np.tile(dofs, (1, m)).ravel())
        for key in self._vals:
            self._vals[key].append(np.where((which == key)[:, None], mat, 0.0).ravel())

    @staticmethod
    def _element_matrices(cache, *args):
        """element_matrices, computed once per distinct set of properties (sleepers repeat theirs)."""
        if args not in cache:
            cache[args] = element_matrices(*args)
        return cache[args]

    def _build(self):
        t = self.params
        r = t.rail
        epb = r.elements_per_bay
        n = self.n_bays
        self.rail_element_length = le = self.spacing / epb
        n_rail_nodes = n * epb + 1
        self.rail_x = np.arange(n_rail_nodes) * le
        E, G, kappa = r.youngs_modulus, r.shear_modulus, r.shear_coefficient
        rail = self.rail
        self.rail_EI = E * rail.second_moment
        timo = r.theory == "timoshenko"
        self.rail_kGA = kappa * G * rail.area if timo else np.inf
        rhoI = rail.density * rail.second_moment if timo else 0.0
        Kr, Mr, _, _ = element_matrices(le, self.rail_EI, self.rail_kGA, rail.mass_per_length, rhoI)
        self.rail_element_stiffness = Kr
        self.rail_phi = shear_parameter(self.rail_EI, self.rail_kGA, le)
        d = 2 * np.arange(n_rail_nodes - 1)[:, None] + np.arange(4)
        self._add(["K", "M"] * (n_rail_nodes - 1), np.repeat(d, 2, axis=0), np.tile([Kr, Mr], (n_rail_nodes - 1, 1, 1)))
        n_full = 2 * n_rail_nodes
        fixed = []
        for end, node in (("left_end", 0), ("right_end", n_rail_nodes - 1)):
            if getattr(r, end) == "clamped":
                fixed += [2 * node, 2 * node + 1]
            elif getattr(r, end) == "pinned":
                fixed += [2 * node]
        self.rail_seat_nodes = np.arange(1, n + 1) * epb
        self.rail_mid_nodes = np.arange(n) * epb + epb // 2

        s, b = t.sleeper, t.ballast
        self.sleeper_model = s.model
        pad_k, pad_c = t.pad.stiffness, t.pad.damping
        seat_dofs = []
        sleeper_elements = []  # (sleeper, element, dofs, K_b + K_f, C_f, segment) for stress rows
        self.sleeper_y = None
        if s.model == "beam":
            y = sleeper_stations(t, self.segments, s.elements_per_segment)
            self.sleeper_y = y
            el_props = sleeper_element_properties(t, self.segments, y)
            n_sn = len(y)
            self.seat_node = int(np.argmin(abs(y - s.rail_seat)))
            cache = {}
            local = 2 * np.arange(len(el_props))[:, None] + np.arange(4)  # element DOFs from the sleeper's first
            for j in range(n):
                base = n_full
                n_full += 2 * n_sn
                factor = b.end_sleeper_stiffness_factor if j == n - 1 else 1.0
                fixed.append(base + 1)  # symmetry at the sleeper centre: no rotation
                blocks = []  # per element: K, M, C
                for e, (L, EI, kGA, rA, rI, kf, cf, seg) in enumerate(el_props):
                    Kb, Ms, Kf, Cf = self._element_matrices(cache, L, EI, kGA, rA, rI, kf * factor, cf)
                    blocks += [Kb + Kf, Ms, Cf]
                    sleeper_elements.append((j, e, list(base + local[e]), blocks[-3], Cf, seg))
                self._add(["K", "M", "C"] * len(el_props), np.repeat(base + local, 3, axis=0), np.array(blocks))
                seat_dofs.append(base + 2 * self.seat_node)
            self.sleeper_mass = sum(p[3] * p[0] for p in el_props)
        else:
            m_s, k_s, c_s = rigid_sleeper_properties(t, self.segments)
            self.sleeper_mass = m_s
            for j in range(n):
                factor = b.end_sleeper_stiffness_factor if j == n - 1 else 1.0
                d = [n_full]
                n_full += 1
                self._add("M", d, np.array([[m_s]]))
                self._add("K", d, np.array([[k_s * factor]]))
                self._add("C", d, np.array([[c_s]]))
                seat_dofs.append(d[0])
        self.pad_on_rail_element = {}  # rail element -> [(dofs incl. seat, K block, C block)] of distributed pads
        self.pad_blocks = [[] for _ in range(n)]  # per sleeper: its pad's (full DOFs, seat last; K block; C block)
        if t.pad.model == "point":
            d = np.repeat(np.column_stack([2 * self.rail_seat_nodes, seat_dofs]), 2, axis=0)
            spring = np.array([[1.0, -1.0], [-1.0, 1.0]])
            self._add(["K", "C"] * n, d, np.tile([pad_k * spring, pad_c * spring], (n, 1, 1)))
            for j in range(n):
                self.pad_blocks[j].append(([2 * self.rail_seat_nodes[j], seat_dofs[j]], pad_k * spring, pad_c * spring))
        else:
            for j in range(n):
                for e, d, block in distributed_pad_blocks(
                    self.rail_x, self.rail_seat_nodes[j] * le, t.pad.width, self.rail_phi
                ):
                    d = d + [seat_dofs[j]]
                    self._add("K", d, pad_k * block)
                    self._add("C", d, pad_c * block)
                    self.pad_on_rail_element.setdefault(e, []).append((d, pad_k * block, pad_c * block))
                    self.pad_blocks[j].append((d, pad_k * block, pad_c * block))

        rows = np.concatenate(self._rows)
        cols = np.concatenate(self._cols)
        free = np.ones(n_full, bool)
        free[fixed] = False
        self.n_full = n_full
        self.free_index = np.full(n_full, -1)
        self.free_index[free] = np.arange(free.sum())
        self.n_dof = int(free.sum())
        keep = free[rows] & free[cols]
        ri, ci = self.free_index[rows[keep]], self.free_index[cols[keep]]
        mats = {}
        for key, vals in self._vals.items():
            v = np.concatenate(vals)[keep]
            mats[key] = sp.csc_matrix((v, (ri, ci)), shape=(self.n_dof, self.n_dof))
        self.M, self.C, self.K = mats["M"], mats["C"], mats["K"]
        del self._rows, self._cols, self._vals
        self.seat_dofs = self.free_index[np.array(seat_dofs)]
        self.rail_w_dofs = self.free_index[2 * np.arange(n_rail_nodes)]
        self.rail_psi_dofs = self.free_index[2 * np.arange(n_rail_nodes) + 1]
        self._stress_operators(sleeper_elements)

    def _row(self, full_dofs, coeffs):
        """Sparse row on the free DOFs from coefficients on full DOFs (constrained ones drop)."""
        idx = self.free_index[np.asarray(full_dofs)]
        ok = idx >= 0
        return idx[ok], np.asarray(coeffs)[ok]

    def _operator(self, rows_D, rows_V, n_rows):
        def build(rows):
            r, c, v = [], [], []
            for i, (cols, vals) in rows.items():
                r.extend([i] * len(cols))
                c.extend(cols)
                v.extend(vals)
            return sp.csr_matrix((v, (r, c)), shape=(n_rows, self.n_dof))

        return StressOperator(build(rows_D), build(rows_V))

    def _stress_operators(self, sleeper_elements):
        n = self.n_bays
        Kr = self.rail_element_stiffness
        c_foot = self.rail.neutral_axis_to_foot / self.rail.second_moment  # 1/W_foot
        left, right, left_V, right_V = {}, {}, {}, {}

        def end_moment_rows(e, dofs, i, sign):
            """D and V rows of sign * (nodal moment i of rail element e) / W_foot, with the forces
            of any distributed pad acting on the element."""
            D, V = [self._row(dofs, sign * Kr[i] * c_foot)], []
            for d, Kp, Cp in self.pad_on_rail_element.get(e, ()):
                D.append(self._row(d, sign * Kp[i] * c_foot))
                V.append(self._row(d, sign * Cp[i] * c_foot))

            return _cat(D), (_cat(V) if V else None)

        for j, m in enumerate(self.rail_mid_nodes):
            dl = [2 * (m - 1), 2 * (m - 1) + 1, 2 * m, 2 * m + 1]
            dr = [2 * m, 2 * m + 1, 2 * (m + 1), 2 * (m + 1) + 1]
            # sagging moment at the node: -(end moment) of the element on its left, +(start moment) on its right
            left[j], vl = end_moment_rows(m - 1, dl, 3, -1.0)
            right[j], vr = end_moment_rows(m, dr, 1, 1.0)
            if vl is not None:
                left_V[j] = vl
            if vr is not None:
                right_V[j] = vr
        ops = self.section_operators = {}  # response name -> operator (railtrack.model.responses)
        ops["sigma_rail"] = SidedOperator(self._operator(left, left_V, n), self._operator(right, right_V, n))
        # rail-pad force of every sleeper, compression positive: minus the pad's generalised force on its
        # seat DOF, -(K_pad q + C_pad q')[seat] (a point pad: k_pad (w_rail - w_seat) + c_pad (w_rail' - w_seat'))
        pad_D, pad_V = (
            {j: _cat([self._row(d, -B[i][-1]) for d, *B in parts]) for j, parts in enumerate(self.pad_blocks)}
            for i in (0, 1)
        )
        ops["pad_force"] = self._operator(pad_D, pad_V, n)
        if self.sleeper_model != "beam":
            return
        seatD, seatV, cenD, cenV = {}, {}, {}, {}
        for j, e, d, Kt, Cf, seg in sleeper_elements:
            W = seg.section_modulus_bottom  # sigma_A: bottom fibre at the rail seat
            if e == self.seat_node - 1:  # element ending at the rail seat: half of the average
                for rows, mat in ((seatD, Kt), (seatV, Cf)):
                    rows.setdefault(j, []).append(self._row(d, -0.5 * mat[3] / W))
            if e == self.seat_node:
                for rows, mat in ((seatD, Kt), (seatV, Cf)):
                    rows.setdefault(j, []).append(self._row(d, 0.5 * mat[1] / W))
            if e == 0:  # sigma_B: top fibre tension = -sagging moment / W_top
                W = seg.section_modulus_top
                cenD[j] = self._row(d, -Kt[1] / W)
                cenV[j] = self._row(d, -Cf[1] / W)

        ops["sigma_rail_seat"] = self._operator(
            {j: _cat(p) for j, p in seatD.items()}, {j: _cat(p) for j, p in seatV.items()}, n
        )
        ops["sigma_sleeper_centre"] = self._operator(cenD, cenV, n)

    @property
    def K_factor(self):
        """Sparse LU factorisation of K, computed once and shared by the modes, statics and solvers."""
        if getattr(self, "_K_factor", None) is None:
            self._K_factor = sla.splu(self.K.tocsc())
        return self._K_factor

    # ------------------------------------------------------------------ wheel interface
    def rail_element_at(self, x):
        """Index of the rail element containing position ``x`` and the local coordinate."""
        x = np.asarray(x, dtype=float)
        if np.any(x < 0) or np.any(x > self.rail_x[-1] + 1e-12):
            raise ModelError(f"wheel position {x} m lies outside the rail 0..{self.rail_x[-1]:g} m")
        e = np.minimum((x / self.rail_element_length).astype(int), len(self.rail_x) - 2)
        xi = x / self.rail_element_length - e
        return e, xi

    def interpolation(self, x, derivatives: bool = False):
        """Interpolation vector N(x) of the rail deflection at position x (paper eqs 4-6).

        Parameters
        ----------
        x : float or ndarray
            Rail position(s) [m].
        derivatives : bool
            Also return dN/dx and d2N/dx2 (the centripetal and Coriolis terms of eq. 6).

        Returns
        -------
        dofs : ndarray of int, shape (..., 4)
            Free-DOF indices of the element's nodal displacements (a constrained DOF is
            replaced by 0 with a zero coefficient).
        N : ndarray, shape (..., 4)
            w(x) = N . u[dofs]; with ``derivatives`` also dN/dx and d2N/dx2.
        """
        e, xi = self.rail_element_at(x)
        full = 2 * np.asarray(e)[..., None] + np.arange(4)
        dofs = self.free_index[full]
        Nw, dNw, d2Nw, _, _ = shape_functions(xi, self.rail_element_length, self.rail_phi)
        mask = dofs >= 0
        dofs = np.where(mask, dofs, 0)
        if derivatives:
            return dofs, Nw * mask, dNw * mask, d2Nw * mask
        return dofs, Nw * mask

    def load_vector(self, x, force=1.0):
        """Nodal load vector of a vertical point force at rail position x (dense, free DOFs)."""
        f = np.zeros(self.n_dof)
        dofs, N = self.interpolation(x)
        np.add.at(f, dofs, N * force)
        return f

    def rail_sigma(self, u, x_wheel):
        """sigma_C of every bay from the side of the midspan node not carrying the wheel."""
        sided = self.section_operators["sigma_rail"]
        return combine_rail_sides(sided.left(u), sided.right(u), self.wheel_side(x_wheel))

    def wheel_side(self, x_wheel, bays=None):
        """For each bay: +1 if the wheel is in the element right of midspan, -1 left, 0 neither.

        ``x_wheel`` may be an array of positions (result shape (..., n_bays)); ``bays``
        (bay numbers, bay j between sleepers j-1 and j) restricts the columns.
        """
        e, _ = self.rail_element_at(x_wheel)
        e = np.asarray(e)[..., None]
        m = self.rail_mid_nodes if bays is None else self.rail_mid_nodes[np.asarray(bays) - 1]
        return np.where(e == m, 1, np.where(e == m - 1, -1, 0))

    @property
    def sleeper_positions(self):
        """x of the sleepers [m]."""
        return self.rail_x[self.rail_seat_nodes]

    @property
    def bay_midpoints(self):
        """x midway between sleepers for each bay [m]."""
        return self.rail_x[self.rail_mid_nodes]


def unit_columns(n: int, cols) -> np.ndarray:
    """Dense (n, len(cols)) matrix whose columns are unit vectors on the DOFs ``cols``."""
    cols = np.asarray(cols)
    E = np.zeros((n, len(cols)))
    E[cols, np.arange(len(cols))] = 1.0
    return E


def _segment_edges(segments):
    return np.round(np.concatenate([[0.0], np.cumsum([g.length for g in segments])]), 12)


def sleeper_stations(track: Track, segments, per_interval: int):
    """Node positions y [m] along the half sleeper.

    The breakpoints are the segment boundaries, the centre-portion edge and the rail
    seat; each interval between them is divided into ``per_interval`` equal elements.
    """
    s = track.sleeper
    points = np.unique(np.round(np.concatenate([_segment_edges(segments), [s.rail_seat, s.centre_portion]]), 12))
    y = [points[0]]
    for a, b in zip(points[:-1], points[1:]):
        y.extend(np.linspace(a, b, per_interval + 1)[1:])
    return np.array(y)


def ballast_width_factor(track: Track) -> float:
    """Factor on the per-metre bed stiffness and damping for the scaled sleeper width.

    The ballast keys are per metre of the reference segments. A bed of modulus k0 [N/m^3]
    under a sleeper of bearing width b gives k0 b per metre, so when ``area_scaling``
    changes the widths by a ratio r, ``follows_sleeper_width`` scales the bed by r; 1 when
    the widths do not change or the bed is held fixed.
    """
    if not track.ballast.follows_sleeper_width:
        return 1.0
    return sleeper_segments(track)[1]


def sleeper_element_properties(track: Track, segments, y):
    """Beam properties of the half-sleeper elements between the stations ``y`` [m].

    Returns a list of (L, EI, kappa G A, rho A, rho I, k_bed, c_bed, segment) per element:
    the segment that holds the element (its section moduli give the fibre stresses),
    Timoshenko shear with G = E / (2 (1 + nu)), and the ballast bed k_centre inside the
    centre portion, k_end outside, c_ball throughout, times :func:`ballast_width_factor`.
    """
    s, b = track.sleeper, track.ballast
    Es = s.youngs_modulus
    Gs = Es / (2.0 * (1.0 + s.poisson_ratio))
    rho = s.density
    bed = ballast_width_factor(track)
    edges = _segment_edges(segments)
    out = []
    for y0, y1 in zip(y[:-1], y[1:]):
        ymid = 0.5 * (y0 + y1)
        seg = segments[int(np.searchsorted(edges, ymid)) - 1]
        k_bed = b.stiffness_centre if ymid < s.centre_portion else b.stiffness_end
        out.append(
            (
                y1 - y0,
                Es * seg.second_moment,
                s.shear_coefficient * Gs * seg.area,
                rho * seg.area,
                rho * seg.second_moment,
                bed * k_bed,
                bed * b.damping,
                seg,
            )
        )
    return out


def rigid_sleeper_properties(track: Track, segments):
    """Mass [kg], ballast stiffness [N/m] and damping [N s/m] of a rigid half sleeper.

    Defaults: the beam sleeper's mass and the integrals of the bed stiffness and damping
    (times :func:`ballast_width_factor`); explicit ``rigid_*`` values are used as given.
    """
    s, b = track.sleeper, track.ballast
    half = sum(g.length for g in segments)
    cp = s.centre_portion
    bed = ballast_width_factor(track)
    m_s = s.rigid_mass or s.density * sum(g.area * g.length for g in segments)
    k_s = b.rigid_stiffness or bed * (b.stiffness_centre * cp + b.stiffness_end * (half - cp))
    c_s = b.rigid_damping if b.rigid_damping is not None else bed * b.damping * half
    return m_s, k_s, c_s


_PAD_GAUSS_X, _PAD_GAUSS_W = np.polynomial.legendre.leggauss(4)  # exact for the degree-6 N^T N


def distributed_pad_blocks(rail_x, x_centre: float, width: float, phi: float):
    """Consistent matrices of one pad spread uniformly over ``width`` of rail around ``x_centre``.

    The pad is a Winkler layer of stiffness k_pad / l per metre between the rail deflection
    w(x) = N(x) . d and the rigid rail seat w_s, over the part of [x_centre - width/2,
    x_centre + width/2] that lies on the rail (length l; a pad over the rail's end keeps
    its whole stiffness on the part that remains). Its energy 1/2 (k_pad / l) integral of
    (N . d - w_s)^2 dx gives, per rail element e it overlaps, the 5 x 5 block on
    (element DOFs, seat DOF) returned here per unit k_pad (and per unit c_pad for the
    damping): [[int N^T N, -int N^T], [-int N, int 1]] / l. The seat entries of all blocks
    add up to 1, so the pad's total stiffness is k_pad; as width -> 0 the blocks tend to
    the point spring at x_centre.

    Returns
    -------
    list of (element, full rail DOFs of the element, block)
    """
    le = rail_x[1] - rail_x[0]
    a = max(x_centre - 0.5 * width, rail_x[0])
    b = min(x_centre + 0.5 * width, rail_x[-1])
    length = b - a
    out = []
    first = int(np.floor((a - rail_x[0]) / le + 1e-12))
    last = min(int(np.ceil((b - rail_x[0]) / le - 1e-12)), len(rail_x) - 1)
    for e in range(first, last):
        xa, xb = max(a, rail_x[e]), min(b, rail_x[e + 1])
        if xb - xa <= 1e-12 * le:
            continue
        xi = ((xa + xb) / 2 + (xb - xa) / 2 * _PAD_GAUSS_X - rail_x[e]) / le
        wts = _PAD_GAUSS_W * (xb - xa) / 2 / length
        N = shape_functions(xi, le, phi)[0]
        block = np.empty((5, 5))
        block[:4, :4] = np.einsum("g,gi,gj->ij", wts, N, N)
        block[:4, 4] = block[4, :4] = -wts @ N
        block[4, 4] = wts.sum()
        out.append((e, [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], block))
    return out


def combine_rail_sides(left, right, side):
    """sigma_C from the element away from the wheel; the mean of both when the wheel is elsewhere."""
    return np.where(side == 1, left, np.where(side == -1, right, 0.5 * (left + right)))
