"""Steady state of a wheel at constant speed on an infinite periodic track (``solver.method: periodic``).

On an infinite track of identical bays of length L a wheel at constant speed v has a steady state
that repeats with the sleeper-passing period T = L / v in the frame that moves with the wheel. In the
fixed frame every field then obeys f(x + L, t + T) = f(x, t), so its Fourier transform in time is
Bloch-periodic in x with the phase e^{-i omega T} per bay: each frequency is one Bloch problem on one
bay (:mod:`railtrack.dynamics.periodic_track`, exact members, no mesh, no modes).

Discretisation (docs/periodic.md): the wheel is sampled at ``n_samples`` instants t_k = k T / n per
period, at the rail nodes x_k = v t_k; the Brillouin zone by ``n_bays`` Bloch phases (the trapezoidal
rule, exponentially convergent on a damped track; equivalently a ring of ``n_bays`` bays). The fixed-frame
frequencies are then omega_r = r Omega / n_bays, |r| <= n_bays n_samples / 2, Omega = 2 pi / T, and the
moving-frame receptance that maps the contact-force samples to the rail deflection under the wheel is

    H[k, l] = (1 / N) sum_r H_r(x_k, x_l) e^{i omega_r (t_k - t_l)},   N = n_bays n_samples,

H_r the Bloch receptance of the bay at omega_r. Over this full window the sum is exactly the static
flexibility as v -> 0 (no truncation of the quasi-static part), and its dynamic part is the band the
samples resolve. The wheel (M a'' + F = F_0) is diagonal in the harmonics of T; the contact law is
applied at the samples, and the steady state is solved by Newton's method on the samples (harmonic
balance with the alternation frequency/time done by the dense circulant matrices): Hertz with loss of
contact, linear or rigid contact.
"""

from __future__ import annotations

import time as _time
import warnings
from dataclasses import dataclass, field

import numpy as np

from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.periodic_pads import PadBay, dense_cell, pad_zone
from railtrack.dynamics.periodic_track import BlochKernel, direct_cell, rail_beam, support, support_on_grid
from railtrack.errors import ModelError
from railtrack.model.budget import periodic_ring_fits
from railtrack.model.typed import Model, parse_model

__all__ = ["PeriodicSteadyState", "steady_state", "refuse_unsupported", "moving_frame", "MovingFrame"]

#: largest share of the passage history left at the ends of the ring (the closure of the Brillouin sum); the
#: maxima are then within about a third of it of an endless ring (at most 0.3 x the residue measured, docs/periodic.md)
MAX_RING_RESIDUE = 3e-3
#: largest relative round-off left by the support correction near a free-rail wave
MAX_CANCELLATION = 1e-6
#: largest amplitude of the upper quarter of the contact force's harmonics, relative to the static load
MAX_SPECTRAL_TAIL = 2e-3
#: the wheel.contact laws the harmonic balance solves (:func:`_solve_contact`)
CONTACT_LAWS = frozenset({"rigid", "linear", "hertz"})
#: the excitations it handles (irregularity.kind; "flat" would be a wheel flat): only those periodic in L
#: ("sinusoidal" only as a corrugation whose wavelength divides L and which covers the wheel's path)
EXCITATIONS = frozenset({"none", "sinusoidal"})
#: the Bloch phases are doubled until the ring residue is within MAX_RING_RESIDUE, up to this many doublings
MAX_RING_DOUBLINGS = 3


@dataclass
class PeriodicSteadyState:
    """The periodic steady state (SI units).

    ``time`` (n_samples,) spans one period T from the wheel over a sleeper (t = 0, x = 0);
    ``passage_time`` (n_bays n_samples,) the passage of the wheel over a fixed section, centred on
    it (t = 0: wheel over the section), at which the histories of the sleeper at x = 0
    (sigma_rail_seat, sigma_sleeper_centre, pad_force: the pad force, compression positive) and of the
    rail section at x = L/2 (sigma_rail) are given. ``static`` holds the same quantities for F_0 standing at each position.
    """

    speed: float
    spacing: float
    period: float
    time: np.ndarray
    contact_force: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    passage_time: np.ndarray
    sigma_rail_seat: np.ndarray | None
    sigma_sleeper_centre: np.ndarray | None
    sigma_rail: np.ndarray
    pad_force: np.ndarray
    static: dict
    info: dict = field(default_factory=dict)


def refuse_unsupported(model: Model, several_wheels: bool = False):
    """ModelError for what the periodic steady state cannot represent, naming the key and the alternative.

    ``several_wheels``: the caller runs ``vehicle.wheels`` (:mod:`railtrack.dynamics.periodic_vehicle`)."""
    w, irr = model.wheel, model.irregularity
    alt = "use solver.method = modal (or direct), the time-domain solvers"
    if w.contact not in CONTACT_LAWS:
        raise ModelError(
            f"solver.method = periodic cannot run wheel.contact = {w.contact!r}: its harmonic balance solves "
            f"{sorted(CONTACT_LAWS)}; {alt}"
        )
    if irr.kind not in EXCITATIONS:
        raise ModelError(
            f"solver.method = periodic cannot run irregularity.kind = {irr.kind!r}: a random or measured "
            f"profile is not periodic in the sleeper spacing, so there is no steady state periodic in T = L / v; {alt}"
        )
    if irr.kind == "sinusoidal":
        _check_corrugation(model, alt)
    if w.flat_length > 0 and "flat" not in EXCITATIONS:
        raise ModelError(
            f"solver.method = periodic cannot run wheel.flat_length = {w.flat_length:g} m: a wheel flat repeats with "
            f"the wheel's circumference, not the sleeper spacing, so the response is not periodic in T = L / v; {alt}"
        )
    if model.vehicle.wheels is not None and not several_wheels:
        raise ModelError(
            "steady_state runs the wheel section's one wheel: a model with vehicle.wheels is the steady state of "
            "railtrack.dynamics.periodic_vehicle.vehicle_steady_state (simulate picks it)"
        )
    if not w.speed > 0:
        raise ModelError(f"solver.method = periodic needs wheel.speed > 0, got {w.speed!r}")


def _check_corrugation(model: Model, alt: str):
    """A sinusoidal irregularity is a steady excitation only as a corrugation periodic in L over the whole path."""
    irr, L, w = model.irregularity, model.track.sleeper_spacing, model.wheel
    per_bay = L / irr.wavelength
    if abs(per_bay - round(per_bay)) > 1e-6 * per_bay or round(per_bay) < 1:
        raise ModelError(
            f"solver.method = periodic cannot run irregularity.wavelength = {irr.wavelength:.9g} m: the steady state is "
            f"periodic in the sleeper spacing {L:g} m, so the corrugation's wavelength must divide it (L / wavelength = "
            f"{per_bay:.9g}, allowed: a whole number to 1e-6, e.g. {L:g}, {L / 2:.9g} or {L / 3:.9g} m); {alt}"
        )
    n, need = model.solver.periodic_samples, 10 * round(per_bay)
    if n < need:  # fewer samples than the corrugation asks: its harmonic aliases onto lower ones (silently)
        raise ModelError(
            f"solver.periodic_samples = {n} is too few for irregularity.wavelength = {irr.wavelength:.9g} m: the "
            f"corrugation repeats {round(per_bay)} times per bay and needs 10 samples per wavelength, as the time "
            f"domain's step guard asks; allowed: solver.periodic_samples >= {need + need % 2}"
        )
    first, last = irr.start, irr.start + irr.n_wavelengths * irr.wavelength
    x0, x1 = w.entry_bay * L, w.exit_bay * L
    if first > x0 or last < x1:
        raise ModelError(
            f"solver.method = periodic cannot run a corrugation over x = {first:g} .. {last:g} m "
            f"(irregularity.start, n_wavelengths = {irr.n_wavelengths}): the steady state is the response inside an "
            f"endless corrugation, so it must cover the wheel's whole path x = {x0:g} .. {x1:g} m "
            f"(wheel.entry_bay .. exit_bay); allowed: irregularity.start <= {x0:g} m and start + n_wavelengths "
            f"wavelength >= {x1:g} m; a corrugation patch with its ends needs the time domain: {alt}"
        )


def rail_dip(model: Model, n_samples: int):
    """The rail-top dip [m] at the samples x_k = k L / n_samples of a bay inside the corrugation (zero if smooth)."""
    from railtrack.dynamics.irregularity import rail_profile

    L = model.track.sleeper_spacing
    x = np.ceil(model.irregularity.start / L) * L + np.arange(n_samples) * (L / n_samples)
    return rail_profile(model, x)  # periodic in L: any bay inside the patch


def _circulant(eig):
    """Real circulant matrix with eigenvalues ``eig`` (numpy FFT order): C[k, l] = ifft(eig)[k - l]."""
    n = len(eig)
    col = np.fft.ifft(eig)
    idx = (np.arange(n)[:, None] - np.arange(n)[None, :]) % n
    return col[idx].real


def moving_receptance(rail, spacing, sup0, sup, ker, n_samples, N, weight=1.0):
    """The moving-frame receptance H[k, l] (rail under the wheel at t_k per force sample at t_l) [m/N].

    ``ker`` and ``sup`` are the Bloch kernel and supports at the frequencies r != 0 of the window
    (or at r > 0 only, with ``weight`` 2 for a conjugate pair, 1 for the Nyquist frequency: the
    structure is real, so the contribution of -r is the conjugate of that of r); ``sup0`` K_s(0).
    """
    Gw = ker.Gw  # (R, n)
    g00 = Gw.mean(axis=1)
    c = sup / (1.0 + sup * g00)
    weight = np.broadcast_to(np.asarray(weight), c.shape)  # complex: times e^{i omega_r tau}, a time shift tau
    A = (weight[:, None] * Gw).sum(axis=0) / N
    H = _circulant(A).astype(complex)
    U = np.fft.ifft(Gw, axis=1)  # (R, n): U[r, k]
    V = np.fft.fft(Gw, axis=1) / n_samples  # V[r, l]
    H -= (U.T * (weight * c / N)) @ V
    H0 = direct_cell(rail, spacing, n_samples, 0.0, sup0)
    H += H0[:, 0, :] / N
    return H.real, c


@dataclass
class MovingFrame:
    """The track seen from a load moving at ``speed``: the window of frequencies and its receptance.

    ``H`` (n_samples, n_samples) [m/N] maps force samples at t_l = l T / n_samples (the load at
    x_l = v t_l) to the rail deflection under the load at t_k; ``r`` the frequency indices 0..N/2 of
    the window (omega_r = r Omega / n_bays, Bloch phase -2 pi r / n_bays), ``support`` and
    ``kernel`` the supports and the free rail at them (``kernel`` at r > 0), ``c`` the support
    corrections at r > 0.
    """

    period: float
    rail: object
    N: int
    r: np.ndarray
    omega: np.ndarray
    support: object
    kernel: BlochKernel
    K_s0: complex
    H: np.ndarray
    c: np.ndarray
    #: distributed pads (track.pad.model: distributed): the bay's pad at r > 0 (:class:`periodic_pads.PadBay`),
    #: the zone displacements per force sample ``pad_columns`` (r > 0, (R, q, n)) and the phase-0 cell at r = 0
    #: (:func:`periodic_pads.dense_cell`); then ``K_s0`` is nan and ``c`` None (no point support)
    pads: object = None
    pad_columns: np.ndarray | None = None
    cell0: tuple | None = None


def moving_frame(
    track, speed: float, n_samples: int, n_bays: int, recovery: str = "exact", distributed: bool = False
) -> MovingFrame:
    """The moving-frame receptance of a load at ``speed`` [m/s] on the infinite periodic ``track``.

    ``distributed=True``: the caller reads a distributed pad's ``pads``, ``pad_columns`` and ``cell0`` (the single
    wheel's steady state does); otherwise a track with ``track.pad.model: distributed`` is refused, since its
    ``K_s0`` and ``c`` (the point support) do not exist.
    """
    L = track.sleeper_spacing
    T = L / speed
    rail = rail_beam(track)
    N = n_bays * n_samples
    r = np.arange(N // 2 + 1)  # r = 0, the pairs +-r (conjugate) and the Nyquist frequency N/2
    weight = np.where(r[1:] < N // 2, 2.0, 1.0)
    omega = r * (2 * np.pi / T) / n_bays
    phi = -2 * np.pi * r / n_bays
    ker = BlochKernel(rail, L, n_samples, omega[1:], phi[1:])
    if track.pad.model == "distributed" and distributed:
        sup = support_on_grid(track, omega[1], len(r), recovery, pad=False)
        zone = pad_zone(L, n_samples, track.pad.width, track.pad.stiffness, track.pad.damping)
        bay = PadBay(ker, zone, rail, omega[1:], sup.seat_receptance[1:])
        time_phase = np.exp(1j * omega[1:, None] * (np.arange(n_samples) * T / n_samples)[None, :])
        cell0 = dense_cell(rail, zone, 0.0, complex(sup.seat_receptance[0]))
        H, X = moving_receptance_pads(ker, bay, time_phase, cell0, N, weight)
        return MovingFrame(T, rail, N, r, omega, sup, ker, complex(np.nan), H, None, bay, X, cell0)
    sup = support_on_grid(track, omega[1], len(r), recovery)
    K_s0 = complex(sup.stiffness[0])
    H, c = moving_receptance(rail, L, K_s0, sup.stiffness[1:], ker, n_samples, N, weight)
    return MovingFrame(T, rail, N, r, omega, sup, ker, K_s0, H, c)


def moving_receptance_pads(ker, bay, time_phase, cell0, N, weight):
    """:func:`moving_receptance` with distributed pads: the free chain's circulant, minus the pad zone's Woodbury
    correction U dK (I + G_JJ dK)^-1 V summed over r > 0, plus the phase-0 cell at r = 0.

    Returns H (n, n) [m/N] and the zone displacements per force sample X = (I + G_JJ dK)^-1 V (R, q, n).
    """
    n = ker.n
    H = _circulant((weight[:, None] * ker.Gw).sum(axis=0) / N).astype(complex)
    Ut, V = bay.columns(time_phase)
    X = np.linalg.solve(bay.M, V)
    Y = bay.dK @ X  # (R, q, n)
    R, q = Y.shape[:2]
    Ut *= (weight / N)[:, None, None]
    H -= Ut.reshape(R * q, n).T @ Y.reshape(R * q, n)
    H += cell0[0][:, 0, :] / N
    return H.real, X


def _solve_contact(model: Model, H, P, r=None):
    """Newton's method on the samples: delta = W0 + (P - H) f(delta) - r, mean f(delta) = F0 (harmonic balance).

    ``r`` is the rail dip at the samples (zero on a smooth rail): the approach is wheel - rail - dip.
    """
    w = model.wheel
    F0 = w.static_load
    n = len(H)
    D = P - H
    r = np.zeros(n) if r is None else np.asarray(r, float)
    if w.contact in ("rigid", "linear"):
        comp = 0.0 if w.contact == "rigid" else 1.0 / w.contact_stiffness
        # W0 + D F - r = comp F, mean F = F0 (bilateral contact: the force may be tensile, as in the time domain)
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = D - comp * np.eye(n)
        A[:n, n] = 1.0
        A[n, :n] = 1.0 / n
        x = np.linalg.solve(A, np.r_[r, F0])
        return x[:n], x[n], 1
    CH = w.hertz_constant
    d = np.full(n, (F0 / CH) ** (2.0 / 3.0))
    W0 = d[0] - (D @ (CH * d**1.5))[0] + r.mean()
    scale = d[0]
    for it in range(1, 101):
        dp = np.maximum(d, 0.0)
        f = CH * dp**1.5
        fp = 1.5 * CH * np.sqrt(dp)
        res = np.r_[d - W0 - D @ f + r, (f.mean() - F0) / CH ** (2.0 / 3.0) / F0 ** (1.0 / 3.0)]
        J = np.zeros((n + 1, n + 1))
        J[:n, :n] = np.eye(n) - D * fp[None, :]
        J[:n, n] = -1.0
        J[n, :n] = fp / n / CH ** (2.0 / 3.0) / F0 ** (1.0 / 3.0)
        step = np.linalg.solve(J, res)
        d, W0 = d - step[:n], W0 - step[n]
        if np.max(np.abs(step[:n])) <= 1e-12 * scale:
            break
    else:
        irr = model.irregularity
        cause = (
            f" under irregularity.amplitude = {irr.amplitude:g} m"
            if irr.kind != "none"
            else f" at wheel.speed = {w.speed:g} m/s"
        )
        raise ModelError(
            f"the periodic steady state's Hertz contact iteration did not converge in 100 Newton steps{cause}: the wheel "
            "leaves and strikes the rail too violently for the harmonic balance; lower the excitation, raise "
            "solver.periodic_samples, or use solver.method = modal (or direct), whose time stepping follows impacts"
        )
    return CH * np.maximum(d, 0.0) ** 1.5, W0, it


def _section_response(ker, Fhat, c, sup0_stiffness, H0, F, N, nodes):
    """(w, psi) at ``nodes`` of bay 0 and the pad force at x = 0, at every frequency r (r = 0 last)."""
    at = (0, *nodes)
    free = ker.free_nodes(at, Fhat / N)
    green = ker.free_nodes(at, np.ones(ker.n))
    pad = c * free[:, 0, 0]
    out = {k: free[:, i] - green[:, i] * pad[:, None] for i, k in enumerate(at) if k in nodes}
    u0 = np.einsum("kil,l->ki", H0, F) / N  # r = 0 (every bay alike, static)
    return out, pad, u0, sup0_stiffness * u0[0, 0]


def fixed_sections(mf: MovingFrame, F) -> dict:
    """The sleeper at x = 0 (``pad_force``, ``sigma_rail_seat``, ``sigma_sleeper_centre``: None for rigid
    sleepers) and the rail at x = L/2 (``sigma_rail``) under the load samples ``F`` (n_samples,) moving on
    ``mf``, over one ring revolution: index N/2 + d with the load d nodes past the section."""
    n, N, rail, ker = len(F), mf.N, mf.rail, mf.kernel
    L = ker.h * n
    s = n // 2
    sag = np.empty(len(mf.r), complex)
    if mf.pads is not None:  # distributed pads (moving_frame(..., distributed=True))
        pads, sag[1:], sag[0] = _section_response_pads(mf, np.fft.fft(F), F, s)
    else:
        H0 = direct_cell(rail, L, n, 0.0, mf.K_s0)
        u, pad, u0, pad0 = _section_response(ker, np.fft.fft(F), mf.c, mf.K_s0, H0, F, N, (s, s + 1))
        K0 = direct_cell_member(rail, L, n)
        sag[1:] = np.einsum("rj,rj->r", ker.K[:, 1, :], np.concatenate([u[s], u[s + 1]], axis=1))
        sag[0] = K0[1] @ np.r_[u0[s], u0[s + 1]]
        pads = np.r_[pad0, pad]  # the pad force the sleeper stresses are recovered from

    def history(spectrum, centre):
        hist = np.fft.irfft(spectrum, n=N) * N  # the -r half is the conjugate of the +r one
        return np.roll(hist, N // 2 - centre)

    sup = mf.support
    has = sup.sigma_rail_seat is not None
    return {
        "sigma_rail": history(sag / rail.foot_modulus, s),
        "pad_force": history(pads, 0),
        "sigma_rail_seat": history(sup.sigma_rail_seat * pads, 0) if has else None,
        "sigma_sleeper_centre": history(sup.sigma_sleeper_centre * pads, 0) if has else None,
    }


def _section_response_pads(mf: MovingFrame, Fhat, F, s):
    """Distributed pads: the pad force at the sleeper x = 0 and the rail's sagging moment at x = L/2 (start of
    member s = n/2) at every frequency r > 0 and at r = 0: (pads (r = 0 first), sag (r > 0), sag at r = 0)."""
    bay, ker, N = mf.pads, mf.kernel, mf.N
    uJ = mf.pad_columns @ F / N  # (R, q): the zone's displacements
    pad = np.einsum("rq,rq->r", bay.seat, uJ)
    j = bay.midspan_moment_member()
    if j is not None:  # member n/2 lies on the next sleeper's pad: its moment through that pad (phase e^{i phi})
        sag = np.exp(1j * bay.phi) * bay.member_moment(j, uJ, pad, mf.support.seat_receptance[1:])
    else:
        dKu = np.einsum("rij,rj->ri", bay.dK, uJ)
        free = ker.free_nodes((s, s + 1), Fhat / N)
        u = np.concatenate([free[:, 0] + bay.rail_at(s, dKu), free[:, 1] + bay.rail_at(s + 1, dKu)], axis=1)
        sag = np.einsum("rj,rj->r", ker.K[:, 1, :], u)
    _u, pad0, moment0 = mf.cell0
    return np.r_[pad0 @ F / N, pad], sag, moment0 @ F / N


def steady_state(model: Model | dict, n_samples: int | None = None, n_bays: int | None = None, recovery: str = "exact"):
    """The periodic steady state of the model's wheel on the infinite periodic version of its track.

    Parameters
    ----------
    model : Model or mapping
        Only the track's bay (rail, pad, sleeper, ballast), the wheel and its contact law are used:
        the track is infinite (n_bays, the rail end conditions and the end sleeper do not enter).
    n_samples : int, optional
        Samples per period (exact rail members per bay), even; default ``solver.periodic_samples``.
    n_bays : int, optional
        Bloch phases over the Brillouin zone (the length of the equivalent ring of bays), used as given;
        default ``solver.periodic_bays``, doubled (at most ``MAX_RING_DOUBLINGS`` times) until the ring
        residue is within ``MAX_RING_RESIDUE``.
    recovery : {"exact", "static"}
        Sleeper moments from the exact members' dynamic end forces (default) or from their static
        stiffness, without the members' inertia loads (as the FE stress operators; a diagnosis only).

    Returns
    -------
    PeriodicSteadyState
    """
    t0 = _time.perf_counter()
    model = parse_model(model)
    refuse_unsupported(model)
    return on_grown_ring(model, n_samples, n_bays, lambda n, bays: _steady_state(model, n, bays, recovery, t0), t0)


def on_grown_ring(model: Model, n_samples, n_bays, solve, t0: float):
    """``solve(n_samples, n_bays)`` on the key's ring (``solver.periodic_bays``), doubled up to
    ``MAX_RING_DOUBLINGS`` times while the ring residue exceeds ``MAX_RING_RESIDUE`` and a longer ring fits in
    memory; a given ``n_bays`` is used as given. Then the guards' warnings, and the total ``solver_time``."""
    n_samples = model.solver.periodic_samples if n_samples is None else int(n_samples)
    if n_samples < 8 or n_samples % 2:
        raise ModelError(f"solver.periodic_samples must be an even number >= 8, got {n_samples}")
    adapt = n_bays is None
    n_bays = requested = model.solver.periodic_bays if adapt else int(n_bays)
    for doubling in range(MAX_RING_DOUBLINGS + 1):
        steady = solve(n_samples, n_bays)
        if not adapt or steady.info["periodic_ring_residue"] <= MAX_RING_RESIDUE or doubling == MAX_RING_DOUBLINGS:
            break
        if not periodic_ring_fits(model, 2 * n_bays):  # a longer ring would not fit in memory: warn instead
            break
        n_bays *= 2  # the waves along the track reach the ring's far end: a longer ring (finer Brillouin sampling)
    steady.info["periodic_bays_requested"] = requested
    _warn(steady.info, n_samples)
    steady.info["solver_time"] = _time.perf_counter() - t0
    return steady


def _steady_state(model: Model, n_samples: int, n_bays: int, recovery: str, t0: float) -> PeriodicSteadyState:
    """:func:`steady_state` with ``n_bays`` Bloch phases; the guards' figures in ``info``, not yet warned."""
    track, w = model.track, model.wheel
    L, v = track.sleeper_spacing, w.speed
    mf = moving_frame(track, v, n_samples, n_bays, recovery, distributed=True)
    T, rail, N = mf.period, mf.rail, mf.N
    sup, ker, H = mf.support, mf.kernel, mf.H
    Om = 2 * np.pi / T
    t1 = _time.perf_counter()
    m = np.fft.fftfreq(n_samples, 1.0 / n_samples)
    with np.errstate(divide="ignore"):
        wheel_eig = np.where(m != 0, 1.0 / (w.mass * (m * Om) ** 2), 0.0)
    P = _circulant(wheel_eig)
    F, W0, iterations = _solve_contact(model, H, P, rail_dip(model, n_samples))
    t2 = _time.perf_counter()
    x_wheel = W0 + P @ F
    w_rail = H @ F
    sections = fixed_sections(mf, F)  # the sleeper at x = 0 and the rail at x = L/2, over one ring revolution
    sigma_rail, pad_force = sections["sigma_rail"], sections["pad_force"]
    sA, sB = sections["sigma_rail_seat"], sections["sigma_sleeper_centre"]
    dt = T / n_samples
    passage_time = (np.arange(N) - N // 2) * dt
    t3 = _time.perf_counter()
    static = _cached_static(model, rail, n_samples, n_bays)
    info = {
        "solver": "periodic steady state (Floquet-Bloch, exact members, harmonic balance)",
        "periodic_steady_state": True,
        "periodic_samples": n_samples,
        "periodic_bays": n_bays,
        "periodic_frequencies": N,
        "periodic_band_frequency": n_samples / (2 * T),  # Hz: the fixed-frame band the samples resolve
        "periodic_sleeper_interpolation_error": sup.interpolation_error,  # 0: the sleeper exact at every frequency
        "period": T,
        "time_step": dt,
        "contact_iterations": iterations,
        "kernel_time": t1 - t0,
        "contact_time": t2 - t1,
        "sections_time": t3 - t2,
        "static_time": _time.perf_counter() - t3,
    }
    info.update(_guards(F, w.static_load, [sigma_rail, pad_force, sA, sB], ker, H))
    return PeriodicSteadyState(
        speed=v,
        spacing=L,
        period=T,
        time=np.arange(n_samples) * dt,
        contact_force=F,
        wheel_displacement=x_wheel,
        rail_displacement=w_rail,
        passage_time=passage_time,
        sigma_rail_seat=sA,
        sigma_sleeper_centre=sB,
        sigma_rail=sigma_rail,
        pad_force=pad_force,
        static=static,
        info=info,
    )


def direct_cell_member(rail, spacing, n_samples):
    """Static stiffness of one rail member of the bay's chain."""
    from railtrack.track.exact_members import member_stiffness

    h = spacing / n_samples
    return member_stiffness(0j, h, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, rail.k_f, rail.c_f)


_STATIC_CACHE: dict = {}


def _cached_static(model: Model, rail, n_samples: int, n_bays: int) -> dict:
    """:func:`static_references`, once per track and wheel load (a speed sweep changes neither)."""
    m = model.to_dict()
    w = m["wheel"]
    key = repr(
        (m["track"], w["static_load"], w["contact"], w["hertz_constant"], w["contact_stiffness"], n_samples, n_bays)
    )
    if key not in _STATIC_CACHE:
        if len(_STATIC_CACHE) >= 8:
            _STATIC_CACHE.pop(next(iter(_STATIC_CACHE)))
        _STATIC_CACHE[key] = static_references(model, rail, n_samples, n_bays)
    return {k: v.copy() for k, v in _STATIC_CACHE[key].items()}


def static_references(model: Model, rail, n_samples: int, n_bays: int) -> dict:
    """Static responses under F_0 standing at each sample position (the normalisers of the histories).

    ``wheel_displacement`` (n_samples,): rail deflection under F_0 at x_k plus the contact deformation;
    ``sigma_*`` (n_bays n_samples,): the influence lines of the fixed sections times F_0, against the
    wheel position relative to the section (centred as ``passage_time``). From the Bloch kernel at
    omega = 0, summed over the ``n_bays`` phases (phase 0 by the dense cell).
    """
    track, w = model.track, model.wheel
    L, F0 = track.sleeper_spacing, w.static_load
    n = n_samples
    phi = 2 * np.pi * np.arange(1, n_bays) / n_bays
    ker = BlochKernel(rail, L, n, np.zeros(len(phi)), phi)
    if track.pad.model == "distributed":
        sup0 = support(track, np.zeros(1), pad=False)
        diag, sag, padJ = _static_phases_pads(track, rail, ker, complex(sup0.seat_receptance[0]))
    else:
        sup0 = support(track, np.zeros(1))
        diag, sag, padJ = _static_phases_point(rail, L, n, ker, complex(sup0.stiffness[0]))
    contact = (F0 / w.hertz_constant) ** (2.0 / 3.0) if w.contact == "hertz" else 0.0
    if w.contact == "linear":
        contact = F0 / w.contact_stiffness
    # wheel: the deflection under the load, averaged over the phases (phase 0 from the dense cell)
    out = {"wheel_displacement": diag.mean(axis=0).real * F0 + contact}
    # influence lines: the section in bay 0, the load at node l of bay -b: (1/J) sum_j e^{i phi_j b} H_j
    bays = np.arange(n_bays)
    phase = np.exp(1j * np.r_[0.0, phi][:, None] * bays[None, :])  # (J+1, b)
    s = n // 2

    def line(full, centre):  # full (J+1, l): phase 0 first
        vals = np.einsum("jb,jl->bl", phase, full).real / n_bays  # load at node l of bay -b
        pos = (-bays[:, None] * n + np.arange(n)[None, :]).ravel()  # load position in samples
        order = (pos - centre) % (n_bays * n)
        lin = np.empty(n_bays * n)
        lin[order] = vals.ravel()
        return np.roll(lin, n_bays * n // 2) * F0

    out["sigma_rail"] = line(sag / rail.foot_modulus, s)
    out["pad_force"] = line(padJ, 0)
    if sup0.sigma_rail_seat is not None:
        out["sigma_rail_seat"] = line(padJ * sup0.sigma_rail_seat[0], 0)
        out["sigma_sleeper_centre"] = line(padJ * sup0.sigma_sleeper_centre[0], 0)
    return out


def _static_phases_point(rail, L, n, ker, K_s0):
    """Point pads at omega = 0, phase 0 (dense cell) and the phases of ``ker``: the deflection under the load
    (J+1, k), the sagging moment at x = L/2 and the pad force per unit force at node l (J+1, l)."""
    H0 = direct_cell(rail, L, n, 0.0, K_s0)
    g00 = ker.Gw.mean(axis=1)
    cJ = K_s0 / (1.0 + K_s0 * g00)
    # the free rail depends on k - l only: g(d), d = 0..n-1, and g(d - n) = e^{-i phi} g(d)
    g = ker.green()  # (J, d, 2)
    d = np.arange(n)[:, None] - np.arange(n)[None, :]  # k - l
    wrap = np.where(d < 0, np.exp(-1j * ker.phi)[:, None, None], 1.0)  # (J, k, l)
    Gf = g[:, d % n, :] * wrap[..., None]  # (J, k, l, 2): (w, psi) at node k per unit force at node l
    pad = cJ[:, None] * Gf[:, 0, :, 0]  # pad force at x = 0 per unit force at node l

    def total(k):  # (w, psi) at node k per unit force at node l: (J, l, 2)
        return Gf[:, k] - g[:, k][:, None, :] * pad[:, :, None]

    diag = np.empty((len(ker.phi) + 1, n), complex)
    diag[0] = H0[np.arange(n), 0, np.arange(n)]
    diag[1:] = Gf[:, np.arange(n), np.arange(n), 0] - g[:, :, 0] * pad
    s = n // 2
    K0 = direct_cell_member(rail, L, n)
    us, us1 = total(s), total(s + 1)
    sag = np.einsum("i,jli->jl", K0[1, :2], us) + np.einsum("i,jli->jl", K0[1, 2:], us1)
    sag0 = K0[1] @ np.concatenate([H0[s], H0[s + 1]], axis=0)
    pad0 = K_s0 * H0[0, 0, :]
    return diag, np.vstack([sag0[None, :], sag]), np.vstack([pad0[None, :], pad])


def _static_phases_pads(track, rail, ker, alpha0):
    """:func:`_static_phases_point` with distributed pads (Woodbury on the pad zone, phase 0 by the dense cell)."""
    L, n = track.sleeper_spacing, ker.n
    zone = pad_zone(L, n, track.pad.width, track.pad.stiffness, track.pad.damping)
    J = len(ker.phi)
    alpha = np.full(J, alpha0)
    bay = PadBay(ker, zone, rail, np.zeros(J), alpha)
    Ut, V = bay.columns()
    X = np.linalg.solve(bay.M, V)  # (J, q, l): zone displacements per unit force at node l
    Y = bay.dK @ X
    k = np.arange(n)
    H = bay.green(k, k, 0, 0) - np.swapaxes(Ut, 1, 2) @ Y  # (J, k, l): w at k per unit force at l
    pad = np.einsum("jq,jql->jl", bay.seat, X)
    s = n // 2
    j = bay.midspan_moment_member()
    if j is not None:
        sag = np.exp(1j * bay.phi)[:, None] * bay.member_moment(j, X, pad, alpha)
    else:

        def at(node):  # (w, psi) at node per unit force at l: (J, 2, l)
            return bay.green([node], k, slice(None), 0)[:, 0].transpose(0, 2, 1) + bay.rail_at(node, Y)

        sag = np.einsum("ji,jil->jl", ker.K[:, 1, :2], at(s)) + np.einsum("ji,jil->jl", ker.K[:, 1, 2:], at(s + 1))
    u0, pad0, moment0 = dense_cell(rail, zone, 0.0, alpha0)
    diag = np.vstack([u0[k, 0, k][None, :], H[:, k, k]])
    return diag, np.vstack([moment0[None, :], sag]), np.vstack([pad0[None, :], pad])


def _guards(F, F0, histories, ker, H):
    """Figures of the discretisation (:func:`_warn` warns when they exceed their limits)."""
    out = {}
    spec = np.abs(np.fft.rfft(F)) / len(F)
    q = max(1, len(spec) * 3 // 4)
    out["periodic_spectral_tail"] = float(spec[q:].max() / F0)
    ends = []
    for h in histories:
        if h is None:
            continue
        edge = max(abs(h[: len(h) // 16]).max(), abs(h[-len(h) // 16 :]).max())
        ends.append(edge / abs(h).max())
    out["periodic_ring_residue"] = float(max(ends))
    out["periodic_cancellation"] = float(np.finfo(float).eps * ker.largest.max() / np.abs(np.diag(H)).min())
    return out


def _warn(info: dict, n_samples: int):
    """The warnings of the guards' figures over their limits (after the Bloch phases were adapted)."""
    if info["periodic_spectral_tail"] > MAX_SPECTRAL_TAIL:
        warnings.warn(
            f"periodic steady state: the upper quarter of the contact force's harmonics reaches "
            f"{info['periodic_spectral_tail']:.2g} F0 (more than {MAX_SPECTRAL_TAIL:g}): the {n_samples} samples per "
            "period do not resolve the force; raise solver.periodic_samples",
            RailtrackAccuracyWarning,
            stacklevel=3,
        )
    if info["periodic_ring_residue"] > MAX_RING_RESIDUE:
        warnings.warn(
            f"periodic steady state: the passage histories keep {info['periodic_ring_residue']:.2g} of their maximum "
            f"{info['periodic_bays'] // 2} bays away (more than {MAX_RING_RESIDUE:g}) with {info['periodic_bays']} "
            "Bloch phases: the waves along the track decay too slowly for the Brillouin-zone sampling; raise "
            "solver.periodic_bays",
            RailtrackAccuracyWarning,
            stacklevel=3,
        )
    if info["periodic_cancellation"] > MAX_CANCELLATION:
        warnings.warn(
            f"periodic steady state: a frequency lies within {info['periodic_cancellation']:.2g} (relative) of a "
            "free-rail wave, the support correction cancels that many digits",
            RailtrackAccuracyWarning,
            stacklevel=3,
        )
