"""Several wheels in the periodic steady state (``solver.method: periodic`` with ``vehicle.wheels``).

Wheels at fixed offsets a_j behind a reference, all at the speed v, load the infinite periodic track
periodically too: shifting the track by one bay and the time by T = L / v maps the loaded track onto
itself. Derivation in docs/periodic.md ("Several wheels"); in short:

- **Each wheel at its own instants.** Wheel j is sampled at the n instants at which it stands over a
  rail node of a bay: at t_k + tau_j, t_k = k T / n, tau_j = (a_j - a_1) / v (the first listed wheel is
  the reference). The offsets need not be multiples of the node spacing: nothing is rounded.
- **Track.** The rail under wheel i at its k-th instant per force sample l of wheel j is the moving-frame
  receptance of the single wheel with the time shift tau_i - tau_j as a phase per fixed-frame frequency,

      H_ij[k, l] = (1 / N) sum_r H_r(x_k, x_l) e^{i omega_r (t_k - t_l + tau_i - tau_j)}

  (:func:`railtrack.dynamics.periodic.moving_receptance` with a complex weight). The ring of Bloch
  phases is lengthened by the vehicle's length, so that every wheel has the single wheel's ring around it.
- **Vehicle.** The running gear (the wheel masses, and with ``vehicle.bogie`` the frame's bounce and
  pitch on the primary springs and dampers, :func:`railtrack.dynamics.vehicle.running_gear_matrices`) is
  linear and time-invariant: at harmonic m Omega its receptance at the wheels is
  R_m = -[(K - (m Omega)^2 M + i m Omega C)^-1]_wheels, and between the samples of wheels i and j it acts
  with the phase e^{i m Omega (tau_i - tau_j)}. The mean (m = 0) is the static equilibrium: the unknown mean
  displacements Q of the running gear with K Q + P^T mean(F) = L (L the static wheel loads on the wheels):
  without the bogie the mean contact force of every wheel is its static load, with it the frame may
  redistribute the loads of three or more wheels as the time domain does.
- **Contact.** delta_i = x_i - w_i - r_i at every sample of every wheel, the wheel section's law (Hertz with
  loss of contact, linear, rigid): one coupled harmonic balance, Newton's method on all samples.
  ``r`` (an irregularity per wheel and sample) is zero: excitations are refused as for one wheel.

The fixed sections (the sleeper at x = 0, the rail at x = L/2) respond to the sum of the wheels: each
wheel's share is the single wheel's passage history of its own force samples, on its own instants
(:func:`railtrack.dynamics.periodic.fixed_sections`), and a section's history is the sum of the shares at
the wheels' positions (:meth:`PeriodicVehicleSteadyState.section_history`).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np

from railtrack.dynamics import periodic
from railtrack.dynamics.contact import contact_law
from railtrack.dynamics.periodic import PeriodicSteadyState, _circulant, _guards, fixed_sections, moving_frame
from railtrack.dynamics.periodic_track import BlochKernel, direct_cell, support
from railtrack.dynamics.vehicle import running_gear_matrices
from railtrack.errors import ModelError
from railtrack.model.budget import vehicle_span_bays
from railtrack.model.typed import Model, parse_model

__all__ = ["PeriodicVehicleSteadyState", "vehicle_steady_state", "refuse_unsupported", "fourier_shift"]


@dataclass(kw_only=True)
class PeriodicVehicleSteadyState(PeriodicSteadyState):
    """The periodic steady state of several wheels (SI units): the single wheel's fields, per wheel.

    Wheel j (as listed in ``vehicle.wheels``) is given at its own ``n_samples`` instants over one period,
    ``time + delay[j]``: there it stands over the rail node at x_k = k L / n of a bay (``delay[j]`` =
    (offset_j - offset_1) / v). ``contact_force``, ``wheel_displacement``, ``rail_displacement`` are
    (n_wheels, n_samples) there. The fixed sections' histories (the sleeper at x = 0, the rail at x = L/2)
    are given per wheel, (n_wheels, N): the share of wheel j over one ring revolution, index N/2 + d with
    wheel j d nodes past the section (``passage_time``, its own instants); a section's history is their
    sum (:meth:`section_history`). ``static`` holds the same for the static wheel loads standing there.
    """

    offset: np.ndarray
    delay: np.ndarray
    mass: np.ndarray
    static_load: np.ndarray

    def section_history(self, shares, position):
        """A section's history from the wheels' ``shares`` (n_wheels, N) at ``position`` (n_t, n_wheels): each
        wheel's distance past the section in nodes. At a whole number of nodes the share is the wheel's own
        sample; between, it is interpolated linearly (the shares have a cusp where the wheel is over the
        section, which a trigonometric interpolant would overshoot). Beyond half the ring the share is held at
        the ring's end (at most ``info["periodic_ring_residue"]`` of its maximum, guarded)."""
        N = shares.shape[1]
        u = np.clip(np.asarray(position, float) + N // 2, 0.0, N - 1.0)
        k = np.minimum(np.floor(u).astype(int), N - 2)
        f = u - k
        cols = np.arange(shares.shape[0])[None, :]
        return ((1.0 - f) * shares[cols, k] + f * shares[cols, k + 1]).sum(axis=1)

    def at_positions(self, values, position):
        """Per-wheel samples ``values`` (n_wheels, n) at the wheels' ``position`` (n_t, n_wheels) in nodes from a
        sleeper: its own sample at a whole number of nodes, linear between (the histories have a kink where the
        wheel passes a sleeper)."""
        n = values.shape[1]
        u = np.asarray(position, float)
        k = np.floor(u).astype(int)
        f = u - k
        cols = np.arange(values.shape[0])[None, :]
        return (1.0 - f) * values[cols, k % n] + f * values[cols, (k + 1) % n]


def fourier_shift(x, shift, axis=-1):
    """The band-limited interpolant of the periodic samples ``x`` at the indices i + ``shift`` (real)."""
    n = x.shape[axis]
    X = np.fft.rfft(x, axis=axis)
    m = np.arange(X.shape[axis])
    phase = np.exp(2j * np.pi * m * shift / n)  # the Nyquist bin: irfft takes the real part (half at +- n/2)
    shape = [1] * X.ndim
    shape[axis] = -1
    return np.fft.irfft(X * phase.reshape(shape), n=n, axis=axis)


def refuse_unsupported(model: Model):
    """ModelError for what the periodic steady state of a vehicle cannot represent (the key, why, the alternative)."""
    alt = "use solver.method = modal (or direct), the time-domain solvers"
    for i, wh in enumerate(model.wheels):
        if wh.flat_length > 0:
            raise ModelError(
                f"solver.method = periodic cannot run vehicle.wheels[{i}].flat_length = {wh.flat_length:g} m: a wheel "
                f"flat repeats with the wheel's circumference, not the sleeper spacing, so the response is not "
                f"periodic in T = L / v; {alt}"
            )
    if model.irregularity.kind != "none":
        raise ModelError(
            f"solver.method = periodic cannot run irregularity.kind = {model.irregularity.kind!r} under several wheels: "
            "a corrugation periodic in L runs with one wheel only (the wheels' dips at their own samples are not "
            f"built); leave vehicle.wheels out or {alt}"
        )
    periodic.refuse_unsupported(model, several_wheels=True)


def ring_bays(model: Model, n_bays: int) -> int:
    """Bloch phases for the vehicle: the single wheel's ring plus the vehicle's length, so that the ring's
    far side is at least n_bays / 2 bays from every wheel (the closure the ring-residue guard measures)."""
    return int(n_bays) + vehicle_span_bays(model)


def gear_receptance(M, C, K, n_wheels, omega):
    """R(omega) = -[(K - omega^2 M + i omega C)^-1]_wheels: wheel displacement per contact force (upwards on
    the wheel, hence the sign), shape (len(omega), n_wheels, n_wheels); omega != 0."""
    Z = K[None] - omega[:, None, None] ** 2 * M[None] + 1j * omega[:, None, None] * C[None]
    return -np.linalg.inv(Z)[:, :n_wheels, :n_wheels]


def gear_block(M, C, K, n_wheels, n, Omega, tau):
    """The running gear between the samples of every pair of wheels, (n_wheels n, n_wheels n) [m/N]: block (i, j)
    the wheel displacements of wheel i at its instants t_k + tau_i per contact-force sample of wheel j at
    t_l + tau_j, on the harmonics m Omega, m != 0 (the mean is the static equilibrium, solved apart): the
    circulant with eigenvalues R_m[i, j] e^{i m Omega (tau_i - tau_j)} (:func:`gear_receptance`)."""
    m = np.fft.fftfreq(n, 1.0 / n)
    R = np.zeros((n, n_wheels, n_wheels), complex)
    R[m != 0] = gear_receptance(M, C, K, n_wheels, m[m != 0] * Omega)
    return _blocks(lambda i, j: _circulant(R[:, i, j] * np.exp(1j * m * Omega * (tau[i] - tau[j]))), n_wheels, n)


def _blocks(fun, n_wheels, n):
    """Block matrix (n_wheels n, n_wheels n) with block (i, j) = fun(i, j)."""
    out = np.empty((n_wheels * n, n_wheels * n))
    for i in range(n_wheels):
        for j in range(n_wheels):
            out[i * n : (i + 1) * n, j * n : (j + 1) * n] = fun(i, j)
    return out


def solve_vehicle_contact(wheel, D, P, K, L, r=None):
    """The coupled harmonic balance of all wheels on their samples.

    delta = P_s Q + D F - r, F = f(delta) (the wheel section's law), P^T mean(F) + K Q = L, where
    D (n_w n, n_w n) = vehicle - track receptance, P (n_w, n_q) picks the wheels from the running gear's
    DOFs (P_s repeats its rows over each wheel's samples), K (n_q, n_q) the running gear's stiffness, L
    (n_q,) the static loads, Q the mean DOFs; r (n_w n,) a rail irregularity under each wheel (None: 0).
    Returns F (n_w n,), Q (n_q,) and the Newton iterations.
    """
    nw, nq = P.shape
    nt = len(D)
    n = nt // nw
    r = np.zeros(nt) if r is None else np.asarray(r, float)
    Ps = np.repeat(P, n, axis=0)  # (nt, nq)
    mean = np.kron(np.eye(nw), np.full((1, n), 1.0 / n))  # (nw, nt)
    F0 = np.repeat(L[:nw], n)
    s = float(np.abs(np.diag(D)).max())  # a compliance [m/N]: the mean DOFs as s Q' [N], the static rows times s

    def solve(A_contact, rhs_contact):  # [A_c, Ps; P^T mean, K] [F; Q] = [rhs_c; L], scaled
        A = np.zeros((nt + nq, nt + nq))
        A[:nt, :nt] = A_contact
        A[:nt, nt:] = Ps
        A[nt:, :nt] = s * (P.T @ mean)
        A[nt:, nt:] = s * K
        x = np.linalg.solve(A * np.r_[np.ones(nt), np.full(nq, s)][None, :], np.r_[rhs_contact, s * L])
        return x[:nt], s * x[nt:]

    if wheel.contact in ("rigid", "linear"):
        comp = 0.0 if wheel.contact == "rigid" else 1.0 / wheel.contact_stiffness
        F, Q = solve(D - comp * np.eye(nt), r)  # bilateral: the force may be tensile, as in the time domain
        return F, Q, 1
    CH = wheel.hertz_constant
    d0 = (F0 / CH) ** (2.0 / 3.0)
    k0 = 1.5 * CH * np.sqrt(d0)
    # start: the contact linearised about the static compression (delta = d0 + (F - F0) / k0)
    F, Q = solve(D - np.diag(1.0 / k0), r + d0 - F0 / k0)
    d = d0 + (F - F0) / k0
    scale = float(d0.max())
    for it in range(1, 101):
        dp = np.maximum(d, 0.0)
        f = CH * dp**1.5
        fp = 1.5 * CH * np.sqrt(dp)
        res = np.r_[d - Ps @ Q - D @ f + r, s * (P.T @ (mean @ f) + K @ Q - L)]
        J = np.zeros((nt + nq, nt + nq))
        J[:nt, :nt] = np.eye(nt) - D * fp[None, :]
        J[:nt, nt:] = -Ps * s
        J[nt:, :nt] = s * (P.T @ mean) * fp[None, :]
        J[nt:, nt:] = s * K * s
        step = np.linalg.solve(J, res)
        d, Q = d - step[:nt], Q - s * step[nt:]
        if np.max(np.abs(step[:nt])) <= 1e-12 * scale:
            break
    else:
        raise ModelError("the periodic vehicle steady state's contact iteration did not converge in 100 Newton steps")
    return CH * np.maximum(d, 0.0) ** 1.5, Q, it


def static_flexibility(track, rail, n_samples: int, n_bays: int):
    """Static rail deflection at node k of a bay per unit force at x_k + d h on the infinite track (ring of
    ``n_bays`` Bloch phases): shape (n_samples, N), column N/2 + d (d = -N/2 .. N/2 - 1), h = L / n_samples."""
    n, N = n_samples, n_samples * n_bays
    L = track.sleeper_spacing
    K_s0 = complex(support(track, np.zeros(1)).stiffness[0])
    phi = 2 * np.pi * np.arange(1, n_bays) / n_bays
    ker = BlochKernel(rail, L, n, np.zeros(len(phi)), phi)
    cJ = K_s0 / (1.0 + K_s0 * ker.Gw.mean(axis=1))
    g = ker.green()[..., 0]  # (J, d): free rail at node d per unit force at node 0 of the same bay
    d = np.arange(n)[:, None] - np.arange(n)[None, :]  # k - l
    wrap = np.where(d < 0, np.exp(-1j * phi)[:, None, None], 1.0)
    Gf = g[:, d % n] * wrap  # (J, k, l)
    W = np.empty((n_bays, n, n), complex)  # (phase, k, l): node k per unit force at node l, Bloch phase
    W[0] = direct_cell(rail, L, n, 0.0, K_s0)[:, 0, :]
    W[1:] = Gf - g[:, :, None] * (cJ[:, None] * Gf[:, 0, :])[:, None, :]
    bays = np.arange(n_bays)
    phase = np.exp(1j * np.r_[0.0, phi][:, None] * bays[None, :])  # (J, b): the load in bay -b
    vals = np.einsum("jb,jkl->bkl", phase, W).real / n_bays
    k, l_ = np.arange(n)[:, None], np.arange(n)[None, :]
    out = np.empty((n, N))
    for b in bays:
        out[k, (l_ - b * n - k + N // 2) % N] = vals[b]
    return out


def vehicle_steady_state(model: Model | dict, n_samples: int | None = None, n_bays: int | None = None):
    """The periodic steady state of the wheels of ``vehicle.wheels`` on the infinite periodic track.

    ``n_samples`` per period (default ``solver.periodic_samples``); ``n_bays`` the single wheel's Bloch
    phases (default ``solver.periodic_bays``), to which the vehicle's length in bays is added
    (:func:`ring_bays`); with ``n_bays`` not given, the single wheel's phases are doubled until the ring
    residue is within ``periodic.MAX_RING_RESIDUE``, as :func:`railtrack.dynamics.periodic.steady_state` does.
    Returns :class:`PeriodicVehicleSteadyState`.
    """
    t0 = _time.perf_counter()
    model = parse_model(model)
    refuse_unsupported(model)
    # the single wheel's phases, grown as for one wheel; the ring adds the vehicle's length (ring_bays)
    return periodic.on_grown_ring(
        model, n_samples, n_bays, lambda n, bays: _vehicle_steady_state(model, n, ring_bays(model, bays), t0), t0
    )


def _vehicle_steady_state(model: Model, n: int, n_bays: int, t0: float) -> PeriodicVehicleSteadyState:
    """:func:`vehicle_steady_state` on a ring of ``n_bays`` Bloch phases; the guards' figures in info, not warned."""
    track, w = model.track, model.wheel
    L, v = track.sleeper_spacing, w.speed
    wheels = model.wheels
    nw = len(wheels)
    offset = np.array([wh.offset for wh in wheels])
    mass = np.array([wh.mass for wh in wheels])
    F0 = np.array([wh.static_load for wh in wheels])
    tau = (offset - offset[0]) / v  # wheel j over node k at t_k + tau_j
    M, C, K, _arm, gear_info = running_gear_matrices(model, mass, F0)
    nq = len(M)
    P = np.eye(nw, nq)
    mf = moving_frame(track, v, n, n_bays)
    T, rail, N = mf.period, mf.rail, mf.N
    weight = np.where(mf.r[1:] < N // 2, 2.0, 1.0)
    H = {}
    for i in range(nw):
        for j in range(nw):
            if i == j:
                H[i, j] = mf.H
            else:
                shift = np.exp(1j * mf.omega[1:] * (tau[i] - tau[j]))
                H[i, j] = periodic.moving_receptance(
                    rail, L, mf.K_s0, mf.support.stiffness[1:], mf.kernel, n, N, weight * shift
                )[0]
    t1 = _time.perf_counter()
    Pdyn = gear_block(M, C, K, nw, n, 2 * np.pi / T, tau)
    Hb = _blocks(lambda i, j: H[i, j], nw, n)
    F, Q, iterations = solve_vehicle_contact(w, Pdyn - Hb, P, K, np.r_[F0, np.zeros(nq - nw)])
    t2 = _time.perf_counter()
    x_wheel = (np.repeat(P @ Q, n) + Pdyn @ F).reshape(nw, n)
    w_rail = (Hb @ F).reshape(nw, n)
    F = F.reshape(nw, n)
    shares = [fixed_sections(mf, F[j]) for j in range(nw)]  # each wheel's share, on its own instants
    histories = {k: None if shares[0][k] is None else np.stack([sh[k] for sh in shares]) for k in shares[0]}
    dt = T / n
    passage_time = (np.arange(N) - N // 2) * dt
    t3 = _time.perf_counter()
    static = vehicle_static_references(model, rail, n, n_bays, offset, F0)
    info = {
        "solver": "periodic steady state (Floquet-Bloch, exact members, harmonic balance), several wheels",
        "periodic_steady_state": True,
        "periodic_samples": n,
        "periodic_bays": n_bays,
        "periodic_frequencies": N,
        "periodic_band_frequency": n / (2 * T),
        "periodic_sleeper_interpolation_error": mf.support.interpolation_error,
        "period": T,
        "time_step": dt,
        "n_wheels": nw,
        "contact_iterations": iterations,
        "kernel_time": t1 - t0,
        "contact_time": t2 - t1,
        "sections_time": t3 - t2,
        "static_time": _time.perf_counter() - t3,
        **gear_info,
    }
    # the guards of the single wheel: the worst wheel's force spectrum, every wheel's share of every section
    tails = [np.abs(np.fft.rfft(f))[max(1, (n // 2 + 1) * 3 // 4) :].max() / F0[j] for j, f in enumerate(F)]
    worst = int(np.argmax(tails))
    rings = [share for h in histories.values() if h is not None for share in h]
    info.update(_guards(F[worst], F0[worst], rings, mf.kernel, mf.H))
    return PeriodicVehicleSteadyState(
        speed=v,
        spacing=L,
        period=T,
        time=np.arange(n) * dt,
        offset=offset,
        delay=tau,
        mass=mass,
        static_load=F0,
        contact_force=F,
        wheel_displacement=x_wheel,
        rail_displacement=w_rail,
        passage_time=passage_time,
        sigma_rail_seat=histories["sigma_rail_seat"],
        sigma_sleeper_centre=histories["sigma_sleeper_centre"],
        sigma_rail=histories["sigma_rail"],
        pad_force=histories["pad_force"],
        static=static,
        info=info,
    )


_STATIC_FLEXIBILITY: dict = {}


def vehicle_static_references(model, rail, n, n_bays, offset, F0):
    """Static references of the vehicle standing at every position: superposed single-wheel influence lines.

    ``wheel_displacement`` (n_wheels, n): wheel i over node k of a bay (its own samples), the rail deflection
    under it from every wheel's static load plus its contact deformation, the other wheels between the nodes
    by the band-limited interpolation of the node values (the v -> 0 limit of the dynamic sums, away from
    the cusp under the load); ``sigma_*``, ``pad_force`` (n_wheels, N): each wheel's static share, laid out
    as the passage histories' shares.
    """
    h = model.track.sleeper_spacing / n
    w = model.wheel
    key = repr((model.to_dict()["track"], n, n_bays))  # a speed sweep changes neither
    if key not in _STATIC_FLEXIBILITY:
        if len(_STATIC_FLEXIBILITY) >= 8:
            _STATIC_FLEXIBILITY.pop(next(iter(_STATIC_FLEXIBILITY)))
        _STATIC_FLEXIBILITY[key] = static_flexibility(model.track, rail, n, n_bays)
    S = _STATIC_FLEXIBILITY[key]
    nw = len(offset)
    wd = np.zeros((nw, n))
    for i in range(nw):
        for j in range(nw):  # wheel j stands (a_j - a_i) behind wheel i
            if j != i:
                wd[i] += F0[j] * fourier_shift(S, -(offset[j] - offset[i]) / h)[:, S.shape[1] // 2]
        wd[i] += F0[i] * S[:, S.shape[1] // 2] + contact_law(w).deformation(F0[i])
    out = {"wheel_displacement": wd}
    single = periodic._cached_static(model, rail, n, n_bays)  # lines of F0 = wheel.static_load, centred
    for name, line in single.items():
        if name != "wheel_displacement":
            out[name] = np.outer(F0 / w.static_load, line)
    return out
