"""Moving wheel-set mass on the flexible track: modal and direct time integration.

The wheel (paper eq. 1) is a rigid mass M_a under its static load F_0,
``M_a x_a'' + F_a = F_0``, moving at constant speed v; the track is either the
truncated complex modal model of eq. 4 (``solver.method: modal``, the paper's method)
or the full finite-element model (``solver.method: direct``, Newmark average
acceleration, no truncation: the independent check). The contact constraint ties the
wheel to the rail deflection under it, w(X(t)) = N(X(t)) u(t), whose second time
derivative holds the centripetal (v^2 N''), Coriolis (2 v N' u') and rail-head
acceleration (N u'') terms of eq. 6.

Modal integrators
-----------------
``exponential`` (default): each complex mode z_n' = lambda_n z_n + phi_n^T N F / a_n is
propagated exactly over a step with the modal load linear in time (first-order hold);
the wheel uses the trapezoidal rule; the contact force of the new step comes from one
scalar equation (:mod:`railtrack.dynamics.contact`). ``lsoda``: the extended state
[x_a, x_a', z] goes to LSODA (variable-step Adams, switching to BDF when stiff); with
the rigid contact and no residual term, the contact force is the algebraic solution of
eq. 6 itself.

The quasi-static contribution of the truncated modes enters as the residual
flexibility g(X) = N^T G_res N in series with the contact.

Rigid contact with a Timoshenko rail: the rail's slope kinks by dtheta = R / (kappa G A)
at a pad carrying the force R (shear-force jump). The kink needs no impulse: the beam
has a finite point impedance Z = 2 sqrt(kappa G A rho A), so following it takes a finite
force jump of about Z v dtheta. The displacement form of the constraint in the modal
solvers with the residual terms follows it: the contact force drops by that much after
every sleeper, as with the Hertz spring. The acceleration form of eq. 6 (rigid contact
without the residual terms) cannot, because it misses the jump of v N' u at each node;
the direct solver's Newmark rule leaves the constraint force oscillating from step to
step after each kink. Both are refused for a Timoshenko rail (railtrack.model.parameters.validate_model).
"""

from __future__ import annotations

import operator
import time as _time

import numpy as np

from railtrack.dynamics import accuracy, guards
from railtrack.dynamics.methods import Solver, register_solver
from railtrack.dynamics.modal import modal_analysis
from railtrack.dynamics.path import chunks, contact_vectors, element_flexibility, load_ramp, on_path, path_interpolation
from railtrack.dynamics.result import wheel_result
from railtrack.dynamics.stresses import section_histories
from railtrack.runtime.lazy import lazy_module
from railtrack.runtime.progress import Progress
from railtrack.track.assembly import unit_columns

sla = lazy_module("scipy.sparse.linalg")


class TrapezoidalWheel:
    """Trapezoidal-rule wheel: x_{k+1} = x_pred - h^2/(4 M_a) F_{k+1}; ``load[k]`` the wheel load at step k."""

    def __init__(self, mass, load, dt):
        self.m, self.load, self.h = mass, load, dt
        self.beta = dt * dt / (4.0 * mass)

    def predict(self, k, x, v, F):
        acc = (self.load[k] - F) / self.m
        return x + self.h * v + 0.25 * self.h**2 * acc + self.beta * self.load[k + 1]

    def update(self, k, x, v, F, F_new):
        acc, acc_new = (self.load[k] - F) / self.m, (self.load[k + 1] - F_new) / self.m
        return x + self.h * v + 0.25 * self.h**2 * (acc + acc_new), v + 0.5 * self.h * (acc + acc_new)

    @staticmethod
    def block_kernels(n):
        """The trapezoidal rule over n steps at once, from (x_b, v_b) at step b.

        With a_j = (load_j - F_j) / M_a for j = b..b+n:
        x_(b+1+i) = x_b + (i+1) h v_b + h^2/4 sum_l T[i, l] a_(b+l) and
        v_(b+1+i) = v_b + h/2 sum_l V[i, l] a_(b+l), i = 0..n-1: ``update`` applied i+1 times
        (T = 2i+1, 4(i+1-l), 1 and V = 1, 2, 1 for l = 0, 1..i, i+1; zero beyond).
        """
        i, l = np.arange(n)[:, None], np.arange(n + 1)[None, :]
        T = np.where(l == 0, 2 * i + 1, np.where(l <= i, 4 * (i + 1 - l), (l == i + 1).astype(int)))
        V = np.where((l == 0) | (l == i + 1), 1, np.where(l <= i, 2, 0))
        return T.astype(float), V.astype(float)


def modal_stress_operators(basis, ops):
    """Per stress operator: SZ, SV with sigma = Re(z . SZ) + Re(g . SV) F (SV None without velocity terms)."""
    SZ, SV = {}, {}
    for name, op in ops.items():
        SD = op.D @ (basis.phi * basis.weight)
        SVw = op.V @ (basis.phi * basis.weight)
        SZ[name] = (SD + SVw * basis.lam).T
        SV[name] = SVw.T if SVw.any() else None
    return SZ, SV


def track_modes(track, model, info):
    """The modal basis of ``solver.n_modes`` / ``solver.max_frequency``, its cost and band in ``info``."""
    s = model.solver
    t = _time.perf_counter()
    mb = modal_analysis(track, n_modes=s.n_modes, max_frequency=s.max_frequency, method=s.eigensolver, info=info)
    info["modal_time"] = _time.perf_counter() - t
    info["n_mode_pairs"] = mb.n_pairs
    info["max_mode_frequency"] = float(mb.frequencies.max())
    return mb


class SecondSolution:
    """A single-wheel solver checked after its run by a cheap second solution (:mod:`railtrack.dynamics.accuracy`)."""

    def check_accuracy(self, result) -> dict:
        info = accuracy.check_second_solution(self, result)
        if hasattr(self, "basis"):  # a modal solver: check its mode band too
            info.update(accuracy.check_mode_band(self, result))
        return info


@register_solver
class ModalSolver(SecondSolution, Solver):
    """Modal time stepping; the per-step modal vectors are formed in chunks of steps.

    N^T phi at every step (and what follows from it) would be (n_steps, n_modes) complex
    arrays, growing with the square of the track length at a fixed mode band; they are
    formed for ``chunk`` steps at a time, and the modal coordinates are turned into the
    outputs chunk by chunk, so memory stays O(chunk x n_modes).
    """

    method = "modal"
    hybrid_interaction = True  # solver.residual_interaction = false: see __init__
    CHUNK_BYTES = 2**20  # per (chunk, n_modes) complex array: 1 MB, so that a chunk's arrays stay in cache
    BLOCK_STEPS = 32  # steps per block of the exponential integrator (_exponential)
    BLOCK_DECAY = 230.0  # largest -ln |E|^p within a block: E^(+-p) stays within 1e(+-100)

    def __init__(self, track, path, model, contact, info, ops, flexes):
        super().__init__(track, path, model, contact, info, ops, flexes)
        mb = track_modes(track, model, info)
        t = _time.perf_counter()
        self.use_basis(mb)
        self.accel_form = contact.rigid and not self.residual_contact
        info["precompute_time"] = _time.perf_counter() - t

    def use_basis(self, mb):
        """Everything the run takes from the modal basis ``mb``: its residual terms and stress operators (also
        the reduced band of :func:`railtrack.dynamics.accuracy.check_mode_band`)."""
        flex, path, ops, s = self.flex, self.path, self.ops, self.model.solver
        self.basis = mb
        self.chunk = max(64, self.CHUNK_BYTES // (16 * len(mb.lam)))
        self.residual = s.residual
        # the paper's hybrid (solver.residual_interaction = false): residual terms in the stresses, not the contact
        self.residual_contact = s.residual and s.residual_interaction
        if self.residual:
            self.G_blocks, GDT = flex.residual(mb)
            self.stress_residual = {name: flex.influence(GDT[name]) for name in ops}  # (n_t, n_sec) per unit F
        if self.residual_contact:
            self.g_res = flex.point(self.G_blocks) + path.g_elem
        else:
            self.g_res = path.g_elem.copy()
        # modal stress operators: sigma = Re(z . SZ) + Re(g . SV) F (see _stresses)
        self.SZ, self.SV = modal_stress_operators(mb, ops)

    def guard(self):
        info = guards.check_modal_step(self)  # refuses an unstable step or coupled model
        info.update(accuracy.check_lsoda_tolerances(self.model, info["guard_static_deflection"]))
        return info

    def vectors(self, k0, k1):
        """Modal vectors of steps k0..k1-1: g (modal load per unit contact force), c (rail
        deflection under the wheel = Re(c . z)) and, for the acceleration form, d."""
        mb, path = self.basis, self.path
        g, c = contact_vectors(mb, path, k0, k1)
        if not self.accel_form:
            return g, c, None
        # rail-head acceleration under the wheel, paper eq. 6: Re(d . z) + Re(c . lam g) F with
        # d = v^2 N''phi w + 2 v N'phi w lam + N phi w lam^2
        used, (S1, S2) = path_interpolation(path.dofs[k0:k1], path.dN[k0:k1], path.d2N[k0:k1])
        Pw = mb.phi[used] * mb.weight
        v = path.speed
        return g, c, v * v * on_path(S2, Pw) + 2 * v * on_path(S1, Pw) * mb.lam + c * mb.lam**2

    def run(self):
        s = self.model.solver
        n = len(self.path)
        self.x_a, self.F, self.w_rail = np.empty(n), np.empty(n), np.empty(n)
        self.sig = {name: np.empty((n, op.D.shape[0])) for name, op in self.ops.items()}
        self.info["stress_time"] = 0.0
        t = _time.perf_counter()
        if s.integrator == "exponential":
            self._exponential()
        else:
            self._lsoda()
        self.info["solve_time"] = _time.perf_counter() - t - self.info["stress_time"]
        self.info["integrator"] = s.integrator
        return wheel_result(
            self.track, self.path, self.model, self.x_a, self.w_rail, self.F, self.sig, self.info, self.flex.side
        )

    def _outputs(self, k0, k1, Z, c, g):
        """Rail deflection and zone stresses of steps k0..k1-1 from their modal coordinates Z."""
        t = _time.perf_counter()
        F = self.F[k0:k1]
        self.w_rail[k0:k1] = np.einsum("kr,kr->k", Z, c).real + self.g_res[k0:k1] * F
        self._stresses(k0, k1, Z, g, F)
        self.info["stress_time"] += _time.perf_counter() - t

    def _initial(self, F0):
        """Modal state, wheel displacement and wheel velocity at t = 0 (``solver.start``).

        ``rest``: every mode in static equilibrium under F0, the wheel at rest.
        ``moving``: the quasi-steady state of F0 moving at v, to first order in the rate
        of change of the modal load: z = -g F0 / lam - (dg/dt) F0 / lam^2 with
        dg/dt = v dg/dX (the damped modes' lag behind the load), and the wheel moving
        with the static deflection line, x_a' = v d(x_stat)/dX. Neither excites the
        wheel-on-track mode with more than the start's second-order mismatch.
        ``ramp``: the load factor at the start is 0, so everything starts at rest, unloaded.
        """
        lam, g_res, r, dt = self.basis.lam, self.g_res, self.path.r, self.path.dt
        g, c, _ = self.vectors(0, min(2, len(self.path)))
        F0 = F0 * self.path.load_factor[0]
        z0 = -g[0] * F0 / lam  # static equilibrium of every mode
        v0 = 0.0
        if self.model.solver.start == "moving" and len(g) > 1:
            z0 = z0 - (g[1] - g[0]) / dt * F0 / lam**2
            x_stat = [(c[k] @ (-g[k] * F0 / lam)).real + g_res[k] * F0 + r[k] for k in (0, 1)]
            v0 = (x_stat[1] - x_stat[0]) / dt
        x0 = (c[0] @ z0).real + g_res[0] * F0 + self.contact.deformation(F0) + r[0]
        return z0, x0, v0

    def block_length(self, lam, h):
        """Steps per block of the exponential integrator: ``BLOCK_STEPS``, fewer if |E|^-p would
        exceed exp(``BLOCK_DECAY``) within a block for the most strongly damped mode."""
        decay = float(np.abs(lam.real).max()) * h  # -ln |E| of that mode per step
        if decay * (self.BLOCK_STEPS - 1) <= self.BLOCK_DECAY:
            return self.BLOCK_STEPS
        return 1 + int(self.BLOCK_DECAY / decay)

    def _exponential(self):
        """Exponential integrator, stepped in blocks of steps (``block_length``).

        Step k -> k+1: z_{k+1} = E z_k + A0_k F_k + A1_{k+1} F_{k+1} with E = exp(lam h) and
        the first-order-hold weights A0_k = (I0 - I1) g_k, A1_k = I1 g_k. The new contact force
        F_{k+1} follows from one scalar equation with the rail deflection (in the acceleration
        form: the rail-head acceleration) predicted without it, y_{k+1} = Re o_{k+1} . (E z_k +
        A0_k F_k), o = c (or d). That scalar force is the only nonlinearity: over a block of steps
        from state z_b, y is linear in z_b and in the block's forces,

            y_m = Re o_m . E^(m-b) z_b + sum_{j=b}^{m-1} W_mj F_j,
            W_mj = Re o_m . E^(m-1-j) Q_j,   Q_b = A0_b,   Q_j = A0_j + E A1_j (j > b),

        and so is the wheel's trapezoidal predictor (``TrapezoidalWheel.block_kernels``). The per-step
        loop then does scalar work only: the approach D = x_pred - y - r as a free part plus a
        lower-triangular sum over the forces found so far, and the contact solve. W is one matrix
        product per block, with E^(m-1-j) = E^(m-1-b) E^-(j-b); at the block's end the modal
        states follow from its forces in one more (the cumulative sum over j),

            z_m = E^(m-1-b) (E z_b + sum_{j=b}^{m-1} E^-(j-b) Q_j F_j) + A1_m F_m.

        The factorisations multiply out the same terms as the step-by-step recurrence, so the
        two agree to round-off as long as E^(+-p) neither overflows nor underflows, which the
        block length ensures.
        """
        mb, path, w = self.basis, self.path, self.model.wheel
        h = path.dt
        lam = mb.lam
        E = np.exp(lam * h)
        I0 = (E - 1.0) / lam
        I1 = (E - 1.0 - lam * h) / (lam * lam * h)
        F0, Ma = w.static_load, w.mass
        load = F0 * path.load_factor
        loads = load.tolist()  # Python floats for the scalar loop
        wheel = TrapezoidalWheel(Ma, load, h)
        n = len(path)
        z, x, v = self._initial(F0)
        f = loads[0]
        B = self.block_length(lam, h)
        p = np.arange(B)[:, None]
        up, down = np.exp(lam * h * p), np.exp(-lam * h * p)  # E^p and E^-p, p = 0..B-1
        Qw = down * (I0 - I1 + E * I1)  # E^-(j-b) Q_j / g_j for j > b
        T, V = wheel.block_kernels(B)
        bT, hV, hp = wheel.beta * T, 0.5 * h / Ma * V, h * (p[:, 0] + 1.0)
        bT_known = np.tril(bT[:, :B])  # the forces known when y_(b+1+i) is needed: F_b..F_(b+i)
        summed = np.tril(np.ones((B, B)))  # the cumulative sum over j as a (real) matrix product
        accel_form = self.accel_form
        tick = Progress(n - 1, "modal solver")
        every, solve, mul = tick.every, self.contact.solve, operator.mul
        x_a, F = self.x_a, self.F
        x_a[0], F[0] = x, f
        for c0, c1 in chunks(n, self.chunk):
            # chunk of steps c0..c1-1; its vectors from c0 - 1 on (the step into c0 starts there)
            s0 = max(c0 - 1, 0)
            g, c, d = self.vectors(s0, c1)
            cg = c * g
            if accel_form:
                o = d
                gain = (1.0 + Ma * ((d * g) @ I1 + cg @ lam).real).tolist()
            else:
                o = c
                beta = (wheel.beta + (cg @ I1).real).tolist()  # wheel and kept modes over one step
                g_res, r = self.g_res[s0:c1].tolist(), path.r[s0:c1]
            Z = np.empty((c1 - s0, len(lam)), complex)
            Z[0] = z
            # row j of the chunk arrays is step s0 + j; a block steps from row b to rows b+1..b+nb
            for b in range(0, c1 - 1 - s0, B):
                nb = min(B, c1 - 1 - s0 - b)
                k0, m1 = s0 + b, b + nb + 1
                # Re(a . q) = conj(a).view(float) @ q.view(float): real products, half the flops
                Cv = np.conj(o[b + 1 : m1] * up[:nb]).view(float)  # o_m E^(m-1-b)
                Qs = g[b : m1 - 1] * Qw[:nb]  # E^-(j-b) Q_j
                Qs[0] = (I0 - I1) * g[b]  # Q_b = A0_b: F_b's A1 term is in z_b already
                W = Cv @ Qs.view(float).T  # W[i, l]: weight of F_(b+l) in y_(b+1+i), l <= i
                y_free = Cv @ (E * z).view(float)
                L = load[k0 : k0 + nb + 1]
                if accel_form:
                    u_free, K = y_free.tolist(), W.tolist()
                else:  # D = x_pred - y - r; x_pred = x_(b+1+i) + beta F_(b+1+i)
                    D_free = x + hp[:nb] * v + bT_known[:nb, :nb] @ L[:-1] + wheel.beta * L[1:] - y_free - r[b + 1 : m1]
                    u_free, K = D_free.tolist(), (-W - bT_known[:nb, :nb]).tolist()
                fs = [f]  # F_b, then each new force
                for i in range(nb):
                    k, j = k0 + i, b + i + 1  # step k -> k+1, row j
                    if k % every == 0:
                        tick(k)
                    u = u_free[i] + sum(map(mul, K[i], fs))
                    f = (loads[k + 1] - Ma * u) / gain[j] if accel_form else solve(u, beta[j], g_res[j], f)
                    fs.append(f)
                fb = np.array(fs)
                F[k0 + 1 : k0 + nb + 1] = fb[1:]
                S = ((summed[:nb, :nb] * fb[:-1]) @ Qs.view(float)).view(complex)  # sum_j E^-(j-b) Q_j F_j
                S += E * z
                Zb = Z[b + 1 : m1]
                np.multiply(up[:nb], S, out=Zb)
                Zb += (I1 * g[b + 1 : m1]) * fb[1:, None]
                z = Z[m1 - 1]
                if not accel_form:
                    a = L - fb  # wheel accelerations times M_a
                    xs = x + hp[:nb] * v + bT[:nb, : nb + 1] @ a
                    v = v + hV[:nb, : nb + 1] @ a
                    x_a[k0 + 1 : k0 + nb + 1] = xs
                    x, v = xs[-1], v[-1]
            if accel_form:
                x_a[s0:c1] = np.einsum("kr,kr->k", Z, c).real
            self._outputs(s0, c1, Z, c, g)
        tick.close()

    def _lsoda(self):
        mb, path, track, w = self.basis, self.path, self.track, self.model.wheel
        s = self.model.solver
        lam, a, weight, phi = mb.lam, mb.a, mb.weight, mb.phi
        m, F0, v = w.mass, w.static_load, path.speed
        r = len(lam)
        ramp = s.ramp_length * track.spacing if s.start == "ramp" else 0.0
        accel_form = self.accel_form

        def force(t, xa, z):
            X = min(path.x_start + v * t, path.x_end)
            dofs, N, dN, d2N = track.interpolation(X, derivatives=True)
            P = phi[dofs]
            cN = (N @ P) * weight
            gk = (N @ P) / a
            if accel_form:
                # paper eq. 6: x_a'' = v^2 N'' u + 2 v N' u' + N u'', u' = Re(phi w lam z)
                rhs = v * v * ((d2N @ P) * weight) @ z + 2 * v * ((dN @ P) * weight) @ (lam * z) + cN @ (lam * lam * z)
                inst = (cN @ (lam * gk)).real
                f = (F0 * load_ramp(v * t, ramp) / m - rhs.real) / (1.0 / m + inst)
            else:
                gr = N @ self.flex.residual_block_at(dofs, self.G_blocks, mb) @ N if self.residual_contact else 0.0
                gr += element_flexibility(track, X)[0]
                f = self.contact.solve(xa - (cN @ z).real - path.irregularity(X), 0.0, gr)
            return f, gk

        tick = Progress(len(path) - 1, "LSODA")
        rhs_calls = [0]

        def rhs(t, y):
            rhs_calls[0] += 1
            if rhs_calls[0] % 200 == 0:  # time as a fraction of the passage, in steps of the output grid
                tick((t - path.time[0]) / path.dt)
            z = y[2 : 2 + r] + 1j * y[2 + r :]
            f, gk = force(t, y[0], z)
            dz = lam * z + gk * f
            return np.concatenate([[y[1], (F0 * load_ramp(v * t, ramp) - f) / m], dz.real, dz.imag])

        z0, x0, v0 = self._initial(F0)
        y0 = np.concatenate([[x0, v0], z0.real, z0.imag])
        atol = np.full(len(y0), s.atol)
        atol[1] = s.atol * 100.0  # velocity
        from scipy.integrate import solve_ivp  # lazy: 0.2 s of every job's start-up otherwise

        sol = solve_ivp(
            rhs, (path.time[0], path.time[-1]), y0, method="LSODA", t_eval=path.time, rtol=s.rtol, atol=atol
        )
        tick.close()
        if not sol.success:
            raise RuntimeError(f"LSODA failed: {sol.message}")
        self.info["lsoda_rhs_evaluations"] = int(sol.nfev)
        Z_all = (sol.y[2 : 2 + r] + 1j * sol.y[2 + r :]).T
        self.F[:] = [force(tk, xk, zk)[0] for tk, xk, zk in zip(path.time, sol.y[0], Z_all)]
        self.x_a[:] = sol.y[0]
        for c0, c1 in chunks(len(path), self.chunk):
            g, c, _ = self.vectors(c0, c1)
            if accel_form:
                self.x_a[c0:c1] = np.einsum(
                    "kr,kr->k", Z_all[c0:c1], c
                ).real  # the constraint holds; LSODA's x_a drifts
            self._outputs(c0, c1, Z_all[c0:c1], c, g)

    def truncated_static_stresses(self, F0):
        """Zone stresses of the kept modes alone under F0 standing at every step (no residual terms).

        The quasi-static modal state z = -g F0 / lam has lam z + g F0 = 0: no velocity terms.
        """
        out = {name: np.empty((len(self.path), op.D.shape[0])) for name, op in self.ops.items()}
        for c0, c1 in chunks(len(self.path), self.chunk):
            g, _, _ = self.vectors(c0, c1)
            z = -g * F0 / self.basis.lam
            for name in self.ops:
                sig = (z @ self.SZ[name]).real
                if self.SV[name] is not None:
                    sig += (g @ self.SV[name]).real * F0
                out[name][c0:c1] = sig
        return section_histories(out, self.flex.side)

    def _stresses(self, k0, k1, Z, g, F):
        """Zone stresses of steps k0..k1-1 into self.sig.

        Velocities come from the modal equations, u' = Re(phi w (lam z + g F)): with truncated
        modes the g F part does not vanish, and leaving it out biases the damping-force moments.
        """
        for name in self.ops:
            sig = (Z @ self.SZ[name]).real
            if self.SV[name] is not None:
                sig += (g @ self.SV[name]).real * F[:, None]
            if self.residual:
                sig += self.stress_residual[name][k0:k1] * F[:, None]
            self.sig[name][k0:k1] = sig


@register_solver
class DirectSolver(SecondSolution, Solver):
    """Newmark average acceleration on the full FE model, one factorisation."""

    method = "direct"

    def run(self):
        track, path, w = self.track, self.path, self.model.wheel
        t = _time.perf_counter()
        h = path.dt
        a0, a1 = 4.0 / h**2, 2.0 / h
        M, C, K = track.M, track.C, track.K
        lu = sla.splu((K + a1 * C + a0 * M).tocsc())
        # dynamic flexibility on the DOFs of the element under the wheel, formed as the wheel enters it
        elem_dofs, step_elem = self.flex.elem_dofs, self.flex.step_elem
        e_now, Qe = -1, None
        load = w.static_load * path.load_factor
        F0 = load[0]  # 0 with solver.start = ramp
        wheel = TrapezoidalWheel(w.mass, load, h)
        n = len(path)
        dofs_all, N_all = path.dofs, path.N
        u = track.K_factor.solve(track.load_vector(path.x[0], F0))
        v = np.zeros_like(u)
        acc = np.zeros_like(u)
        xv = 0.0
        if self.model.solver.start == "moving":
            # quasi-steady start (see ModalSolver._initial): u = u_s - K^-1 C u_s', u' = u_s',
            # which leaves M u'' = 0 consistent
            u_next = track.K_factor.solve(track.load_vector(path.x[1], F0))
            x_stat = [N_all[k] @ uk[dofs_all[k]] + path.g_elem[k] * F0 + path.r[k] for k, uk in ((0, u), (1, u_next))]
            xv = (x_stat[1] - x_stat[0]) / h
            v = (u_next - u) / h
            u = u - track.K_factor.solve(C @ v)
        x = N_all[0] @ u[dofs_all[0]] + self.contact.deformation(F0) + path.r[0]
        f = F0
        ops = self.ops
        sig = {k: np.empty((n, op.D.shape[0])) for k, op in ops.items()}
        x_a, F, w_rail = np.empty(n), np.empty(n), np.empty(n)
        g_elem = path.g_elem
        x += g_elem[0] * F0

        def store(k):
            x_a[k], F[k] = x, f
            w_rail[k] = N_all[k] @ u[dofs_all[k]] + g_elem[k] * f
            for name, op in ops.items():
                sig[name][k] = op(u, v)

        store(0)
        self.info["precompute_time"] = _time.perf_counter() - t
        t = _time.perf_counter()
        # the paper's eq. 6 (acceleration form): rigid contact on an Euler-Bernoulli rail only (validate_model)
        rigid = self.contact.rigid
        vs = path.speed
        tick = Progress(n - 1, "direct solver")
        for k in range(n - 1):
            if k % tick.every == 0:
                tick(k)
            d, N = dofs_all[k + 1], N_all[k + 1]
            u_star = lu.solve(M @ (a0 * u + 4.0 / h * v + acc) + C @ (a1 * u + v))
            if step_elem[k + 1] != e_now:
                e_now = step_elem[k + 1]
                Qe = lu.solve(unit_columns(track.n_dof, elem_dofs[e_now]))
            q = Qe @ N
            if rigid:
                # paper eq. 6 at t_{k+1}: F = F0 - M_a (v^2 N'' u + 2 v N' u' + N u''), all affine in F
                dN, d2N = path.dN[k + 1], path.d2N[k + 1]
                acc_star = a0 * (u_star - u) - 4.0 / h * v - acc
                vel_star = v + 0.5 * h * (acc + acc_star)
                L_star = vs * vs * d2N @ u_star[d] + 2 * vs * dN @ vel_star[d] + N @ acc_star[d]
                L_F = vs * vs * d2N @ q[d] + vs * h * a0 * dN @ q[d] + a0 * N @ q[d]
                f_new = (load[k + 1] - w.mass * L_star) / (1.0 + w.mass * L_F)
            else:
                x_pred = wheel.predict(k, x, xv, f)
                f_new = self.contact.solve(
                    x_pred - N @ u_star[d] - path.r[k + 1], wheel.beta + N @ q[d], g_elem[k + 1], f
                )
            u_new = u_star + q * f_new
            acc_new = a0 * (u_new - u) - 4.0 / h * v - acc
            v = v + 0.5 * h * (acc + acc_new)
            u, acc = u_new, acc_new
            if rigid:
                x, xv = N @ u[d], 0.0
            else:
                x, xv = wheel.update(k, x, xv, f, f_new)
            f = f_new
            store(k + 1)
        tick.close()
        self.info["solve_time"] = _time.perf_counter() - t
        self.info["integrator"] = "newmark"
        return wheel_result(track, path, self.model, x_a, w_rail, F, sig, self.info, self.flex.side)
