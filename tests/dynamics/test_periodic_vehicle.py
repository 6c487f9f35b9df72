"""Several wheels in the periodic steady state (solver.method: periodic with vehicle.wheels, vehicle.bogie).

- two wheels far apart: each is the single wheel's steady state (superposition limit);
- v -> 0: the static solution of a long finite exact track under both wheels (independent assembly, the
  rear wheel between the nodes of the periodic bay);
- against the modal time domain, two wheels 2.1 m apart, without and with the bogie frame;
- the running gear's receptance against the hand formula, refusals naming the key.
"""

import numpy as np
import pytest
from test_periodic_solver import COMPARED, centre_point  # the centre-point model, the compared maxima

from railtrack.dynamics.periodic import steady_state
from railtrack.dynamics.periodic_vehicle import gear_receptance, vehicle_steady_state
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.dynamics.vehicle import running_gear_matrices
from railtrack.errors import ModelError
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.track.exact import ExactTrack
from railtrack.track.exact_members import member_stiffness


def two_wheels(offset, n_bays=36, ramp=12.0, bogie=False, **values):
    """The centre-point track under a leading wheel and one ``offset`` m behind it (loads 99 and 90 kN for the
    far-apart case, the wheel section's otherwise): the time-domain path fits, its ramp ends before the zone."""
    S = 0.5
    entry = 1.0 + np.ceil(offset / S)
    first = int(entry + ramp + 2)
    m = centre_point(**values)
    m["track"]["n_bays"] = n_bays
    m["solver"]["ramp_length"] = ramp
    m["wheel"].update(entry_bay=float(entry), exit_bay=float(n_bays - 3))
    m["evaluation"] = {"first_sleeper": first, "last_sleeper": first + 5}
    m["vehicle"] = {"wheels": [{"offset": 0.0}, {"offset": offset}], "bogie": {"enabled": bogie}}
    return m


def periodic(m, **solver):
    return {**m, "solver": {"method": "periodic", **solver}}


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels: two wheels 30.25 bays apart (99 and 90 kN) are each the single wheel's steady state: contact "
    "force, wheel and rail displacement at every sample, and the zone maxima of the run are the larger single wheel's",
    reference="superposition limit (the single-wheel periodic steady state)",
    tolerance="forces 1e-4 F0, displacements 1e-5 of the static deflection (measured 4.0e-5, 3.4e-6: the other wheel's "
    "wake on the ring of Bloch phases, 3.6e-4 at 10 bays, 2e-5 at 60); maxima 1e-4 (measured ≤ 1.2e-5)",
)
def test_two_wheels_far_apart_are_each_the_single_wheel():
    offset = 30.25 * 0.5 + 0.0123  # between the nodes of the bay
    m = two_wheels(offset, n_bays=80, ramp=2.0)
    m["vehicle"]["wheels"][1]["static_load"] = 90e3
    veh = vehicle_steady_state(periodic(m))
    ring = veh.info["periodic_bays"]
    for j, load in enumerate((99e3, 90e3)):  # the single wheel on the same ring of Bloch phases
        one = steady_state(periodic(centre_point(wheel__static_load=load)), n_bays=ring)
        w0 = one.static["wheel_displacement"].max()
        assert np.abs(veh.contact_force[j] - one.contact_force).max() < 1e-4 * load
        assert np.abs(veh.wheel_displacement[j] - one.wheel_displacement).max() < 1e-5 * w0
        assert np.abs(veh.rail_displacement[j] - one.rail_displacement).max() < 1e-5 * w0
        assert np.abs(veh.static["wheel_displacement"][j] - one.static["wheel_displacement"]).max() < 1e-5 * w0
    # through simulate: the zone maxima are the leading (heavier) wheel's
    mx = maxima(simulate(periodic(m)))
    single = maxima(simulate(periodic(centre_point())))
    for name in (*COMPARED, "sigma_sleeper_centre", "pad_force"):
        assert mx[name]["value"] == pytest.approx(single[name]["value"], rel=1e-4), name


def finite_static(model, loads):
    """Static deflections under ``loads`` [(x, F)] and sigma_A, sigma_B at the sleeper under the first load
    (or sigma_C of the rail section right of it) on a 60-bay exact track (its own assembly and ends)."""
    from railtrack.dynamics.periodic_track import SleeperModel, rail_beam

    t = model.track
    m = parse_model(
        {
            "track": {**model.to_dict()["track"], "n_bays": 60},
            "wheel": {"entry_bay": 0.0, "exit_bay": 60.0},
            "evaluation": {"first_sleeper": 1, "last_sleeper": 60},
        }
    )
    ex = ExactTrack(m, rail_points=[x for x, _ in loads])
    f = np.zeros(ex.n_dof, complex)
    for x, F in loads:
        f[ex.rail_dof(x)] += F
    u = ex.solve(0.0, f).real
    w = [u[ex.rail_dof(x)] for x, _ in loads]
    x0 = loads[0][0]
    rail = rail_beam(t)
    i = ex._node_at(x0)
    K = member_stiffness(0.0, ex.rail_x[i + 1] - ex.rail_x[i], rail.EI, rail.kGA, rail.rhoA, rail.rhoI).real
    dofs = ex.free_index[[2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3]]
    sigma_C = K[1] @ np.where(dofs >= 0, u[dofs], 0.0) / rail.foot_modulus
    j = int(round(x0 / t.sleeper_spacing)) - 1
    base = 2 * len(ex.rail_x) + j * 2 * len(ex.sleeper_y)
    sl = SleeperModel(t)

    def moment(e, row):
        d = ex.free_index[base + np.arange(2 * e, 2 * e + 4)]
        return sl._member(e, 0.0).real[row] @ np.where(d >= 0, u[np.maximum(d, 0)], 0.0)

    s = sl.seat
    sigma_A = 0.5 * (-moment(s - 1, 3) + moment(s, 1)) / sl.props[s][7].section_modulus_bottom
    sigma_B = -moment(0, 1) / sl.props[0][7].section_modulus_top
    return np.array(w), sigma_A, sigma_B, sigma_C


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels, v → 0: the rail deflection under two wheels 2.123 m apart (the rear one between the nodes of "
    "the bay), σA, σB of the sleeper under the leading wheel and σC of the rail section under it, and the static "
    "references, equal the static solution of a 60-bay exact track under both loads",
    reference="second solver (exact dynamic stiffness, finite track)",
    tolerance="2e-5 (measured ≤ 7.7e-6; the single wheel on the same finite track 2.1e-6)",
)
def test_slow_vehicle_is_the_static_solution_of_a_long_track():
    offset = 2.123
    m = two_wheels(offset, wheel__speed=0.05)
    m["vehicle"]["wheels"][1]["static_load"] = 80e3
    veh = vehicle_steady_state(periodic(m))
    model = parse_model(m)
    S, n = 0.5, len(veh.time)
    rel = offset / (S / n)  # nodes between the wheels: not a whole number
    contact = [(F / model.wheel.hertz_constant) ** (2 / 3) for F in (99e3, 80e3)]
    x0 = 30 * S
    # each wheel at its own sample 0 (over a sleeper), the other one offset ahead / behind, between the nodes
    w_lead, sA, sB, _ = finite_static(model, [(x0, 99e3), (x0 - offset, 80e3)])
    w_rear, *_ = finite_static(model, [(x0, 80e3), (x0 + offset, 99e3)])
    assert veh.rail_displacement[0, 0] == pytest.approx(w_lead[0], rel=2e-5)
    assert veh.rail_displacement[1, 0] == pytest.approx(w_rear[0], rel=2e-5)
    assert veh.static["wheel_displacement"][0, 0] == pytest.approx(w_lead[0] + contact[0], rel=2e-5)
    assert veh.static["wheel_displacement"][1, 0] == pytest.approx(w_rear[0] + contact[1], rel=2e-5)
    assert np.allclose(veh.contact_force, [[99e3], [80e3]], rtol=1e-5)  # 2e-6 dynamic at 0.05 m/s
    # the sections with the leading wheel over them (the rear wheel's share between its samples)
    past = np.array([[0.0, -rel]])
    _, _, _, sC = finite_static(model, [(x0 + S / 2, 99e3), (x0 + S / 2 - offset, 80e3)])
    for name, ref in (("sigma_rail_seat", sA), ("sigma_sleeper_centre", sB), ("sigma_rail", sC)):
        assert veh.section_history(getattr(veh, name), past)[0] == pytest.approx(ref, rel=2e-5), name
        assert veh.section_history(veh.static[name], past)[0] == pytest.approx(ref, rel=2e-5), name


def zone_wheel_maxima(res):
    """Each wheel's largest contact force while it is in the evaluated zone (as the NetCDF's max_vehicle_contact_force)."""
    ev, S = res.model.evaluation, res.model.track.sleeper_spacing
    x = res.vehicle["wheel_position"]
    inside = (x >= (ev.first_sleeper - 1) * S) & (x <= ev.last_sleeper * S)
    return np.where(inside, res.vehicle["contact_force"], -np.inf).max(axis=0)


@pytest.fixture(scope="module")
def two_wheel_runs():
    """Two wheels 2.1 m apart (4.2 bays: the rear wheel between the nodes of the periodic bay), Hertz contact, the
    centre-point track at 100 km/h: the modal time domain (36 bays, 116 mode pairs as the centre point, a 12-bay
    load ramp ending two bays before the zone; steady: every steadiness flag clear) and the periodic steady state."""
    m = two_wheels(2.1)
    return simulate(m), simulate(periodic(m))


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels against the modal time domain: two wheels 2.1 m apart on the centre-point track (36 bays, "
    "116 mode pairs, 12-bay ramp, steady), both wheels' contact-force maxima in the zone, σA, σC, the wheel "
    "displacement; σB",
    reference="second solver (modal time domain)",
    tolerance="0.3 % (measured: forces −0.044 / −0.006 %, σA +0.22 %, σC −0.033 %, wheel displacement −0.010 %); σB 1 % "
    "(−0.30 %); pad force 0.6 % (+0.47 %)",
)
def test_two_wheels_against_the_time_domain(two_wheel_runs):
    """The tolerances are the single wheel's (test_periodic_solver.py): the time domain's own mode band moves
    these maxima by as much (m62_bogie without the frame, 158 -> 240 mode pairs: sigma_A +0.17 %, the
    forces +0.03..0.09 %, sigma_B -0.65 %, sigma_C -0.06 %)."""
    td, per = two_wheel_runs
    assert td.info["steady"], td.info["steady_flags"]
    a, b = maxima(td), maxima(per)
    for name in COMPARED:
        assert b[name]["value"] == pytest.approx(a[name]["value"], rel=3e-3), name
    assert zone_wheel_maxima(per) == pytest.approx(zone_wheel_maxima(td), rel=3e-3)
    assert b["sigma_sleeper_centre"]["value"] == pytest.approx(a["sigma_sleeper_centre"]["value"], rel=1e-2)
    assert b["pad_force"]["value"] == pytest.approx(a["pad_force"]["value"], rel=6e-3)


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels on the bogie frame (vehicle.bogie, M62 defaults) against the modal time domain: two wheels "
    "2.1 m apart (40 bays, 129 mode pairs, 16-bay ramp, steady), both wheels' zone maxima of the contact force, σA, σC, "
    "the wheel displacement; σB",
    reference="second solver (modal time domain)",
    tolerance="0.3 % (measured: forces −0.039 / −0.046 %, σA +0.19 %, σC −0.022 %, wheel displacement −0.014 %); σB 1 % "
    "(−0.27 %)",
)
def test_bogie_against_the_time_domain():
    """The frame (bounce 5.8 Hz, pitch 5.7 Hz, 30 % damped) needs a longer run-in than the wheels alone: with a
    12-bay ramp on 36 bays the time domain's sigma_B is not steady (edge flag)."""
    m = two_wheels(2.1, n_bays=40, ramp=16.0, bogie=True, solver__n_modes=129)
    td, per = simulate(m), simulate(periodic(m))
    assert td.info["steady"], td.info["steady_flags"]
    assert per.info["bogie_bounce_frequency"] == td.info["bogie_bounce_frequency"]
    a, b = maxima(td), maxima(per)
    for name in COMPARED:
        assert b[name]["value"] == pytest.approx(a[name]["value"], rel=3e-3), name
    assert zone_wheel_maxima(per) == pytest.approx(zone_wheel_maxima(td), rel=3e-3)
    assert b["sigma_sleeper_centre"]["value"] == pytest.approx(a["sigma_sleeper_centre"]["value"], rel=1e-2)


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels: the periodic run's NetCDF file has every variable and dimension of the modal vehicle run's, "
    "info says it is a periodic steady state; each wheel's zone maximum is one of its own samples",
    reference="identity",
    tolerance="exact",
)
def test_periodic_vehicle_run_file_is_a_vehicle_run_file(two_wheel_runs, tmp_path):
    import netCDF4

    from railtrack.io.netcdf import write_run

    td, per = two_wheel_runs
    layout = {}
    for name, res in (("modal", td), ("periodic", per)):
        with netCDF4.Dataset(write_run(res, tmp_path / f"{name}.nc")) as nc:
            layout[name] = {v: nc[v].dimensions for v in nc.variables}
            if name == "periodic":
                assert nc.getncattr("info_periodic_steady_state") in (1, "true", "True")
                assert "several wheels" in nc.getncattr("info_solver")
                assert nc.getncattr("info_n_wheels") == 2
    assert layout["periodic"] == layout["modal"]
    steady = vehicle_steady_state(periodic(two_wheels(2.1)))
    assert zone_wheel_maxima(per) == pytest.approx(steady.contact_force.max(axis=1), rel=1e-12)


def test_wheels_alone_have_the_rigid_mass_receptance():
    """Without the bogie the running gear's receptance at harmonic omega is 1 / (M omega^2) per wheel, uncoupled;
    with it, it is symmetric (reciprocity) and tends to the wheels' own at high frequency."""
    m = parse_model(two_wheels(2.1))
    mass, load = np.array([1925.0, 1500.0]), np.array([99e3, 80e3])
    omega = np.array([5.0, 50.0, 500.0]) * 2 * np.pi
    R = gear_receptance(*running_gear_matrices(m, mass, load)[:3], 2, omega)
    assert np.allclose(R, np.eye(2)[None] / (mass[None, :, None] * omega[:, None, None] ** 2), rtol=1e-13, atol=0)
    mb = parse_model(two_wheels(2.1, bogie=True))
    Rb = gear_receptance(*running_gear_matrices(mb, mass, load)[:3], 2, omega)
    assert np.allclose(Rb, np.swapaxes(Rb, 1, 2), rtol=1e-12)
    assert Rb[-1, 0, 0] == pytest.approx(1.0 / (mass[0] * omega[-1] ** 2), rel=2e-2)
    assert abs(Rb[-1, 0, 1]) < 1e-3 * abs(Rb[-1, 0, 0])


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels: a wheel flat of one wheel, an irregularity (also a corrugation periodic in L), distributed pads are refused naming the key",
    reference="identity",
    tolerance="error",
)
@pytest.mark.parametrize(
    "values, key",
    [
        (
            {"vehicle.wheels": [{"offset": 0.0}, {"offset": 2.1, "flat_length": 0.05}]},
            r"vehicle\.wheels\[1\]\.flat_length",
        ),
        ({"irregularity.kind": "random"}, r"irregularity\.kind"),
        (  # a corrugation periodic in L that one wheel runs: not built under several wheels
            {
                "irregularity.kind": "sinusoidal",
                "irregularity.wavelength": 0.25,
                "irregularity.start": 0.0,
                "irregularity.n_wavelengths": 400,
            },
            r"irregularity\.kind = 'sinusoidal' under several wheels",
        ),
        ({"track.pad.model": "distributed"}, r"track\.pad\.model"),
    ],
)
def test_vehicle_refusals_name_the_key(values, key):
    m = periodic(two_wheels(2.1))
    for k, v in values.items():
        m = set_value(m, k, v)
    with pytest.raises(ModelError, match=key):
        vehicle_steady_state(m)


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels on a bogie frame, loss of contact: the coupled harmonic balance (running-gear receptance with "
    "the wheels' time shifts, static equilibrium of the frame, Hertz separation per wheel) against a time integration "
    "of the same two wheels and frame, each wheel on a parametric support that makes it leave the rail",
    reference="independent time integration (scipy DOP853, rtol 1e-10, 12 periods from the harmonic balance's state)",
    tolerance="largest force per wheel 5e-4, every force sample 5e-3 of its static load (measured 2.9e-5 / 1.2e-6, "
    "6.9e-4 / 4.1e-5; without separation, stiffer frame: 1e-9)",
)
def test_bogie_loss_of_contact_against_time_integration():
    """Two wheels 2.1 m apart (not a whole number of samples), 50 and 40 kN, on a stiff, damped frame (k_p 1e7 N/m,
    c_p 5e4 N s/m: the frame moves at the wheel-on-support frequency), each on a massless Kelvin support
    c w' + k0 (1 + 0.6 cos(Omega (t - tau_i))) w = F_i at 65 Hz (the single wheel's case of test_periodic.py). Its
    moving-frame receptance on the wheel's own samples is (c D + diag k)^-1; no track couples the wheels, the frame
    does."""
    from scipy.integrate import solve_ivp

    from railtrack.dynamics.periodic_vehicle import fourier_shift, gear_block, solve_vehicle_contact

    n, eps, k0, c = 256, 0.6, 1e8, 5e4
    mass, F0 = np.array([500.0, 400.0]), np.array([5e4, 4e4])
    m = two_wheels(2.1, bogie=True)
    m["vehicle"]["bogie"].update(primary_stiffness=1e7, primary_damping=5e4)
    model = parse_model(m)
    CH = model.wheel.hertz_constant
    Mg, Cg, Kg, _, _ = running_gear_matrices(model, mass, F0)
    T = 1 / 65.0
    Om = 2 * np.pi / T
    tau = np.array([0.0, 2.1 / (0.5 / T)])  # 4.2 periods: 51.2 samples past whole periods
    t = np.arange(n) * T / n
    h = np.fft.fftfreq(n, 1.0 / n)
    eig = 1j * h * Om
    eig[n // 2] = 0.0
    Dt = np.real(np.fft.ifft(eig[:, None] * np.fft.fft(np.eye(n), axis=0), axis=0))
    H = np.linalg.inv(c * Dt + np.diag(k0 * (1 + eps * np.cos(Om * t))))  # on each wheel's own samples
    Pdyn = gear_block(Mg, Cg, Kg, 2, n, Om, tau)
    Hb = np.kron(np.eye(2), H)
    P = np.eye(2, 4)
    F, Q, _ = solve_vehicle_contact(model.wheel, Pdyn - Hb, P, Kg, np.r_[F0, 0.0, 0.0])
    x_hb = np.repeat(P @ Q, n) + Pdyn @ F
    F, w_hb = F.reshape(2, n), (Hb @ F).reshape(2, n)
    x_hb = x_hb.reshape(2, n)

    Minv, L = np.linalg.inv(Mg), np.r_[F0, 0.0, 0.0]

    def rhs(tt, y):
        q, qd, w = y[:4], y[4:8], y[8:]
        f = CH * np.maximum(q[:2] - w, 0.0) ** 1.5
        force = L - Cg @ qd - Kg @ q
        force[:2] -= f
        return np.concatenate([qd, Minv @ force, (f - k0 * (1 + eps * np.cos(Om * (tt - tau))) * w) / c])

    # start on the harmonic balance's state at t = 0: wheels and frame from the forces' harmonics through the running
    # gear (each wheel's samples shifted by its tau), the supports' deflections from each wheel's own samples
    S = np.fft.fft(F, axis=1) / n * np.exp(-1j * h[None, :] * Om * tau[:, None])  # F_j(t) = sum_m S_jm e^{i m Om t}
    Z = Kg[None] - (h * Om)[:, None, None] ** 2 * Mg[None] + 1j * (h * Om)[:, None, None] * Cg[None]
    G = np.zeros((n, 4, 2), complex)
    G[h != 0] = -np.linalg.inv(Z[h != 0])[:, :, :2]
    q_m = np.einsum("mij,jm->mi", G, S)
    q0 = Q + q_m.sum(axis=0).real
    qd0 = (1j * h[:, None] * Om * q_m).sum(axis=0).real
    qd0[:2] = [fourier_shift(Dt @ v, -tau[j] / (T / n))[0] for j, v in enumerate(x_hb)]  # the Nyquist as the samples
    w0 = [fourier_shift(v, -tau[j] / (T / n))[0] for j, v in enumerate(w_hb)]
    assert np.allclose(q0[:2], [fourier_shift(v, -tau[j] / (T / n))[0] for j, v in enumerate(x_hb)], rtol=1e-9)
    periods = 12
    sol = solve_ivp(
        rhs, [0, periods * T], np.r_[q0, qd0, w0], method="DOP853", rtol=1e-10, atol=1e-14, dense_output=True
    )
    for j in range(2):
        y = sol.sol((periods - 2) * T + t + tau[j] % T)  # wheel j's own instants in the last whole period
        F_td = CH * np.maximum(y[j] - y[8 + j], 0.0) ** 1.5
        y1 = sol.sol((periods - 3) * T + t + tau[j] % T)
        assert np.abs(CH * np.maximum(y1[j] - y1[8 + j], 0.0) ** 1.5 - F_td).max() < 1e-4 * F0[j]  # periodic
        assert np.count_nonzero(F_td == 0) > (n // 8 if j == 0 else 8)  # off the rail (measured 55 and 14 of 256)
        assert abs(np.count_nonzero(F[j] <= 0) - np.count_nonzero(F_td == 0)) <= 1
        assert abs(F[j].max() / F_td.max() - 1) < 5e-4
        assert np.abs(F[j] - F_td).max() < 5e-3 * F0[j]


def test_the_order_of_the_wheels_does_not_matter():
    """The first listed wheel is the reference of the instants: listing the rear wheel first gives the same maxima
    (to round-off) and the same wheels' maxima, swapped."""
    a = two_wheels(2.1)
    a["vehicle"]["wheels"][1]["static_load"] = 80e3
    b = periodic({**a, "vehicle": {"wheels": [{"offset": 2.1, "static_load": 80e3}, {"offset": 0.0}]}})
    ra, rb = simulate(periodic(a)), simulate(b)
    ma, mb = maxima(ra), maxima(rb)
    for name in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "pad_force"):
        assert mb[name]["value"] == pytest.approx(ma[name]["value"], rel=1e-12), name
    assert zone_wheel_maxima(rb) == pytest.approx(zone_wheel_maxima(ra)[::-1], rel=1e-12)


def test_railtrack_check_runs_the_periodic_vehicle(tmp_path, capsys):
    import yaml

    from railtrack.cli import main

    model = tmp_path / "bogie.yaml"
    model.write_text(yaml.safe_dump(periodic(two_wheels(2.1, bogie=True))))
    assert main(["check", str(model)]) == 0
    assert "several wheels, run whole" in capsys.readouterr().out


@pytest.mark.verifies(
    section="periodic",
    claim="several wheels: the ring guard as for one wheel: a ring given too short (8 phases + the vehicle) warns "
    "naming solver.periodic_bays; from solver.periodic_bays = 8 the phases are doubled until the residue is within "
    "3e-3, quietly",
    reference="the single wheel's ring guard",
    tolerance="3e-3 residue",
)
def test_vehicle_ring_is_guarded_and_grown():
    import warnings

    from railtrack.dynamics.guards import RailtrackAccuracyWarning
    from railtrack.dynamics.periodic import MAX_RING_RESIDUE

    m = periodic(two_wheels(2.1), periodic_bays=8)
    with pytest.warns(RailtrackAccuracyWarning, match="raise solver.periodic_bays"):
        short = vehicle_steady_state(m, n_bays=8)
    assert short.info["periodic_ring_residue"] > MAX_RING_RESIDUE  # measured 3.7e-2
    with warnings.catch_warnings():
        warnings.simplefilter("error", RailtrackAccuracyWarning)
        grown = vehicle_steady_state(m)
    assert grown.info["periodic_bays"] > short.info["periodic_bays"] and grown.info["periodic_bays_requested"] == 8
    assert grown.info["periodic_ring_residue"] <= MAX_RING_RESIDUE
