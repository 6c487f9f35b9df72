"""The periodic steady state (solver.method: periodic) against independent references.

- v -> 0: the static solution of a long finite exact track (railtrack.dynamics.exact, sparse
  global assembly with its own ends) under the wheel: deflection and sigma_A/B/C (asked: 0.1 %;
  measured <= 2.5e-6, the finite track's ends; held to 2e-5);
- the Brillouin-zone receptance of the periodic kernel against the exact receptance of a long
  finite track, over a sleeper and at midspan;
- a harmonic load moving at v -> 0 through the moving-frame receptance (the code path of the wheel)
  against the point receptance of a long finite track, over a sleeper and at midspan;
- the moving-frame receptance on a uniform beam on a viscoelastic foundation against the closed
  form of a moving constant load (residues), below, near and above the critical speed.
"""

import numpy as np
import pytest

from railtrack.dynamics.periodic import moving_frame, moving_receptance, steady_state
from railtrack.dynamics.periodic_track import BlochKernel, RailBeam, point_receptance, rail_beam, support
from railtrack.errors import ModelError
from railtrack.model.typed import parse_model
from railtrack.track.exact import ExactTrack
from railtrack.track.exact_members import member_stiffness

N_FINITE = 60  # bays of the finite reference track; the load stands at its middle


def finite_static(model, x):
    """Static deflection at x and sigma_C / sigma_A / sigma_B of the section under x on a long exact track."""
    t = model.track
    m = parse_model(
        {
            "track": {**model.to_dict()["track"], "n_bays": N_FINITE},
            "wheel": {"entry_bay": 0.0, "exit_bay": float(N_FINITE)},
            "evaluation": {"first_sleeper": 1, "last_sleeper": N_FINITE},
        }
    )
    ex = ExactTrack(m, rail_points=[x])
    f = np.zeros(ex.n_dof, complex)
    f[ex.rail_dof(x)] = 1.0
    u = ex.solve(0.0, f).real
    rail = rail_beam(t)
    i = ex._node_at(x)
    h = ex.rail_x[i + 1] - ex.rail_x[i]
    K = member_stiffness(0.0, h, rail.EI, rail.kGA, rail.rhoA, rail.rhoI).real
    dofs = ex.free_index[[2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3]]
    sigma_C = K[1] @ np.where(dofs >= 0, u[dofs], 0.0) / rail.foot_modulus
    # the sleeper under x (x = j S): its exact members' end moments
    j = int(round(x / t.sleeper_spacing)) - 1
    n_sn, nr = len(ex.sleeper_y), len(ex.rail_x)
    base = 2 * nr + j * 2 * n_sn
    from railtrack.dynamics.periodic_track import SleeperModel

    sl = SleeperModel(t)

    def moment(e, row):
        d = ex.free_index[base + np.arange(2 * e, 2 * e + 4)]
        return (sl._member(e, 0.0).real[row] @ np.where(d >= 0, u[np.maximum(d, 0)], 0.0)).real

    s = sl.seat
    sigma_A = 0.5 * (-moment(s - 1, 3) + moment(s, 1)) / sl.props[s][7].section_modulus_bottom
    sigma_B = -moment(0, 1) / sl.props[0][7].section_modulus_top
    return u[ex.rail_dof(x)], sigma_C, sigma_A, sigma_B


@pytest.mark.verifies(
    section="periodic",
    claim="v → 0: the deflection under the wheel over a sleeper and at midspan, σA, σB, σC of the sections under it and the static influence lines equal the static solution of a 60-bay exact track (its own sparse assembly and ends), Timoshenko and Euler rail",
    reference="second solver (exact dynamic stiffness, finite track)",
    tolerance="2e-5 (≤ 2.5e-6 measured; asked 0.1 %)",
)
@pytest.mark.parametrize("theory", ["timoshenko", "euler-bernoulli"])
def test_slow_wheel_is_the_static_solution_of_a_long_track(theory):
    model = parse_model({"track": {"rail": {"theory": theory}}, "wheel": {"speed": 0.05}})
    F0, S = model.wheel.static_load, model.track.sleeper_spacing
    res = steady_state(model)
    n = len(res.time)
    contact = (F0 / model.wheel.hertz_constant) ** (2 / 3)
    mid = N_FINITE // 2
    w_sl, _, sA, sB = finite_static(model, mid * S)
    w_mid, sC, _, _ = finite_static(model, (mid + 0.5) * S)
    # the wheel over a sleeper (sample 0) and at midspan (sample n/2): deflection under the wheel
    assert res.wheel_displacement[0] - contact == pytest.approx(F0 * w_sl, rel=2e-5)
    assert res.wheel_displacement[n // 2] - contact == pytest.approx(F0 * w_mid, rel=2e-5)
    assert res.rail_displacement[0] == pytest.approx(F0 * w_sl, rel=2e-5)
    # the fixed sections' passage histories at the instant the wheel stands over them
    c = len(res.passage_time) // 2
    assert res.sigma_rail[c] == pytest.approx(F0 * sC, rel=2e-5)
    assert res.sigma_rail_seat[c] == pytest.approx(F0 * sA, rel=2e-5)
    assert res.sigma_sleeper_centre[c] == pytest.approx(F0 * sB, rel=2e-5)
    # and the static influence lines the result is normalised by
    assert res.static["sigma_rail"][c] == pytest.approx(F0 * sC, rel=2e-5)
    assert res.static["sigma_rail_seat"][c] == pytest.approx(F0 * sA, rel=2e-5)
    assert res.contact_force == pytest.approx(np.full(n, F0), rel=1e-5)


@pytest.mark.verifies(
    section="periodic",
    claim="the Bloch kernel summed over the Brillouin zone is the point receptance of the infinite periodic track: against a 120-bay exact track over a sleeper and at midspan, 30–1200 Hz",
    reference="second solver",
    tolerance="1e-6 (≤ 7e-8 measured)",
)
def test_brillouin_receptance_is_the_long_track_receptance(long_track):
    """Bloch kernel integrated over the Brillouin zone against the exact receptance of a long finite track."""
    t = parse_model({}).track
    S = t.sleeper_spacing
    f = np.array([30.0, 100.0, 250.0, 500.0, 800.0, 1200.0])
    w = 2 * np.pi * f
    ex, j = long_track
    sup = support(t, w).stiffness
    for node, x in ((0, j * S), (32, (j + 0.5) * S)):
        H_per = point_receptance(rail_beam(t), S, sup, w, node, n_samples=64, n_phases=512)
        H_fin = ex.receptance(w, x)
        err = np.abs(H_per - H_fin) / np.abs(H_fin)
        assert err.max() < 1e-6, (node, err)  # measured <= 7e-8


@pytest.fixture(scope="module")
def long_track():
    n_long = 120
    long = parse_model(
        {
            "track": {"n_bays": n_long},
            "wheel": {"entry_bay": 0.0, "exit_bay": float(n_long)},
            "evaluation": {"first_sleeper": 1, "last_sleeper": n_long},
        }
    )
    return ExactTrack(long), n_long // 2


@pytest.mark.verifies(
    section="periodic",
    claim="a harmonic load moving at v → 0 through the moving-frame receptance (the wheel's operator) is the point receptance of a 120-bay exact track, over a sleeper and at midspan, 100/400/1000 Hz",
    reference="second solver (exact dynamic stiffness, finite track)",
    tolerance="5e-3 sleeper / 5e-4 midspan at v = f S / 32 (≤ 3.5e-3 / 3.6e-4 measured), and at least halved at a quarter of the speed (it shrinks as v / v²)",
)
@pytest.mark.parametrize("f", [100.0, 400.0, 1000.0])
def test_slow_harmonic_load_is_the_point_receptance_of_a_long_track(f, long_track):
    """A load F e^{i 2 pi f t} moving at v: as v -> 0 the deflection under it at x = v t is the point receptance
    at x, over a sleeper (sample 0) and at midspan (sample n/2). The load is harmonic m of the sleeper-passing
    period (v = f S / m), so it is exact on the samples; the moving-frame receptance is the one the wheel's
    harmonic balance uses. The difference is the motion of the load: it shrinks as v at the sleeper (the
    Timoshenko rail's receptance has a kink in x there) and as v^2 at midspan (measured at m = 32, 128 samples:
    100 Hz 1.8e-5 / 2.0e-5, 400 Hz 3.5e-3 / 3.6e-4, 1000 Hz 3.1e-3 / 5.9e-5)."""
    ex, j = long_track
    t = parse_model({}).track
    S, n = t.sleeper_spacing, 128
    ref = np.array([ex.receptance(np.array([2 * np.pi * f]), x)[0] for x in (j * S, (j + 0.5) * S)])
    err = {}
    for m in (8, 32):
        H = moving_frame(t, f * S / m, n, 64).H
        load = np.exp(2j * np.pi * m * np.arange(n) / n)
        w = (H @ load / load)[[0, n // 2]]
        err[m] = np.abs(w - ref) / np.abs(ref)
    assert np.all(err[32] < [5e-3, 5e-4]), err  # sleeper, midspan at v = f S / 32
    assert np.all(err[32] < 0.5 * err[8]), err  # and the v -> 0 limit: a quarter of the speed, under half the error


def beam_on_foundation(EI, rhoA, k_f, c_f, v):
    """Deflection under a unit constant load moving at v on an infinite Euler beam on a viscoelastic
    foundation: (1/2pi) int dk / (EI k^4 - rhoA v^2 k^2 - i c_f v k + k_f), by residues (upper half plane)."""
    roots = np.roots([EI, 0.0, -rhoA * v * v, -1j * c_f * v, k_f])
    up = roots[roots.imag > 0]
    dD = 4 * EI * up**3 - 2 * rhoA * v * v * up - 1j * c_f * v
    return (1j * np.sum(1.0 / dD)).real


@pytest.mark.verifies(
    section="periodic",
    claim="the moving-frame receptance on a uniform Euler beam on a viscoelastic foundation under a moving constant load, 0.05–1.3 × the critical speed, 10 % foundation damping",
    reference="analytical (residues of the moving-frame equation)",
    tolerance="1e-5 (≤ 4e-7 measured)",
)
@pytest.mark.parametrize("ratio", [0.05, 0.5, 0.9, 1.0, 1.3])
def test_moving_load_on_uniform_foundation_closed_form(ratio):
    EI, rhoA, k_f = 6.4e6, 60.0, 6.0e7
    v_cr = (4 * k_f * EI / rhoA**2) ** 0.25
    c_f = 0.1 * 2 * np.sqrt(k_f * rhoA)  # 10 % of critical damping of the foundation
    rail = RailBeam(EI=EI, kGA=np.inf, rhoA=rhoA, rhoI=0.0, k_f=k_f, c_f=c_f)
    L, n, nb = 0.6, 16, 256
    v = ratio * v_cr
    T = L / v
    N = n * nb
    r = np.fft.fftfreq(N, 1.0 / N)[1:]
    ker = BlochKernel(rail, L, n, r * 2 * np.pi / T / nb, -2 * np.pi * r / nb)
    H, _ = moving_receptance(rail, L, 0.0, np.zeros(len(r)), ker, n, N)
    w = H.sum(axis=1)  # constant unit load
    ref = beam_on_foundation(EI, rhoA, k_f, c_f, v)
    assert np.ptp(w) < 1e-9 * abs(ref)  # uniform track: the same under the load at every sample
    assert w.mean() == pytest.approx(ref, rel=1e-5)  # measured <= 4e-7


@pytest.mark.verifies(
    section="periodic",
    claim="a random irregularity, a corrugation whose wavelength does not divide L or that does not cover the path, and a wheel flat are refused naming the key",
    reference="identity",
    tolerance="error",
)
@pytest.mark.parametrize(
    "values, key",
    [
        ({"irregularity": {"kind": "random"}}, "irregularity.kind"),
        ({"irregularity": {"kind": "sinusoidal", "wavelength": 0.3}}, "irregularity.wavelength"),
        ({"irregularity": {"kind": "sinusoidal", "wavelength": 0.25, "n_wavelengths": 40}}, "irregularity.start"),
        ({"wheel": {"flat_length": 0.05}}, "wheel.flat_length"),
    ],
)
def test_refuses_what_is_not_periodic(values, key):
    # the periodic solver's own refusal (the model itself is valid), naming the key
    with pytest.raises(ModelError, match=r"solver\.method = periodic .*" + key.replace(".", r"\.")):
        steady_state(parse_model(values))


@pytest.mark.verifies(
    section="periodic",
    claim="the half sleeper interpolated in frequency (slow wheels) against its exact response at every frequency; exact where the check fails",
    reference="second evaluation (exact)",
    tolerance="2e-5 of the largest magnitude (checked at 1e-5)",
)
@pytest.mark.parametrize("d_hz,tolerance", [(0.1, None), (0.5, None), (1.45, None), (4.0, None), (1.45, 1e-9)])
def test_interpolated_sleeper_is_the_exact_sleeper(d_hz, tolerance, monkeypatch):
    """The sleeper on a fine frequency grid (a slow wheel; 1.45 Hz is the study's 100 km/h) is interpolated from
    a coarse one; within its stated tolerance of the exact response at every frequency, or on a finer grid down
    to the exact sleeper (error 0) when the check fails (forced by a tolerance of 1e-9)."""
    import railtrack.dynamics.periodic_track as pt

    if tolerance is not None:
        monkeypatch.setattr(pt, "SLEEPER_INTERPOLATION_TOLERANCE", tolerance)
    SLEEPER_INTERPOLATION_TOLERANCE = pt.SLEEPER_INTERPOLATION_TOLERANCE
    t = parse_model({}).track
    n = 1025
    d_omega = 2 * np.pi * d_hz
    grid = pt.support_on_grid(t, d_omega, n)
    exact = support(t, np.arange(n) * d_omega)
    assert grid.interpolation_error <= SLEEPER_INTERPOLATION_TOLERANCE
    if tolerance is None:  # 4 Hz: no room for a coarser grid within SLEEPER_GRID_HZ, exact
        assert (grid.interpolation_error > 0) == (2 * d_hz <= pt.SLEEPER_GRID_HZ)
    for a, b in (
        (grid.sigma_rail_seat, exact.sigma_rail_seat),
        (grid.sigma_sleeper_centre, exact.sigma_sleeper_centre),
    ):
        assert np.abs(a - b).max() <= 2 * SLEEPER_INTERPOLATION_TOLERANCE * np.abs(b).max()
    assert (
        np.abs(grid.stiffness - exact.stiffness).max()
        <= 2 * SLEEPER_INTERPOLATION_TOLERANCE * np.abs(exact.stiffness).max()
    )


@pytest.mark.verifies(
    section="periodic",
    claim="the pad force carries the wheel load: its mean over a passage (dynamic) and its sum over the sleepers "
    "(static influence line) are the static wheel load, beam and rigid sleeper, point and distributed pads",
    reference="identity (vertical equilibrium over a period)",
    tolerance="1e-9 (≤ 7e-13 measured; distributed ≤ 3.1e-12)",
)
@pytest.mark.parametrize("pad", ["point", "distributed"])
@pytest.mark.parametrize("sleeper", ["beam", "rigid"])
def test_pad_force_carries_the_wheel_load(sleeper, pad):
    model = parse_model(
        {"track": {"sleeper": {"model": sleeper}, "pad": {"model": pad}}, "solver": {"method": "periodic"}}
    )
    st = steady_state(model)
    F0, n = model.wheel.static_load, len(st.time)
    # the rail's and the wheel's inertia average out over a period: the pads pass F0 on per bay passed
    assert st.pad_force.sum() / n == pytest.approx(F0, rel=1e-9)
    # F0 standing anywhere: the pad forces of all sleepers add up to F0
    assert np.allclose(st.static["pad_force"].reshape(-1, n).sum(axis=0), F0, rtol=1e-9, atol=0)
    assert st.pad_force.max() > F0 / 4  # the sleeper under the wheel takes a share, not nothing


@pytest.mark.verifies(
    section="periodic",
    claim="the harmonic balance's loss-of-contact branch (Hertz, f = 0 where the wheel leaves the rail) against a "
    "time integration of the same wheel on a parametric track that makes it leave the rail for half of every period",
    reference="independent time integration (scipy DOP853, rtol 1e-10, 20 periods to its periodic state)",
    tolerance="largest force 5e-4, every force sample 5e-3 F0 (9e-5, 2.2e-3 measured at 256 samples; 7e-5 F0 at 1024)",
)
def test_loss_of_contact_branch_against_time_integration():
    """No smooth track in the model's ranges makes the wheel leave the rail (docs/periodic.md: largest swing -39 %
    of F0), so the separation branch of _solve_contact is checked on a track that does: a massless Kelvin support
    c w' + k0 (1 + 0.6 cos(Omega t)) w = F under the wheel (M x'' = F0 - F, F = C_H max(x - w, 0)^1.5) at 65 Hz,
    near its wheel-on-support resonance. Its moving-frame receptance is (c D + diag k)^-1 on the samples (D the
    spectral derivative), which _solve_contact takes in place of the track's."""
    from scipy.integrate import solve_ivp

    from railtrack.dynamics.periodic import _circulant, _solve_contact

    n, eps, M, F0, k0, c = 256, 0.6, 500.0, 5e4, 1e8, 5e4
    model = parse_model({"wheel": {"mass": M, "static_load": F0, "contact": "hertz"}})
    CH = model.wheel.hertz_constant
    T = 1 / 65.0
    Om = 2 * np.pi / T
    t = np.arange(n) * T / n
    m = np.fft.fftfreq(n, 1.0 / n)
    eig = 1j * m * Om
    eig[n // 2] = 0.0  # the Nyquist harmonic has no derivative that is real on the samples
    D = np.real(np.fft.ifft(eig[:, None] * np.fft.fft(np.eye(n), axis=0), axis=0))
    H = np.linalg.inv(c * D + np.diag(k0 * (1 + eps * np.cos(Om * t))))
    with np.errstate(divide="ignore"):
        P = _circulant(np.where(m != 0, 1.0 / (M * (m * Om) ** 2), 0.0))
    F, W0, _ = _solve_contact(model, H, P)

    def rhs(tt, y):
        x, v, w = y
        f = CH * max(x - w, 0.0) ** 1.5
        return [v, (F0 - f) / M, (f - k0 * (1 + eps * np.cos(Om * tt)) * w) / c]

    # started from the harmonic balance's state at t = 0 (the time domain's own periodic state attracts it: a start
    # from rest needs 150 periods to settle to 1e-8, this one 20 to 2e-7 of F0)
    x_hb = W0 + P @ F
    periods = 20
    y0 = [x_hb[0], (D @ x_hb)[0], (H @ F)[0]]
    sol = solve_ivp(rhs, [0, periods * T], y0, method="DOP853", rtol=1e-10, atol=1e-14, dense_output=True)
    x, _, w = sol.sol((periods - 1) * T + t)
    F_td = CH * np.maximum(x - w, 0.0) ** 1.5
    x1, _, w1 = sol.sol((periods - 2) * T + t)
    assert np.abs(CH * np.maximum(x1 - w1, 0.0) ** 1.5 - F_td).max() < 1e-4 * F0  # the time domain is periodic
    assert n // 4 < np.count_nonzero(F_td == 0) < 3 * n // 4  # the wheel is off the rail for a good part of T
    assert abs(np.count_nonzero(F <= 0) - np.count_nonzero(F_td == 0)) <= 1
    assert abs(F.max() / F_td.max() - 1) < 5e-4
    assert np.abs(F - F_td).max() < 5e-3 * F0
