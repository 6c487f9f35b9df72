"""Several wheels on the track in one run (``vehicle.wheels``): modal and direct time integration.

Every wheel i is a rigid mass M_i under its static load F_i at its own offset behind the
vehicle's reference position (which runs wheel.entry_bay..wheel.exit_bay at the speed v),
with its own contact (the wheel section's law) and its own irregularity (rail dip at its
position, its own flat). The wheels interact through the track only: at every time step
the contact equations of all wheels form one small coupled system,

    D_i - sum_j B_ij F_j = delta_c(F_i),     i = 1..n_wheels,

with D_i the approach of wheel i predicted without the new contact forces and B the
combined flexibility over the step: the wheel's own trapezoidal term h^2 / (4 M_i) on the
diagonal, the track's response at contact point i to a force at contact point j (modal:
Re(c_i . I1 g_j); direct: the Newmark flexibility N_i^T (K + 2C/h + 4M/h^2)^-1 N_j), the
static residual flexibility of the truncated modes between the contact points
N_i^T G_res N_j (modal, cross terms included) and the element-interior flexibility of
each contact on the diagonal (the wheels are at least one sleeper spacing apart, so
never in one rail element). B is symmetric positive definite; the Hertz contacts, with
loss and recovery of contact per wheel, are solved by projected Gauss-Seidel sweeps over
the wheels (each sweep is the scalar contact solution of :mod:`railtrack.dynamics.contact` per
wheel), linear and rigid contacts by one linear solve.

One wheel (no ``vehicle.wheels``) runs the single-wheel solvers of
:mod:`railtrack.dynamics.solvers` unchanged; :func:`railtrack.dynamics.run.simulate` drives both.
"""

from __future__ import annotations

import time as _time

import numpy as np

from railtrack.dynamics import guards
from railtrack.dynamics.accuracy import check_running_gear
from railtrack.dynamics.contact import ContactLaw
from railtrack.dynamics.methods import Solver, register_solver
from railtrack.dynamics.path import WheelPath, chunks, contact_vectors
from railtrack.dynamics.result import InteractionResult
from railtrack.dynamics.solvers import SecondSolution, modal_stress_operators, track_modes
from railtrack.dynamics.stresses import section_histories
from railtrack.errors import ModelError
from railtrack.model.typed import Model, model_from_validated
from railtrack.runtime.lazy import lazy_module
from railtrack.runtime.progress import Progress
from railtrack.track.assembly import unit_columns

sla = lazy_module("scipy.sparse.linalg")


def wheel_models(model: Model) -> list[Model]:
    """One single-wheel model per wheel of the vehicle: the wheel section with its offset's path and data.

    Derived from the validated model (each wheel passed the vehicle checks), so not validated again.
    """
    S = model.track.sleeper_spacing
    out = []
    for wh in model.wheels:
        m = model.to_dict()
        w = m["wheel"]
        w.update({k: getattr(wh, k) for k in ("mass", "static_load", "radius", "flat_length", "flat_start")})
        w["entry_bay"] -= wh.offset / S
        w["exit_bay"] -= wh.offset / S
        m["vehicle"]["wheels"] = None
        out.append(model_from_validated(m))
    return out


def cross_point(solve, n_dof, path_i, path_j, batch=256):
    """N_i^T G[d_i, d_j] N_j at every step for two wheel paths; ``solve(X)`` = G X for dense X."""
    elems, step_elem = np.unique(path_j.dofs, axis=0, return_inverse=True)
    step_elem = step_elem.ravel()
    out = np.empty(len(path_j.time))
    for b0 in range(0, len(elems), batch):
        d = elems[b0 : b0 + batch]
        cols = np.unique(d)
        Y = solve(unit_columns(n_dof, cols))  # (n_dof, n_cols)
        steps = np.flatnonzero((step_elem >= b0) & (step_elem < b0 + len(d)))
        cj = np.searchsorted(cols, path_j.dofs[steps])  # (m, 4) columns of wheel j's DOFs
        rows = path_i.dofs[steps]  # (m, 4)
        G = Y[rows[:, :, None], cj[:, None, :]]  # (m, 4, 4)
        out[steps] = np.einsum("ki,kij,kj->k", path_i.N[steps], G, path_j.N[steps])
    return out


def solve_contacts(contact: ContactLaw, D, B, guess, tol=1e-12, max_sweeps=200):
    """Contact forces F of all wheels from D - B F = delta_c(F): one linear solve for a linear law, else
    projected Gauss-Seidel sweeps of the law's scalar solve (F >= 0 with loss of contact)."""
    if contact.linear:
        return contact.solve_system(D, B)
    F = np.array(guess, dtype=float)
    n = len(D)
    for _ in range(max_sweeps):
        change = 0.0
        for i in range(n):
            Di = D[i] - B[i] @ F + B[i, i] * F[i]
            f = contact.solve(Di, B[i, i], 0.0, F[i])
            change = max(change, abs(f - F[i]))
            F[i] = f
        if change <= tol * max(float(np.abs(F).max()), 1.0):
            return F
    raise guards.NumericalGuardError(
        f"the coupled contact equations of the {n} wheels did not converge in {max_sweeps} Gauss-Seidel sweeps "
        f"(last change {change:.3g} N): use a smaller solver.time_step"
    )


GRAVITY = 9.81  # m/s^2


class RunningGear:
    """Wheels (and the optional bogie frame) as a small linear system, advanced by the trapezoidal rule.

    DOFs q = [x_1..x_n] (wheels, downwards), plus [z, theta] (frame bounce at its centre,
    pitch, positive with the frame's rear end down) with ``vehicle.bogie``:
    M q'' + C q' + K q = L(t) - P^T F, L the wheel loads F_0 load_factor(t) on the wheels.
    The primary spring of wheel i acts between x_i and the frame point above it,
    y_i = z + a_i theta (a_i its offset behind the frame centre); its static preload is part
    of F_0, so the frame carries no external load about the static state. Newmark average
    acceleration (trapezoidal rule): x_{k+1} = x_pred - Beta F_{k+1} with the constant
    matrix Beta = P (K + 2C/h + 4M/h^2)^-1 P^T (diagonal h^2 / (4 M_i) without the bogie).
    """

    def __init__(self, model, vp, h):
        n = len(vp.mass)
        self.n, self.h, self.load = n, h, vp.load
        self.bogie = model.vehicle.bogie.enabled
        M, C, K, self.arm, self.info = running_gear_matrices(model, vp.mass, vp.static_load)
        nq = len(M)
        if self.bogie:
            self.info.update(check_running_gear(model, self.info, h, vp.mass))  # the step against the springs
        self.M, self.C, self.K = M, C, K
        Khat = K + 2.0 / h * C + 4.0 / h**2 * M
        self.Khat_inv = np.linalg.inv(Khat)
        self.Beta = self.Khat_inv[:n, :n]
        self.nq = nq

    def start(self, x0, v0, F0):
        """State at t = 0: wheels at x0 moving at v0; the frame in static equilibrium on its springs."""
        n = self.n
        q, v = np.zeros(self.nq), np.zeros(self.nq)
        q[:n], v[:n] = x0, v0
        if self.bogie:  # frame points over the axles fitted to the wheels: no net spring force or moment
            A = np.column_stack([np.ones(n), self.arm])
            q[n:] = np.linalg.lstsq(A, x0, rcond=None)[0]
            v[n:] = np.linalg.lstsq(A, v0, rcond=None)[0]
        self.q, self.v = q, v
        self.a = np.linalg.solve(self.M, self._force(0, F0) - self.C @ v - self.K @ q)
        return q[:n].copy()

    def _force(self, k, F):
        f = np.zeros(self.nq)
        f[: self.n] = self.load[k] - F
        return f

    def predict(self, k):
        """Wheel displacements at step k+1 without the new contact forces."""
        h = self.h
        rhs = self._force(k + 1, 0.0) + self.M @ (4.0 / h**2 * self.q + 4.0 / h * self.v + self.a)
        rhs += self.C @ (2.0 / h * self.q + self.v)
        self.q_pred = self.Khat_inv @ rhs
        return self.q_pred[: self.n]

    def update(self, F_new):
        """Advance with the contact forces F_new of step k+1; returns the new wheel displacements."""
        h = self.h
        q = self.q_pred - self.Khat_inv[:, : self.n] @ F_new
        a = 4.0 / h**2 * (q - self.q) - 4.0 / h * self.v - self.a
        self.v = self.v + 0.5 * h * (self.a + a)
        self.q, self.a = q, a
        return q[: self.n].copy()


def running_gear_matrices(model, mass, static_load):
    """M, C, K of the running gear (DOFs as :class:`RunningGear`), the wheels' arms about the frame centre
    (None without the bogie) and the frame's figures for ``info``; refuses static loads that cannot carry
    the wheels and the frame. Shared by the time domain and the periodic steady state
    (:mod:`railtrack.dynamics.periodic_vehicle`)."""
    n = len(mass)
    b = model.vehicle.bogie
    nq = n + 2 if b.enabled else n
    M, C, K = np.zeros((nq, nq)), np.zeros((nq, nq)), np.zeros((nq, nq))
    M[:n, :n] = np.diag(mass)
    info, a = {}, None
    if b.enabled:
        offsets = np.array([wh.offset for wh in model.wheels])
        centre = offsets.mean() if b.centre is None else b.centre
        a = offsets - centre
        M[n, n], M[n + 1, n + 1] = b.frame_mass, b.frame_pitch_inertia
        T = np.zeros((n, nq))  # spring elongation y_i - x_i = T q
        T[:, :n] = -np.eye(n)
        T[:, n], T[:, n + 1] = 1.0, a
        K += b.primary_stiffness * T.T @ T
        C += b.primary_damping * T.T @ T
        info.update(frame_frequencies(M, K, C, n))
        carried = np.sum(static_load) - GRAVITY * (np.sum(mass) + b.frame_mass)
        if carried <= 0.0:
            raise ModelError(
                f"vehicle.bogie: the static wheel loads ({np.sum(static_load):g} N) do not carry the wheels' and "
                f"the frame's weight ({GRAVITY * (np.sum(mass) + b.frame_mass):g} N): raise static_load"
            )
        info["bogie_body_share"] = float(carried)  # N on this rail: the body's static share
    return M, C, K, a, info


def frame_frequencies(M, K, C, n):
    """Bounce and pitch of the frame on the primary springs with the axles held: undamped frequencies [Hz]
    and modal damping ratios, from the frame block of the model's matrices (the test checks them against
    the hand formulas sqrt(n k_p / m) / 2 pi and sqrt(k_p sum a_i^2 / J) / 2 pi)."""
    Mf, Kf, Cf = M[n:, n:], K[n:, n:], C[n:, n:]
    w2, V = np.linalg.eig(np.linalg.solve(Mf, Kf))
    out = {}
    for i in range(2):
        phi = V[:, i].real
        label = "bounce" if abs(phi[0]) * np.sqrt(Mf[0, 0]) >= abs(phi[1]) * np.sqrt(Mf[1, 1]) else "pitch"
        omega = float(np.sqrt(w2[i].real))
        out[f"bogie_{label}_frequency"] = omega / (2 * np.pi)
        out[f"bogie_{label}_damping_ratio"] = float(phi @ Cf @ phi / (2 * omega * (phi @ Mf @ phi)))
    return out


class VehiclePath:
    """The wheel paths of all wheels (one :class:`~railtrack.dynamics.path.WheelPath` each) on one time grid."""

    def __init__(self, track, model):
        self.models = wheel_models(model)
        self.paths = [WheelPath(track, m) for m in self.models]
        p0 = self.paths[0]
        self.time, self.dt, self.speed = p0.time, p0.dt, p0.speed
        self.x = np.stack([p.x for p in self.paths], axis=1)  # (n_t, n_w)
        self.r = np.stack([p.r for p in self.paths], axis=1)
        self.load_factor = p0.load_factor  # the same in time for every wheel
        self.mass = np.array([m.wheel.mass for m in self.models])
        self.static_load = np.array([m.wheel.static_load for m in self.models])
        self.g_elem = np.stack([p.g_elem for p in self.paths], axis=1)

    @property
    def load(self):
        """Applied wheel loads (n_t, n_w) [N]."""
        return self.load_factor[:, None] * self.static_load[None, :]

    def __len__(self):
        return len(self.time)


class VehicleSolver(Solver):
    """A solver of several wheels: per-step arrays in the vehicle path, each wheel's path and flexibility."""

    vehicle = True

    def keep_first_steps(self, n):
        guards.keep_first_steps(n, self.path, *self.path.paths, *self.flexes)


@register_solver
class VehicleModal(SecondSolution, VehicleSolver):
    """Exponential modal stepping with several contact points (see the module docstring)."""

    method = "modal"
    CHUNK_BYTES = 2**24

    def __init__(self, track, vpath, model, contact, info, ops, flexes):
        super().__init__(track, vpath, model, contact, info, ops, flexes)
        mb = track_modes(track, model, info)
        t = _time.perf_counter()
        self.use_basis(mb)
        info["precompute_time"] = _time.perf_counter() - t

    def use_basis(self, mb):
        """Everything the run takes from the modal basis ``mb`` (also the reduced band of
        :func:`railtrack.dynamics.accuracy.check_mode_band`)."""
        track, vpath, ops, flexes, s = self.track, self.path, self.ops, self.flexes, self.model.solver
        self.basis = mb
        nw, n = len(vpath.paths), len(vpath)
        self.chunk = max(64, self.CHUNK_BYTES // (16 * len(mb.lam) * nw))
        self.residual = s.residual
        # G[k, i, j]: static flexibility between contact points i and j beyond the kept modes' response
        G = np.zeros((n, nw, nw))
        self.stress_residual = {name: 0.0 for name in ops}
        if self.residual:
            d = mb.weight / (mb.lam * mb.a)
            cross = self.__dict__.setdefault("static_cross_flexibility", {})  # shared by copies of the solver
            for i, (flex, path) in enumerate(zip(flexes, vpath.paths)):
                blocks, GDT = flex.residual(mb)
                G[:, i, i] = flex.point(blocks)
                for name in ops:  # zone stresses per unit force of every wheel, (n_t, n_sec, n_w)
                    inf = flex.influence(GDT[name])
                    if i == 0:
                        self.stress_residual[name] = np.empty(inf.shape + (nw,))
                    self.stress_residual[name][:, :, i] = inf
            for i in range(nw):
                for j in range(i + 1, nw):
                    if (i, j) not in cross:  # N_i^T K^-1 N_j does not depend on the band: once per solver
                        cross[i, j] = cross_point(track.K_factor.solve, track.n_dof, vpath.paths[i], vpath.paths[j])
                    Kij = cross[i, j].copy()
                    for c0, c1 in chunks(n, self.chunk):
                        gi, _ = contact_vectors(mb, vpath.paths[i], c0, c1)
                        gj, _ = contact_vectors(mb, vpath.paths[j], c0, c1)
                        # sum_kept weight Re(phi phi^T / (lam a)): N_i^T phi = g_i a
                        Kij[c0:c1] += np.einsum("kr,r,kr->k", gi * mb.a, d, gj * mb.a).real
                    G[:, i, j] = G[:, j, i] = Kij
        idx = np.arange(nw)
        G[:, idx, idx] += vpath.g_elem
        self.G = G
        self.SZ, self.SV = modal_stress_operators(mb, ops)

    def guard(self):
        return check_wheel_steps(self)  # every wheel's step stability and mode band, as a single wheel

    def keep_first_steps(self, n):
        super().keep_first_steps(n)
        self.G = self.G[:n]
        self.stress_residual = {k: v[:n] if self.residual else v for k, v in self.stress_residual.items()}

    def vectors(self, k0, k1):
        """g, c of steps k0..k1-1 for every wheel: (m, n_w, r) each."""
        gc = [contact_vectors(self.basis, p, k0, k1) for p in self.path.paths]
        return np.stack([a for a, _ in gc], axis=1), np.stack([b for _, b in gc], axis=1)

    def run(self):
        vp, mb = self.path, self.basis
        n, nw = len(vp), len(vp.paths)
        h, lam = vp.dt, mb.lam
        E = np.exp(lam * h)
        I0 = (E - 1.0) / lam
        I1 = (E - 1.0 - lam * h) / (lam * lam * h)
        load = vp.load
        gear = RunningGear(self.model, vp, h)
        self.info.update(gear.info)
        self.x_a, self.F, self.w_rail = np.empty((n, nw)), np.empty((n, nw)), np.empty((n, nw))
        self.sig = {name: np.empty((n, op.D.shape[0])) for name, op in self.ops.items()}
        self.info["stress_time"] = 0.0
        t = _time.perf_counter()
        z, x, v = self._initial(load[0])
        f = load[0].copy()
        f_prev = f  # the contact iteration starts from the linear extrapolation of the last two steps
        x = gear.start(x, v, f)
        self.x_a[0], self.F[0] = x, f
        G, r, contact = self.G, vp.r, self.contact
        tick = Progress(n - 1, "modal solver (vehicle)")
        for c0, c1 in chunks(n, self.chunk):
            s0 = max(c0 - 1, 0)
            g, c = self.vectors(s0, c1)
            A0 = (I0 - I1) * g  # (m, n_w, r)
            A1 = I1 * g
            alpha = np.einsum("kir,kjr->kij", c, A1).real  # track response at i to F_j over the step
            B = alpha + G[s0:c1] + gear.Beta
            Z = np.empty((c1 - s0, len(lam)), complex)
            Z[0] = z
            for k in range(max(c0, 1) - 1, c1 - 1):
                if k % tick.every == 0:
                    tick(k)
                j = k - s0
                zE = E * z + f @ A0[j]
                D = gear.predict(k) - (c[j + 1] @ zE).real - r[k + 1]
                f, f_prev = solve_contacts(contact, D, B[j + 1], np.maximum(2.0 * f - f_prev, 0.0)), f
                z = zE + f @ A1[j + 1]
                x = gear.update(f)
                Z[j + 1], self.x_a[k + 1], self.F[k + 1] = z, x, f
            self._outputs(s0, c1, Z, c, g)
        tick.close()
        self.info["solve_time"] = _time.perf_counter() - t - self.info["stress_time"]
        self.info["integrator"] = "exponential"
        return vehicle_result(
            self.track, vp, self.model, self.x_a, self.w_rail, self.F, self.sig, self.info, self.flexes
        )

    def _initial(self, F):
        """Modal state, wheel displacements and velocities at t = 0 for the wheel loads F (``solver.start``)."""
        vp, lam, dt = self.path, self.basis.lam, self.path.dt
        g, c = self.vectors(0, min(2, len(vp)))
        z0 = -(F @ g[0]) / lam
        v0 = np.zeros(len(F))
        if self.model.solver.start == "moving" and len(g) > 1:
            z0 = z0 - (F @ (g[1] - g[0])) / dt / lam**2
            x_stat = [(c[k] @ (-(F @ g[k]) / lam)).real + self.G[k] @ F + vp.r[k] for k in (0, 1)]
            v0 = (x_stat[1] - x_stat[0]) / dt
        x0 = (c[0] @ z0).real + self.G[0] @ F + np.array([self.contact.deformation(f) for f in F]) + vp.r[0]
        return z0, x0, v0

    def _outputs(self, k0, k1, Z, c, g):
        t = _time.perf_counter()
        F = self.F[k0:k1]
        self.w_rail[k0:k1] = np.einsum("kr,kir->ki", Z, c).real + np.einsum("kij,kj->ki", self.G[k0:k1], F)
        for name in self.ops:
            sig = (Z @ self.SZ[name]).real
            if self.SV[name] is not None:
                sig += np.einsum("kir,rs,ki->ks", g, self.SV[name], F).real
            if self.residual:
                sig += np.einsum("ksi,ki->ks", self.stress_residual[name][k0:k1], F)
            self.sig[name][k0:k1] = sig
        self.info["stress_time"] += _time.perf_counter() - t


@register_solver
class VehicleDirect(SecondSolution, VehicleSolver):
    """Newmark average acceleration on the full FE model with several contact points."""

    method = "direct"

    def run(self):
        track, vp = self.track, self.path
        t = _time.perf_counter()
        h = vp.dt
        a0, a1 = 4.0 / h**2, 2.0 / h
        M, C, K = track.M, track.C, track.K
        lu = sla.splu((K + a1 * C + a0 * M).tocsc())
        n, nw = len(vp), len(vp.paths)
        load = vp.load
        gear = RunningGear(self.model, vp, h)
        self.info.update(gear.info)
        paths = vp.paths
        e_now, Qe = [-1] * nw, [None] * nw

        def static_u(k, F):
            rhs = sum(track.load_vector(vp.x[k, i], F[i]) for i in range(nw))
            return track.K_factor.solve(rhs)

        def under(k, u):  # rail deflection under every wheel from the FE displacements
            return np.array([p.N[k] @ u[p.dofs[k]] for p in paths])

        F0 = load[0]
        u = static_u(0, F0)
        v = np.zeros_like(u)
        acc = np.zeros_like(u)
        xv = np.zeros(nw)
        if self.model.solver.start == "moving":
            u_next = static_u(1, F0)
            x_stat = [under(k, uk) + vp.g_elem[k] * F0 + vp.r[k] for k, uk in ((0, u), (1, u_next))]
            xv = (x_stat[1] - x_stat[0]) / h
            v = (u_next - u) / h
            u = u - track.K_factor.solve(C @ v)
        defo = np.array([self.contact.deformation(f) for f in F0])
        x = under(0, u) + defo + vp.r[0] + vp.g_elem[0] * F0
        f = F0.copy()
        f_prev = f  # the contact iteration starts from the linear extrapolation of the last two steps
        x = gear.start(x, xv, f)
        sig = {k: np.empty((n, op.D.shape[0])) for k, op in self.ops.items()}
        x_a, F, w_rail = np.empty((n, nw)), np.empty((n, nw)), np.empty((n, nw))

        def store(k):
            x_a[k], F[k] = x, f
            w_rail[k] = under(k, u) + vp.g_elem[k] * f
            for name, op in self.ops.items():
                sig[name][k] = op(u, v)

        store(0)
        self.info["precompute_time"] = _time.perf_counter() - t
        t = _time.perf_counter()
        tick = Progress(n - 1, "direct solver (vehicle)")
        diag = np.arange(nw)
        for k in range(n - 1):
            if k % tick.every == 0:
                tick(k)
            u_star = lu.solve(M @ (a0 * u + 4.0 / h * v + acc) + C @ (a1 * u + v))
            q = np.empty((track.n_dof, nw))
            for i, p in enumerate(paths):
                e = self.flexes[i].step_elem[k + 1]
                if e != e_now[i]:
                    e_now[i] = e
                    Qe[i] = lu.solve(unit_columns(track.n_dof, self.flexes[i].elem_dofs[e]))
                q[:, i] = Qe[i] @ p.N[k + 1]
            B = np.array([p.N[k + 1] @ q[p.dofs[k + 1]] for p in paths])  # (n_w, n_w): response at i to F_j
            B[diag, diag] += vp.g_elem[k + 1]
            D = gear.predict(k) - under(k + 1, u_star) - vp.r[k + 1]
            f, f_prev = solve_contacts(self.contact, D, B + gear.Beta, np.maximum(2.0 * f - f_prev, 0.0)), f
            u_new = u_star + q @ f
            acc_new = a0 * (u_new - u) - 4.0 / h * v - acc
            v = v + 0.5 * h * (acc + acc_new)
            u, acc = u_new, acc_new
            x = gear.update(f)
            store(k + 1)
        tick.close()
        self.info["solve_time"] = _time.perf_counter() - t
        self.info["integrator"] = "newmark"
        return vehicle_result(track, vp, self.model, x_a, w_rail, F, sig, self.info, self.flexes)


def _rail_side(track, vp, bays):
    """Per step and bay: the side (railtrack.track.assembly.combine_rail_sides) of the wheel nearest to the bay's midspan."""
    mid = track.bay_midpoints[np.asarray(bays) - 1]  # (n_sec,)
    nearest = np.argmin(np.abs(vp.x[:, :, None] - mid[None, None, :]), axis=1)  # (n_t, n_sec)
    sides = np.stack([track.wheel_side(vp.x[:, i], bays) for i in range(vp.x.shape[1])], axis=1)
    return np.take_along_axis(sides, nearest[:, None, :], axis=1)[:, 0, :]


def vehicle_result(track, vp, model, x_a, w_rail, F, sig, info, flexes):
    """InteractionResult of a vehicle: per-wheel histories (n_t, n_w) in ``vehicle``, wheel 1's in the 1-D fields."""
    res = InteractionResult(
        model=model,
        track=track,
        time=vp.time,
        wheel_position=vp.x[:, 0],
        wheel_displacement=x_a[:, 0],
        rail_displacement=w_rail[:, 0],
        contact_force=F[:, 0],
        histories=section_histories(sig, _rail_side(track, vp, flexes[0].bays)),
        static={},
        info=info,
        irregularity=vp.r[:, 0],
        load_factor=vp.load_factor,
    )
    res.vehicle = {
        "wheel_position": vp.x,
        "wheel_displacement": x_a,
        "rail_displacement": w_rail,
        "contact_force": F,
        "irregularity": vp.r,
        "offset": np.array([wh.offset for wh in model.wheels]),
        "static_load": vp.static_load,
        "mass": vp.mass,
    }
    return res


def static_vehicle_references(track, vp, contact, flexes):
    """Static references of the whole vehicle standing at every step: superposed single-wheel influence lines."""
    nw = len(vp.paths)
    F0 = vp.static_load
    Kin = np.zeros((len(vp), nw, nw))
    for i, flex in enumerate(flexes):
        Kin[:, i, i] = flex.point(flex.Kinv_blocks) + vp.g_elem[:, i]
        for j in range(i + 1, nw):
            Kin[:, i, j] = Kin[:, j, i] = cross_point(track.K_factor.solve, track.n_dof, vp.paths[i], vp.paths[j])
    x_stat = Kin @ F0 + np.array([contact.deformation(f) for f in F0])
    out = {"wheel_displacement": x_stat[:, 0], "vehicle_wheel_displacement": x_stat}
    names = list(flexes[0].Kinv_DT)
    line = {name: sum(flex.influence(flex.Kinv_DT[name]) * F0[i] for i, flex in enumerate(flexes)) for name in names}
    out.update(section_histories(line, _rail_side(track, vp, flexes[0].bays)))
    return out


def check_wheel_steps(solver) -> dict:
    """The single-wheel guards of the modal step (guards.check_modal_step) for every wheel of the vehicle.

    Each wheel is checked on its own path with its own residual flexibility, its coupling to the
    other wheels left out (it is weak: the track's cross flexibility between axles 2.1 m apart is a
    few per cent of the point flexibility). Returns the worst figure of each guard over the wheels.
    """
    from types import SimpleNamespace

    worst = {}
    for i, (m, path, flex) in enumerate(zip(solver.path.models, solver.path.paths, solver.flexes)):

        def vectors(k0, k1, path=path):
            return (*contact_vectors(solver.basis, path, k0, k1), None)

        one = SimpleNamespace(
            basis=solver.basis,
            path=path,
            model=m,
            track=solver.track,
            vectors=vectors,
            g_res=solver.G[:, i, i],
            accel_form=False,
            flex=flex,
        )
        for key, value in guards.check_modal_step(one).items():
            worst[key] = max(worst.get(key, value), value)
    return worst
