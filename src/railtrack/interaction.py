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
scalar equation (:mod:`railtrack.contact`). ``lsoda``: the extended state
[x_a, x_a', z] goes to LSODA (variable-step Adams, switching to BDF when stiff); with
the rigid contact and no residual term, the contact force is the algebraic solution of
eq. 6 itself.

The quasi-static contribution of the truncated modes enters as the residual
flexibility g(X) = N^T G_res N in series with the contact.

Element-interior flexibility: the rail elements' shape functions solve the homogeneous
beam equations, so N(X) u misses the local deflection of the element under a load
inside it, that of a clamped-clamped beam of the element length loaded at X (for a
Timoshenko rail up to L/(4 kappa G A) at midspan). Besides the (small) bias, that makes
the wheel's path N(X) u(X) kink by about 2 F/(kappa G A) at every rail node, so each
node crossing hits the wheel with a velocity jump ~ 2 v F/(kappa G A): spurious
contact-force ripple at v/L_e, growing with speed and not vanishing with mesh
refinement. The exact local flexibility g_e(X) is added in series with the contact
(static references included), which makes the path smooth and the maxima mesh-converged.
It is left out for the rigid contact (Euler-Bernoulli rail only, where the Hermite
interpolation is already C1 and g_e <= L^3/(192 EI) is negligible).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse.linalg as sla

from .contact import ContactLaw
from .irregularity import contact_irregularity
from .modal import modal_analysis
from .parameters import validate_model
from .threads import with_limited_blas
from .track import TrackModel, combine_rail_sides, unit_columns


@dataclass
class InteractionResult:
    """Histories at every time step of one run (all SI).

    ``sigma_*`` hold every sleeper / bay of the model (columns); the evaluated zone and
    the maxima are picked by :mod:`railtrack.stresses`.
    """

    model: dict
    track: TrackModel
    time: np.ndarray
    wheel_position: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    contact_force: np.ndarray
    sigma_rail_seat: np.ndarray | None
    sigma_sleeper_centre: np.ndarray | None
    sigma_rail: np.ndarray
    static: dict
    info: dict = field(default_factory=dict)
    irregularity: np.ndarray | None = None

    def contact_loss_intervals(self):
        """Wheel positions [m] where contact was lost and recovered: [(x_lost, x_recovered), ...]."""
        lost = self.contact_force <= 0.0
        edges = np.flatnonzero(np.diff(np.concatenate([[False], lost, [False]]).astype(int)))
        x = self.wheel_position
        return [(float(x[a]), float(x[min(b, len(x) - 1)])) for a, b in zip(edges[::2], edges[1::2])]


class WheelPath:
    """Time grid, wheel positions and interpolation vectors along the run."""

    def __init__(self, track: TrackModel, model: dict):
        w, s = model["wheel"], model["solver"]
        S = track.spacing
        self.x_start, self.x_end = w["entry_bay"] * S, w["exit_bay"] * S
        self.speed = w["speed"]
        duration = (self.x_end - self.x_start) / self.speed
        n = max(1, int(math.ceil(duration / s["time_step"] - 1e-9)))
        self.dt = duration / n
        self.time = np.arange(n + 1) * self.dt
        self.x = np.minimum(self.x_start + self.speed * self.time, self.x_end)
        self.dofs, self.N, self.dN, self.d2N = track.interpolation(self.x, derivatives=True)
        # element-interior flexibility under the wheel (module docstring); not with the rigid contact
        rigid = model["wheel"]["contact"] == "rigid"
        self.g_elem = np.zeros(len(self.x)) if rigid else element_flexibility(track, self.x)
        self.model = model
        self.r = self.irregularity(self.x)

    def irregularity(self, x):
        """Rail dip plus wheel radius loss at the contact [m] (railtrack.irregularity)."""
        return contact_irregularity(self.model, x, self.x_start)

    def __len__(self):
        return len(self.time)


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


def rail_columns(track: TrackModel):
    """Free rail DOFs (w and psi) and a map free DOF -> column among them."""
    cols = np.concatenate([track.rail_w_dofs, track.rail_psi_dofs])
    cols = np.sort(cols[cols >= 0])
    where = np.full(track.n_dof, -1)
    where[cols] = np.arange(len(cols))
    return cols, where


def point_flexibility(G_cols, where, dofs, N):
    """N^T G N at every step, from the rail columns G_cols of a flexibility matrix."""
    c = where[dofs]  # (n, 4)
    Gpp = G_cols[dofs[:, :, None], c[:, None, :]]  # (n, 4, 4)
    return np.einsum("ki,kij,kj->k", N, Gpp, N)


def static_references(track: TrackModel, path: WheelPath, contact: ContactLaw, F0: float, Kinv_cols=None):
    """Static wheel displacement and stress influence lines along the path.

    Returns a dict with ``wheel_displacement`` (n_t,) for F0 standing at X(t), and the
    static stresses at every step (for the quasi-static check) and their maxima over
    the path per section (the normalisers of the paper's Fig. 2).
    """
    cols, where = rail_columns(track)
    if Kinv_cols is None:
        Kinv_cols = track.K_factor.solve(unit_columns(track.n_dof, cols))
    x_stat = (point_flexibility(Kinv_cols, where, path.dofs, path.N) + path.g_elem) * F0 + contact.deformation(F0)
    # static displacement field under F0 at each step, restricted to what the stresses need
    load_cols = where[path.dofs]  # (n, 4)
    out = {"wheel_displacement": x_stat}

    def line(op):
        R = op.D @ Kinv_cols  # (n_sec, n_cols)
        return np.einsum("skj,kj->ks", R[:, load_cols], path.N) * F0

    side = track.wheel_side(path.x)
    out["sigma_rail"] = combine_rail_sides(line(track.sigma_rail_left), line(track.sigma_rail_right), side)
    if track.sigma_rail_seat is not None:
        out["sigma_rail_seat"] = line(track.sigma_rail_seat)
        out["sigma_sleeper_centre"] = line(track.sigma_sleeper_centre)
    return out


@with_limited_blas
def simulate(model: dict) -> InteractionResult:
    """Run one wheel passage over one track model.

    Parameters
    ----------
    model : dict
        Model mapping (``railtrack.parameters``), validated here.

    Returns
    -------
    InteractionResult
    """
    model = validate_model(model)
    t0 = _time.perf_counter()
    track = TrackModel(model)
    path = WheelPath(track, model)
    w = model["wheel"]
    contact = ContactLaw(w["contact"], w["contact_stiffness"], w["hertz_constant"])
    info = {"assembly_time": _time.perf_counter() - t0, "n_dof": track.n_dof, "n_steps": len(path) - 1,
            "time_step": path.dt}
    method = model["solver"]["method"]
    if method == "modal":
        res = _ModalSolver(track, path, model, contact, info).run()
    else:
        res = _DirectSolver(track, path, model, contact, info).run()
    t1 = _time.perf_counter()
    res.static = static_references(track, path, contact, w["static_load"])
    info["static_time"] = _time.perf_counter() - t1
    info["total_time"] = _time.perf_counter() - t0
    info["contact_loss_steps"] = int(np.count_nonzero(res.contact_force <= 0.0))
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    return res


class _Wheel:
    """Trapezoidal-rule wheel: x_{k+1} = x_pred - h^2/(4 M_a) F_{k+1}."""

    def __init__(self, mass, load, dt):
        self.m, self.F0, self.h = mass, load, dt
        self.beta = dt * dt / (4.0 * mass)

    def predict(self, x, v, F):
        acc = (self.F0 - F) / self.m
        return x + self.h * v + 0.25 * self.h**2 * acc + self.beta * self.F0

    def update(self, x, v, F, F_new):
        acc, acc_new = (self.F0 - F) / self.m, (self.F0 - F_new) / self.m
        return x + self.h * v + 0.25 * self.h**2 * (acc + acc_new), v + 0.5 * self.h * (acc + acc_new)


def _result(track, path, model, x_a, w_rail, F, sig, info):
    side = track.wheel_side(path.x)
    sigma_rail = combine_rail_sides(sig["rail_left"], sig["rail_right"], side)
    return InteractionResult(
        model=model, track=track, time=path.time, wheel_position=path.x, wheel_displacement=x_a,
        rail_displacement=w_rail, contact_force=F, sigma_rail_seat=sig.get("rail_seat"),
        sigma_sleeper_centre=sig.get("sleeper_centre"), sigma_rail=sigma_rail, static={}, info=info,
        irregularity=path.r,
    )


def _operators(track):
    ops = {"rail_left": track.sigma_rail_left, "rail_right": track.sigma_rail_right}
    if track.sigma_rail_seat is not None:
        ops["rail_seat"] = track.sigma_rail_seat
        ops["sleeper_centre"] = track.sigma_sleeper_centre
    return ops


class _ModalSolver:
    def __init__(self, track, path, model, contact, info):
        self.track, self.path, self.model, self.contact, self.info = track, path, model, contact, info
        s = model["solver"]
        t = _time.perf_counter()
        self.basis = mb = modal_analysis(track, n_modes=s["n_modes"], max_frequency=s["max_frequency"])
        info["modal_time"] = _time.perf_counter() - t
        info["n_mode_pairs"] = mb.n_pairs
        info["max_mode_frequency"] = float(mb.frequencies.max())
        t = _time.perf_counter()
        self.cols, self.where = rail_columns(track)
        C_raw = np.einsum("ki,kir->kr", path.N, mb.phi[path.dofs])  # N^T phi at every step
        self.g = C_raw / mb.a  # modal load per unit contact force
        self.c = C_raw * mb.weight  # rail deflection under the wheel = Re(c . z)
        self.residual = s["residual"]
        if self.residual:
            self.G_cols = mb.residual_flexibility(self.cols)
            self.g_res = point_flexibility(self.G_cols, self.where, path.dofs, path.N) + path.g_elem
        else:
            self.g_res = path.g_elem.copy()
        self.accel_form = contact.kind == "rigid" and not self.residual
        if self.accel_form:
            # rail-head acceleration under the wheel, paper eq. 6: Re(d . z) + Re(c . lam g) F with
            # d = v^2 N''phi w + 2 v N'phi w lam + N phi w lam^2
            v = path.speed
            cd1 = np.einsum("ki,kir->kr", path.dN, mb.phi[path.dofs]) * mb.weight
            cd2 = np.einsum("ki,kir->kr", path.d2N, mb.phi[path.dofs]) * mb.weight
            self.d = v * v * cd2 + 2 * v * cd1 * mb.lam + self.c * mb.lam**2
        info["precompute_time"] = _time.perf_counter() - t

    def run(self):
        s = self.model["solver"]
        t = _time.perf_counter()
        if s["integrator"] == "exponential":
            Z, x_a, F = self._exponential()
        else:
            Z, x_a, F = self._lsoda()
        self.info["solve_time"] = _time.perf_counter() - t
        self.info["integrator"] = s["integrator"]
        t = _time.perf_counter()
        w_rail = np.einsum("kr,kr->k", Z, self.c).real + self.g_res * F
        sig = self._stresses(Z, F)
        self.info["stress_time"] = _time.perf_counter() - t
        return _result(self.track, self.path, self.model, x_a, w_rail, F, sig, self.info)

    def _initial(self, F0):
        z0 = -self.g[0] * F0 / self.basis.lam  # static equilibrium of every mode
        x0 = (self.c[0] @ z0).real + self.g_res[0] * F0 + self.contact.deformation(F0) + self.path.r[0]
        return z0, x0

    def _exponential(self):
        mb, path, w = self.basis, self.path, self.model["wheel"]
        h = path.dt
        lam = mb.lam
        E = np.exp(lam * h)
        I0 = (E - 1.0) / lam
        I1 = (E - 1.0 - lam * h) / (lam * lam * h)
        A0 = (I0 - I1)[None, :] * self.g  # weight of F_k in the step k -> k+1
        A1 = I1[None, :] * self.g  # weight of F_{k+1}
        alpha = np.einsum("kr,kr->k", self.c, A1).real
        wheel = _Wheel(w["mass"], w["static_load"], h)
        F0, Ma = w["static_load"], w["mass"]
        n = len(path)
        Z = np.empty((n, len(lam)), complex)
        x_a = np.empty(n)
        F = np.empty(n)
        z, x = self._initial(F0)
        v, f = 0.0, F0
        Z[0], x_a[0], F[0] = z, x, f
        c, g_res, solve, r = self.c, self.g_res, self.contact.solve, path.r
        if self.accel_form:
            d = self.d
            gain = 1.0 + Ma * (np.einsum("kr,kr->k", d, A1) + np.einsum("kr,kr->k", c, lam * self.g)).real
            for k in range(n - 1):
                zE = E * z + A0[k] * f
                f = (F0 - Ma * (d[k + 1] @ zE).real) / gain[k + 1]
                z = zE + A1[k + 1] * f
                Z[k + 1], F[k + 1] = z, f
            return Z, np.einsum("kr,kr->k", Z, c).real, F
        for k in range(n - 1):
            zE = E * z + A0[k] * f
            x_pred = wheel.predict(x, v, f)
            f_new = solve(x_pred - (c[k + 1] @ zE).real - r[k + 1], wheel.beta + alpha[k + 1], g_res[k + 1], f)
            z = zE + A1[k + 1] * f_new
            x, v = wheel.update(x, v, f, f_new)
            f = f_new
            Z[k + 1], x_a[k + 1], F[k + 1] = z, x, f
        return Z, x_a, F

    def _lsoda(self):
        mb, path, track, w = self.basis, self.path, self.track, self.model["wheel"]
        s = self.model["solver"]
        lam, a, weight, phi = mb.lam, mb.a, mb.weight, mb.phi
        m, F0, v = w["mass"], w["static_load"], path.speed
        r = len(lam)
        accel_form = self.contact.kind == "rigid" and not self.residual
        G_cols, where = (self.G_cols, self.where) if self.residual else (None, None)
        elem = self.contact.kind != "rigid"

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
                f = (F0 / m - rhs.real) / (1.0 / m + inst)
            else:
                gr = point_flexibility(G_cols, where, dofs[None], N[None])[0] if self.residual else 0.0
                if elem:
                    gr += element_flexibility(track, X)[0]
                f = self.contact.solve(xa - (cN @ z).real - path.irregularity(X), 0.0, gr)
            return f, gk

        def rhs(t, y):
            z = y[2 : 2 + r] + 1j * y[2 + r :]
            f, gk = force(t, y[0], z)
            dz = lam * z + gk * f
            return np.concatenate([[y[1], (F0 - f) / m], dz.real, dz.imag])

        z0, x0 = self._initial(F0)
        y0 = np.concatenate([[x0, 0.0], z0.real, z0.imag])
        atol = np.full(len(y0), s["atol"])
        atol[1] = s["atol"] * 100.0  # velocity
        from scipy.integrate import solve_ivp  # lazy: 0.2 s of every job's start-up otherwise

        sol = solve_ivp(rhs, (path.time[0], path.time[-1]), y0, method="LSODA", t_eval=path.time,
                        rtol=s["rtol"], atol=atol)
        if not sol.success:
            raise RuntimeError(f"LSODA failed: {sol.message}")
        self.info["lsoda_rhs_evaluations"] = int(sol.nfev)
        Z = (sol.y[2 : 2 + r] + 1j * sol.y[2 + r :]).T
        x_a = sol.y[0]
        F = np.array([force(tk, xk, zk)[0] for tk, xk, zk in zip(path.time, x_a, Z)])
        if accel_form:
            x_a = np.einsum("kr,kr->k", Z, self.c).real  # the constraint holds; LSODA's x_a drifts
        return Z, x_a, F

    def _stresses(self, Z, F):
        mb = self.basis
        out = {}
        for name, op in _operators(self.track).items():
            SD = op.D @ (mb.phi * mb.weight)
            SVw = op.V @ (mb.phi * mb.weight)
            # velocities from the modal equations, u' = Re(phi w (lam z + g F)): with truncated modes the
            # g F part does not vanish, and leaving it out biases the damping-force moments
            sig = (Z @ (SD + SVw * mb.lam).T).real
            if SVw.any():
                sig += (self.g @ SVw.T).real * F[:, None]
            if self.residual:
                R = op.D @ self.G_cols
                load_cols = self.where[self.path.dofs]
                sig += np.einsum("skj,kj->ks", R[:, load_cols], self.path.N) * F[:, None]
            out[name] = sig
        return out


class _DirectSolver:
    """Newmark average acceleration on the full FE model, one factorisation."""

    def __init__(self, track, path, model, contact, info):
        self.track, self.path, self.model, self.contact, self.info = track, path, model, contact, info

    def run(self):
        track, path, w = self.track, self.path, self.model["wheel"]
        t = _time.perf_counter()
        h = path.dt
        a0, a1 = 4.0 / h**2, 2.0 / h
        M, C, K = track.M, track.C, track.K
        lu = sla.splu((K + a1 * C + a0 * M).tocsc())
        cols, where = rail_columns(track)
        Q = lu.solve(unit_columns(track.n_dof, cols))
        F0 = w["static_load"]
        wheel = _Wheel(w["mass"], F0, h)
        n = len(path)
        dofs_all, N_all = path.dofs, path.N
        u = track.K_factor.solve(track.load_vector(path.x[0], F0))
        v = np.zeros_like(u)
        acc = np.zeros_like(u)
        x = N_all[0] @ u[dofs_all[0]] + self.contact.deformation(F0) + path.r[0]
        f, xv = F0, 0.0
        ops = _operators(track)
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
        rigid = self.contact.kind == "rigid"
        vs = path.speed
        for k in range(n - 1):
            d, N = dofs_all[k + 1], N_all[k + 1]
            u_star = lu.solve(M @ (a0 * u + 4.0 / h * v + acc) + C @ (a1 * u + v))
            q = Q[:, where[d]] @ N
            if rigid:
                # paper eq. 6 at t_{k+1}: F = F0 - M_a (v^2 N'' u + 2 v N' u' + N u''), all affine in F
                dN, d2N = path.dN[k + 1], path.d2N[k + 1]
                acc_star = a0 * (u_star - u) - 4.0 / h * v - acc
                vel_star = v + 0.5 * h * (acc + acc_star)
                L_star = vs * vs * d2N @ u_star[d] + 2 * vs * dN @ vel_star[d] + N @ acc_star[d]
                L_F = vs * vs * d2N @ q[d] + vs * h * a0 * dN @ q[d] + a0 * N @ q[d]
                f_new = (F0 - w["mass"] * L_star) / (1.0 + w["mass"] * L_F)
            else:
                x_pred = wheel.predict(x, xv, f)
                f_new = self.contact.solve(x_pred - N @ u_star[d] - path.r[k + 1], wheel.beta + N @ q[d], g_elem[k + 1], f)
            u_new = u_star + q * f_new
            acc_new = a0 * (u_new - u) - 4.0 / h * v - acc
            v = v + 0.5 * h * (acc + acc_new)
            u, acc = u_new, acc_new
            if rigid:
                x, xv = N @ u[d], 0.0
            else:
                x, xv = wheel.update(x, xv, f, f_new)
            f = f_new
            store(k + 1)
        self.info["solve_time"] = _time.perf_counter() - t
        self.info["integrator"] = "newmark"
        return _result(track, path, self.model, x_a, w_rail, F, sig, self.info)
