"""The half track as exact dynamic-stiffness members (paper section 4, eq. 2): no mesh.

:class:`ExactTrack` is the second description of the same half track as
:class:`railtrack.track.assembly.TrackModel` (same topology, boundary conditions and
parameters), built from the members of :mod:`railtrack.track.exact_members`; its rail
receptance needs no mesh. Its eigen-solutions (paper eq. 3) and the comparisons with the
finite elements are in :mod:`railtrack.dynamics.exact`.
"""

from __future__ import annotations

import numpy as np

from railtrack.errors import ModelError
from railtrack.model.sections import sleeper_segments
from railtrack.model.typed import Model
from railtrack.track.assembly import TrackModel, rigid_sleeper_properties, sleeper_element_properties, sleeper_stations
from railtrack.track.exact_members import ExactStructure, pinned_pinned_frequency

__all__ = ["ExactTrack", "with_mesh"]


def with_mesh(model: Model, elements_per_bay=None, elements_per_segment=None) -> Model:
    """The model with another FE mesh density."""
    values = {}
    if elements_per_bay is not None:
        values["track.rail.elements_per_bay"] = int(elements_per_bay)
    if elements_per_segment is not None:
        values["track.sleeper.elements_per_segment"] = int(elements_per_segment)
    return model.with_values(values)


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
    model : Model or TrackModel
        A parsed model (only ``track`` is used) or an FE track model.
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
        self.model = model.model if isinstance(model, TrackModel) else model
        if not isinstance(self.model, Model):
            raise TypeError(f"ExactTrack takes a parsed Model or a TrackModel, got {type(model).__name__}")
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
