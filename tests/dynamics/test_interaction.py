"""Verification of the moving-wheel / track interaction.

- quasi-static limit: at very low speed the maxima equal the static influence lines;
- modal vs direct solver on the paper's centre-point track at 100 km/h (0.5 %);
- convergence with the number of modes, with and without the residual terms;
- comparison mode (rigid sleepers, Euler / Timoshenko rail, linear contact): the
  sleeper-passing frequency v/S dominates the contact-force spectrum;
- Hertz contact with loss and recovery of contact;
- LSODA vs the exponential integrator; time-step convergence of the latter.

Short tracks and paths keep the file fast; the expensive centre-point runs are made
once per session (module-scoped cache).
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
from short_tracks import LOSS_OF_CONTACT, with_settings

from railtrack.dynamics.path import element_flexibility
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima, section_maxima, zone
from railtrack.io.modelfile import load_model
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

CENTRE_POINT = Path(__file__).resolve().parents[2] / "config" / "models" / "centre_point.yaml"
STRESS_KEYS = ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail")
MAXIMA_KEYS = STRESS_KEYS + ("contact_force",)


def model(n_bays=12, entry=3, exit=8, first=5, last=7, **settings):
    """Model dict of a short track; ``settings`` as ``section__key=value`` (``track__pad__stiffness=1e8``)."""
    m = {
        "track": {"n_bays": n_bays},
        "wheel": {"entry_bay": entry, "exit_bay": exit},
        "evaluation": {"first_sleeper": first, "last_sleeper": last},
        # a short verification track has no room for the load ramp: start in static equilibrium
        "solver": {"start": "rest"},
    }
    return with_settings(m, settings)


def rel_dev(a, b):
    return abs(a / b - 1.0)


def normalised_wheel_displacement(result):
    _, _, in_zone = zone(result)
    return (result.wheel_displacement / result.static["wheel_displacement"])[in_zone]


# --------------------------------------------------------------------- centre-point runs
@pytest.fixture(scope="module")
def centre_point():
    """``run(**solver_overrides)`` on the paper's centre-point track, cached for the module."""
    base = load_model(CENTRE_POINT)
    cache = {}

    def run(**solver):
        m = copy.deepcopy(base)
        m["solver"].update(solver)
        key = tuple(sorted(m["solver"].items()))
        if key not in cache:
            result = simulate(m)
            cache[key] = (result, maxima(result))
        return cache[key]

    return run


def test_centre_point_model_is_the_papers(centre_point):
    result, _ = centre_point(method="direct")
    m = result.model
    assert m.track.n_bays == 36 and m.track.rail.theory == "timoshenko"
    assert m.wheel.speed == pytest.approx(100 / 3.6)
    assert m.wheel.contact == "hertz"
    assert result.info["n_steps"] == 9720  # 27 bays (2 .. 29) of 0.5 m at 100 km/h, dt = 5e-5 s


@pytest.mark.verifies(
    section="interaction",
    claim="modal solver (116 pairs + residual) against the direct Newmark solver on the centre-point track: maxima of σA, σB, σC and F, their sections, the force history in the zone",
    reference="second solver",
    tolerance="0.5 % (≤ 0.21 % measured); history 1 % of F₀",
)
def test_modal_vs_direct_centre_point(centre_point):
    """Maxima of sigma_A, sigma_B, sigma_C and the contact force agree within 0.5 %.

    The modal run is the model file as it stands (116 mode pairs with the residual
    terms). Measured: F 0.03 %, sigma_A 0.21 %, sigma_B 0.08 %, sigma_C 0.01 %.
    """
    direct, md = centre_point(method="direct")
    modal, mm = centre_point()
    assert modal.info["n_mode_pairs"] == 116 and modal.model.solver.residual
    for key in MAXIMA_KEYS:
        assert rel_dev(mm[key]["value"], md[key]["value"]) < 0.005, key
    # every section's maximum, not only the zone's: in the steady moving-load response all sections
    # carry nearly the same maximum (which one is largest is a 1e-4 matter), so compare them all
    sec_m, sec_d = section_maxima(modal), section_maxima(direct)
    for key in MAXIMA_KEYS:
        np.testing.assert_allclose(sec_m[key][1], sec_d[key][1], rtol=0.005, err_msg=key)
    # sanity of the dynamic level: a few per cent above static, no loss of contact
    assert 1.0 < md["contact_force"]["normalised"] < 1.1
    assert direct.info["contact_loss_steps"] == 0 and modal.info["contact_loss_steps"] == 0
    # and the histories, not only the maxima: contact force within 1 % of F0 at every step
    _, _, in_zone = zone(direct)
    F0 = direct.model.wheel.static_load
    assert np.abs(modal.contact_force - direct.contact_force)[in_zone].max() < 0.01 * F0


# 40 / 80 / 120 mode pairs per 25 bays: the same frequency coverage on the 36-bay centre-point track
MODE_COUNTS = (58, 116, 173)


@pytest.mark.parametrize("n_modes", MODE_COUNTS)
@pytest.mark.verifies(
    section="interaction",
    claim="with residual terms 58 mode pairs already give the maxima",
    reference="second solver; convergence",
    tolerance="0.5 %",
)
def test_modal_with_residual_converged_at_few_modes(centre_point, n_modes):
    """With the residual flexibility even 58 mode pairs (up to ~190 Hz) give the maxima to 0.5 %."""
    _, md = centre_point(method="direct")
    _, mm = centre_point(n_modes=n_modes)
    for key in MAXIMA_KEYS:
        assert rel_dev(mm[key]["value"], md[key]["value"]) < 0.005, (n_modes, key)


@pytest.mark.verifies(
    section="interaction",
    claim="without residual terms the wheel runs below its static level (the paper's truncation error) and converges slowly; with them it is centred on the static level",
    reference="second solver; convergence",
    tolerance="mean 1 ± 0.005; residual error < 0.1 × truncation error",
)
def test_mode_convergence_and_residual_terms(centre_point):
    """Convergence with the number of modes, with and without the residual terms.

    Without the residual the wheel runs below its static level (paper's truncation
    error: the truncated modes' static deflection is missing), and only slowly rises
    with the number of modes (measured mean 0.73 / 0.92 / 0.97 at 40 / 80 / 120 modes on 25 bays;
    here 58 / 116 / 173 on 36 bays, the same frequency coverage);
    with it the wheel displacement history matches the direct solution at every mode
    count (mean 1.0009 for both, history error <= 1.1e-3 at 40 modes and falling).
    """
    direct, md = centre_point(method="direct")
    ref = normalised_wheel_displacement(direct)
    assert ref.mean() == pytest.approx(1.0, abs=0.005)  # dynamic wheel oscillates about static
    assert ref.max() > 1.0 > ref.min()

    means_trunc, err_trunc, err_res, err_res_F = [], [], [], []
    for n in MODE_COUNTS:
        trunc, mt = centre_point(n_modes=n, residual=False)
        res, mr = centre_point(n_modes=n)
        wt, wr = normalised_wheel_displacement(trunc), normalised_wheel_displacement(res)
        means_trunc.append(wt.mean())
        err_trunc.append(np.abs(wt - ref).max())
        err_res.append(np.abs(wr - ref).max())
        err_res_F.append(rel_dev(mr["contact_force"]["value"], md["contact_force"]["value"]))
        # no residual: the wheel stays below its static level over the whole zone
        assert wt.max() < 1.0, n
        # residual: the truncation error is gone, the mean level is the direct one
        assert wr.mean() == pytest.approx(ref.mean(), abs=2e-4), n
        # and the residual run is far closer to the direct solution than the truncated one
        assert err_res[-1] < 0.1 * err_trunc[-1], n
        # the truncated sigma_C is grossly wrong (-28 % at 120 modes): a local rail quantity
        assert rel_dev(mt["sigma_rail"]["value"], md["sigma_rail"]["value"]) > 0.05, n
    # truncation error falls with the number of modes, with or without residual
    assert means_trunc[0] < means_trunc[1] < means_trunc[2] < 0.99
    assert err_trunc[0] > err_trunc[1] > err_trunc[2] > 0.01
    assert err_res[0] > err_res[1] > err_res[2]
    assert err_res[0] < 2e-3
    assert err_res_F[0] > err_res_F[1] > err_res_F[2]


# --------------------------------------------------------------------- quasi-static limit
# 0.25 m/s over 2.5 m; dt = 2 ms is 0.5 mm of travel per step (dt-independent: 5e-4 s
# gives the same). The remaining dynamic effect is O(v), the viscous lag of the damped
# track: measured 2.9e-4 on the contact force and wheel displacement, <= 4.4e-4 on the
# stress maxima. So 5e-4 (F, wheel) and 2e-3 (stresses) bound it, while a missing static
# term fails: no residual 7-90 %; without the element-interior flexibility the wheel
# path kinks at every rail node and F, x_a are off by 7.5e-4.
SLOW = dict(wheel__speed=0.25, solver__time_step=2e-3, solver__n_modes=40)


@pytest.mark.parametrize("method", ["modal", "direct"])
@pytest.mark.verifies(
    section="interaction",
    claim="walking speed: the dynamic response is the static influence line",
    reference="analytical (static solution)",
    tolerance="stresses 5e-3 of max; F/F₀ and x_a/x_stat 5e-4",
)
def test_quasi_static_limit(method):
    r = simulate(model(solver__method=method, **SLOW))
    mx = maxima(r)
    _, _, in_zone = zone(r)
    F0 = r.model.wheel.static_load
    for key in STRESS_KEYS:
        assert mx[key]["normalised"] == pytest.approx(1.0, abs=2e-3), key
        # the whole history follows the static influence line (5e-3 of its peak)
        dyn, stat = getattr(r, key)[in_zone], r.static[key][in_zone]
        assert np.abs(dyn - stat).max() < 5e-3 * np.abs(stat).max(), key
    assert np.abs(r.contact_force[in_zone] / F0 - 1.0).max() < 5e-4
    assert np.abs(normalised_wheel_displacement(r) - 1.0).max() < 5e-4
    assert mx["wheel_displacement"]["normalised"] == pytest.approx(1.0, abs=5e-4)


@pytest.mark.verifies(
    section="interaction",
    claim="the same slow run with 40 modes and no residual is 7–9 % below static",
    reference="analytical",
    tolerance="< 0.95 (wheel), < 0.9 (σC)",
)
def test_quasi_static_without_residual_shows_truncation_error():
    """The same slow run with 40 modes and no residual: wheel 7-9 % below static everywhere."""
    r = simulate(model(solver__method="modal", solver__residual=False, **SLOW))
    wn = normalised_wheel_displacement(r)
    assert wn.max() < 0.95
    assert maxima(r)["sigma_rail"]["normalised"] < 0.9


@pytest.mark.verifies(
    section="interaction",
    claim="rail element interior flexibility: zero at nodes, Euler a³b³/(3EIL³), Timoshenko ≈ L/(4κGA) at midspan",
    reference="analytical",
    tolerance="1e-10",
)
def test_element_flexibility_closed_forms():
    """Rail element-interior flexibility: zero at nodes; EB a^3 b^3/(3 EI L^3); Timoshenko ~ L/(4 kGA) at midspan."""
    for theory in ("euler-bernoulli", "timoshenko"):
        t = TrackModel(parse_model(model(track__rail__theory=theory)))
        L, EI, kGA = t.rail_element_length, t.rail_EI, t.rail_kGA
        nodes = np.arange(3, 12) * L
        assert np.all(element_flexibility(t, nodes) == 0.0)
        xi = np.array([0.1, 0.3, 0.5, 0.8])
        g = element_flexibility(t, 5 * L + xi * L)
        a, b = xi * L, (1 - xi) * L
        bending = a**3 * b**3 / (3 * EI * L**3)
        if theory == "euler-bernoulli":
            assert g == pytest.approx(bending, rel=1e-10)
        else:
            # at midspan each half is a guided cantilever under F/2: bending + shear add exactly
            assert g[2] == pytest.approx(L**3 / (192 * EI) + L / (4 * kGA), rel=1e-10)
            # elsewhere the shear deflection a b / (kGA L) dominates (bending is ~1 % of it)
            assert np.all(g > a * b / (kGA * L)) and np.all(g < 1.05 * a * b / (kGA * L))
        # symmetric in the element
        assert element_flexibility(t, 5 * L + 0.3 * L)[0] == pytest.approx(
            element_flexibility(t, 5 * L + 0.7 * L)[0], rel=1e-10
        )


@pytest.mark.verifies(
    section="interaction",
    claim="maxima independent of the rail mesh (4 vs 8 elements per bay)",
    reference="convergence",
    tolerance="0.2 % (0.05 % measured)",
)
def test_mesh_convergence_of_maxima_timoshenko():
    """The maxima must not depend on the rail mesh (4 vs 8 elements per bay) beyond 0.2 %.

    Without the element-interior flexibility the wheel path kinks at every rail node and
    the maxima moved by 0.7-1.5 % between 4 and 8 elements per bay; now 0.05 %.
    """
    out = {}
    for epb in (4, 8):
        r = simulate(
            model(
                n_bays=12, entry=2, exit=10, first=4, last=9, solver__method="direct", track__rail__elements_per_bay=epb
            )
        )
        out[epb] = maxima(r)
    for key in MAXIMA_KEYS:
        assert rel_dev(out[4][key]["value"], out[8][key]["value"]) < 0.002, key


# --------------------------------------------------------------------- comparison mode
def sleeper_passing(theory, spacing, speed, method="modal"):
    """Rigid sleepers, linear contact, 25 bays; the zone spans exactly 10 sleeper bays.

    60 mode pairs of the 225-DOF rail-on-rigid-sleepers model, with the residual terms.
    """
    m = model(
        n_bays=25,
        entry=2,
        exit=22,
        first=8,
        last=18,
        wheel__speed=speed,
        wheel__contact="linear",
        track__sleeper_spacing=spacing,
        track__sleeper__model="rigid",
        track__rail__theory=theory,
        solver__method=method,
        solver__n_modes=60,
    )
    r = simulate(m)
    _, _, in_zone = zone(r)
    F = r.contact_force[in_zone]
    dF = (F - F.mean()) * np.hanning(len(F))
    nfft = 16 * len(F)  # zero padding: interpolated spectrum, peak to ~0.1 % of v/S
    P = np.abs(np.fft.rfft(dF, nfft))
    f = np.fft.rfftfreq(nfft, r.info["time_step"])
    return r, F, f, P


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("spacing, kmh", [(0.5, 80.0), (0.6, 120.0)])
@pytest.mark.verifies(
    section="interaction",
    claim="rigid sleepers: the force ripple is at the sleeper-passing frequency v/S, mean F₀, periodic",
    reference="analytical",
    tolerance="frequency 1 %; mean 0.2 %; periodic to 1 % of F₀",
)
def test_comparison_mode_sleeper_passing_frequency(theory, spacing, kmh):
    v = kmh / 3.6
    r, F, f, P = sleeper_passing(theory, spacing, v)
    F0 = r.model.wheel.static_load
    fs = v / spacing
    assert r.sigma_rail_seat is None  # rigid sleepers carry no bending stress
    # the spectral peak (above 10 Hz) lies at v/S: the 10-bay window resolves 10 % of v/S,
    # the zero-padded Hann peak finds it to 0.1 %, so 1 % is safe and still discriminating
    band = f > 10.0
    f_peak = f[band][np.argmax(P[band])]
    assert f_peak == pytest.approx(fs, rel=0.01)
    # it dominates: the spectrum half-way between harmonics is at least 100x lower
    amp = lambda fr: P[np.argmin(np.abs(f - fr))]  # noqa: E731
    assert amp(fs) > 100 * amp(1.5 * fs)
    # sensible level: over whole periods the mean contact force is the static load (the
    # wheel has no net vertical acceleration), the ripple a few per cent of it
    assert F.mean() == pytest.approx(F0, rel=2e-3)
    assert 0.01 * F0 < np.ptp(F) < 0.3 * F0
    # periodic with the sleeper spacing: the last two bays of the zone repeat each other
    per = int(round(spacing / v / r.info["time_step"]))
    assert np.abs(F[-per:] - F[-2 * per : -per]).max() < 0.01 * F0


@pytest.mark.verifies(
    section="interaction",
    claim="a Timoshenko rail ripples more than Euler; the direct solver reproduces the modal ripple",
    reference="second solver",
    tolerance="> 10 % more; 2 %",
)
def test_comparison_mode_shear_and_direct_solver():
    """Timoshenko rail ripples more than Euler-Bernoulli (~15 % on the peak
    from sleeper passing); the direct solver reproduces the modal ripple."""
    v = 100 / 3.6
    _, F_eb, _, _ = sleeper_passing("euler-bernoulli", 0.6, v)
    _, F_t, _, _ = sleeper_passing("timoshenko", 0.6, v)
    assert np.ptp(F_t) > 1.1 * np.ptp(F_eb)
    _, F_d, _, _ = sleeper_passing("timoshenko", 0.6, v, method="direct")
    # modal (60 modes + residual) vs full FE: ripple amplitude within 2 % (of a ~10 kN ripple)
    assert np.ptp(F_d) == pytest.approx(np.ptp(F_t), rel=0.02)


# --------------------------------------------------------------------- loss of contact (short_tracks.LOSS_OF_CONTACT)


def loss_intervals(result):
    lost = result.contact_force <= 0.0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], lost.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2]))  # [first lost step, first step back in contact)


@pytest.fixture(scope="module")
def bouncing():
    return {method: simulate(model(solver__method=method, **LOSS_OF_CONTACT)) for method in ("modal", "direct")}


@pytest.mark.parametrize("method", ["modal", "direct"])
@pytest.mark.verifies(
    section="interaction",
    claim="Hertz contact lost and recovered, reported, impacts on landing",
    reference="identity (Hertz approach in contact, free fall F₀/Mₐ in flight)",
    tolerance="approach 1e-12 m; free fall 1e-6",
)
def test_hertz_loss_and_recovery_of_contact(bouncing, method):
    r = bouncing[method]
    F, x_a, w = r.contact_force, r.wheel_displacement, r.rail_displacement
    w_ = r.model.wheel
    lost = F <= 0.0
    episodes = loss_intervals(r)
    assert r.info["contact_loss_steps"] == np.count_nonzero(lost) > 0
    assert len(episodes) >= 3
    assert all(end < len(F) for _, end in episodes)  # every loss is followed by recovery
    assert F.min() == 0.0  # never a tensile contact force
    assert maxima(r)["min_contact_force"]["value"] == 0.0  # loss inside the zone is reported
    assert maxima(r)["contact_force"]["normalised"] > 2.0  # and the impacts on landing
    # reported as intervals of wheel position (lost, recovered)
    x = r.wheel_position
    assert r.info["contact_loss_intervals"] == [(x[a], x[b]) for a, b in episodes]
    # the kinematics: in contact the approach is the Hertz deformation, in flight a gap opens
    approach = x_a - w
    assert np.allclose(approach[~lost], (F[~lost] / w_.hertz_constant) ** (2 / 3), rtol=0, atol=1e-12)
    assert np.all(approach[lost] < 0.0)
    # in flight the wheel falls freely: x_a'' = F0 / M_a (trapezoidal rule exact for constant acceleration)
    h = r.info["time_step"]
    acc = np.diff(x_a, 2) / h**2
    flying = lost[:-2] & lost[1:-1] & lost[2:]
    assert flying.sum() > 100
    assert np.allclose(acc[flying], w_.static_load / w_.mass, rtol=1e-6)


@pytest.mark.verifies(
    section="interaction",
    claim="modal and direct solvers lose and regain contact at the same positions and land with the same impact",
    reference="second solver",
    tolerance="5 steps (0.5 cm); impact 2 %",
)
def test_loss_of_contact_modal_agrees_with_direct(bouncing):
    """The two solvers lose and regain contact at the same positions (within 5 steps,
    0.5 cm) and land with the same impact force (2 %: the impacts excite the track far
    above the 60 modes kept, which only the residual flexibility represents)."""
    m, d = bouncing["modal"], bouncing["direct"]
    em, ed = loss_intervals(m), loss_intervals(d)
    assert len(em) == len(ed)
    for (a1, b1), (a2, b2) in zip(em, ed):
        assert abs(a1 - a2) <= 5 and abs(b1 - b2) <= 5
    assert m.contact_force.max() == pytest.approx(d.contact_force.max(), rel=0.02)


# --------------------------------------------------------------------- integrators
# Short path (2 m: bays 3..7) and 20 mode pairs so that LSODA stays around a second.
SHORT_PATH = dict(entry=3, exit=7, first=5, last=7, solver__n_modes=20)


@pytest.mark.parametrize(
    "settings, tol",
    [
        # Hertz, Timoshenko, residual: measured 4e-6 of max F; LSODA rtol 1e-6 and the
        # exponential integrator's O(dt^2) error (6e-6 at 5e-5 s) -> 1e-4 (10 N).
        (dict(), 1e-4),
        # the paper's formulation (rigid constraint, eq. 6, Euler rail, no residual):
        # measured 5e-5 of max F -> 5e-4.
        (dict(wheel__contact="rigid", track__rail__theory="euler-bernoulli", solver__residual=False), 5e-4),
    ],
    ids=["hertz-residual", "rigid-eq6"],
)
@pytest.mark.verifies(
    section="interaction",
    claim="LSODA (variable-step Adams) against the exponential integrator, Hertz with residual and the paper's rigid eq. (6)",
    reference="second solver",
    tolerance="1e-4 and 5e-4 of max F (4e-6 and 5e-5 measured)",
)
def test_lsoda_agrees_with_exponential(settings, tol):
    runs = {i: simulate(model(solver__integrator=i, **SHORT_PATH, **settings)) for i in ("exponential", "lsoda")}
    e, l = runs["exponential"], runs["lsoda"]
    assert l.info["integrator"] == "lsoda" and l.info["lsoda_rhs_evaluations"] > 0
    np.testing.assert_array_equal(e.time, l.time)
    _, _, in_zone = zone(e)
    Fmax = e.contact_force[in_zone].max()
    assert np.abs(e.contact_force - l.contact_force)[in_zone].max() < tol * Fmax
    # the dynamic part is resolved too: 10 N against a ripple of 1-5 kN
    assert np.ptp(e.contact_force[in_zone]) > 20 * tol * Fmax
    for key in ("wheel_displacement", "sigma_rail"):
        a, b = getattr(e, key)[in_zone], getattr(l, key)[in_zone]
        assert np.abs(a - b).max() < tol * np.abs(a).max(), key


@pytest.mark.verifies(
    section="interaction",
    claim="the exponential integrator is second order in the step; the default 5e-5 s is converged",
    reference="convergence",
    tolerance="error ratio > 3 per halving; < 2e-5 at 5e-5 s",
)
def test_exponential_integrator_time_step_convergence():
    """Second order in dt: halving the step divides the contact-force error by ~4
    (measured 3.8-4.1); at the default 5e-5 s the history is within 6e-6 of converged.
    Against a 2.5e-5 s reference the error ratios are ~(64-1)/(16-1) = 4.2 and 15/3 = 5."""
    steps = [2e-4, 1e-4, 5e-5]
    ref_dt = 2.5e-5
    ref = simulate(model(solver__time_step=ref_dt, **SHORT_PATH))
    errors = []
    for dt in steps:
        r = simulate(model(solver__time_step=dt, **SHORT_PATH))
        stride = int(round(dt / ref_dt))
        assert r.info["n_steps"] * stride == ref.info["n_steps"]  # nested grids: compare at common times
        Fr = ref.contact_force[::stride]
        errors.append(np.abs(r.contact_force - Fr).max() / Fr.max())
    assert errors[0] / errors[1] > 3.0 and errors[1] / errors[2] > 3.0
    assert errors[2] < 2e-5


@pytest.mark.verifies(
    section="interaction",
    claim="zone stresses equal the whole-track stress operators at those sections",
    reference="second implementation",
    tolerance="1e-10",
)
def test_only_the_zone_sections_are_recovered_and_match_the_whole_track_operators():
    """The stress arrays hold the zone's sleepers and bays only; at those sections they equal the
    whole-track stress operators applied to the direct solver's final state (recomputed here)."""
    from railtrack.dynamics.stresses import section_columns

    r = simulate(model(solver__method="direct", solver__time_step=5e-4))
    sleepers, bays = np.arange(5, 8), np.arange(6, 8)
    np.testing.assert_array_equal(r.sections["sleeper"], sleepers)
    np.testing.assert_array_equal(r.sections["bay"], bays)
    assert r.sigma_rail_seat.shape[1] == 3 and r.sigma_rail.shape[1] == 2
    assert r.static["sigma_sleeper_centre"].shape == r.sigma_sleeper_centre.shape
    with pytest.raises(ValueError, match="not all among the recovered"):
        section_columns(r, "sleeper", np.array([4, 5]))
    # the static influence lines of the zone against the whole-track operators on K^-1 f
    tr = r.track
    k = len(r.time) // 2
    u = tr.K_factor.solve(tr.load_vector(r.wheel_position[k], r.model.wheel.static_load))
    full = tr.section_operators["sigma_rail_seat"](u)
    np.testing.assert_allclose(r.static["sigma_rail_seat"][k], full[sleepers - 1], rtol=1e-10)
