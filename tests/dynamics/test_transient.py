"""Start-up transient, steadiness flags, rigid contact on a Timoshenko rail, residual-term warning.

- the zone maxima do not depend on the run-in: doubling it (load ramp and distance to the zone)
  changes sigma_A, sigma_B, sigma_C and the contact force by < 0.3 % on the study's centre point
  and on its lowest-damping corner (c_pad and c_ball low); measured <= 0.06 %;
- the paper's start (static deflection, wheel at rest, zone six bays after it) is flagged as
  transient at the low-damping corner, a zone reaching the free end as an edge effect;
- rigid contact with a Timoshenko rail converges in the mode count, and agrees with Hertz;
- solver.residual = false warns with the kept modes' share of the static stresses.
"""

import copy
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.path import load_ramp
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.model.parameters import set_value
from railtrack.study import models as study

ROOT = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
KEYS = ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force")
LOW_DAMPING = {"E": -1, "H": -1}  # c_pad and c_ball low, every other factor at its centre
# the design corner r16 (A+ B+ C+ D+ E- F+ G+ H-): c_pad and c_ball low, and with S = 0.58 m the sleeper
# passing (48 Hz) closest to the wheel-on-track resonance: the slowest-decaying start-up of the study
LOW_DAMPING_CORNER = {"A": 1, "B": 1, "C": 1, "D": 1, "E": -1, "F": 1, "G": 1, "H": -1}


def _with(model, **keys):
    m = copy.deepcopy(model)
    for key, value in keys.items():
        m = set_value(m, key.replace("__", "."), value)
    return m


def doubled_run_in(model):
    """The same track and zone length with the load ramp and the run-in to the zone doubled."""
    s, e, w = model["solver"], model["evaluation"], model["wheel"]
    run_in = e["first_sleeper"] - w["entry_bay"]
    shift = int(run_in)
    n = model["track"]["n_bays"] + shift
    return _with(
        model,
        solver__ramp_length=2 * s["ramp_length"],
        track__n_bays=n,
        wheel__exit_bay=w["exit_bay"] + shift,
        evaluation__first_sleeper=e["first_sleeper"] + shift,
        evaluation__last_sleeper=e["last_sleeper"] + shift,
        solver__n_modes=int(round(s["n_modes"] * n / model["track"]["n_bays"])),
    )  # same frequency coverage


@pytest.mark.verifies(
    section="start",
    claim="the load ramp rises smoothly from 0 to 1, symmetric",
    reference="analytical",
    tolerance="slope < 1e-4 at the ends",
)
def test_load_ramp_is_smooth_and_complete():
    d = np.linspace(-1.0, 5.0, 601)
    s = load_ramp(d, 4.0)
    assert s[0] == 0.0 and s[-1] == 1.0 and np.all(np.diff(s) >= 0)
    assert load_ramp(2.0, 4.0) == pytest.approx(0.5)  # symmetric about the middle
    # the rate is a Blackman window: zero with its slope at both ends
    rate = np.gradient(s, d)
    assert rate[d <= 0.02].max() < 1e-4 and rate[(d >= 3.98)].max() < 1e-4
    assert np.all(load_ramp(d, 0.0) == 1.0)


@pytest.mark.parametrize("point", [{}, LOW_DAMPING_CORNER], ids=["centre", "low-damping-corner"])
@pytest.mark.verifies(
    section="start",
    claim="the zone maxima do not depend on the run-in length (centre and low-damping corner)",
    reference="convergence (doubled run-in)",
    tolerance="0.3 %",
)
def test_maxima_independent_of_the_run_in(point):
    base = study.model_at(CONFIG, point)
    r1, r2 = simulate(base), simulate(doubled_run_in(base))
    m1, m2 = maxima(r1), maxima(r2)
    for key in KEYS:
        assert abs(m1[key]["value"] / m2[key]["value"] - 1.0) < 0.003, key
    if not point:  # the centre is steady to 0.1 %; the corner's sigma_C carries a 0.1-0.2 % edge flag
        assert r1.info["steady"] and r2.info["steady"], (r1.info["steady_flags"], r2.info["steady_flags"])


@pytest.mark.verifies(
    section="start",
    claim="the paper's start (at rest, zone 8–18) is flagged as transient",
    reference="steadiness criterion",
    tolerance="half difference > 0.5 %",
)
def test_papers_start_is_flagged_as_transient():
    """Static start, wheel at rest, zone sleepers 8-18: the wheel-on-track mode has not decayed."""
    m = _with(
        study.model_at(CONFIG, LOW_DAMPING),
        solver__start="rest",
        wheel__exit_bay=22.0,
        evaluation__first_sleeper=8,
        evaluation__last_sleeper=18,
    )
    with pytest.warns(RailtrackAccuracyWarning, match="not steady"):
        r = simulate(m)
    assert not r.info["steady"] and "contact_force:transient" in r.info["steady_flags"]
    assert r.info["steady_contact_force_half_difference"] > 0.005  # measured 1.2 %


@pytest.mark.verifies(
    section="start",
    claim="a zone next to the free end is flagged as edge",
    reference="steadiness criterion",
    tolerance="excess > 0.2 %",
)
def test_zone_at_the_free_end_is_flagged_as_edge():
    # sleeper 32, four bays from the free end at 36, carries about 0.6 % more than the uniform track
    m = _with(study.model_at(CONFIG, {}), wheel__exit_bay=34.0, evaluation__last_sleeper=32)
    with pytest.warns(RailtrackAccuracyWarning, match="not steady"):
        r = simulate(m)
    assert "sigma_rail_seat:edge" in r.info["steady_flags"]
    assert r.info["steady_sigma_rail_seat_edge_excess"] > 0.002


# the mode counts of the paper's method (25 pairs) and above it on a 25-bay track (the paper's length),
# with the load ramp of 8 bays and the zone at sleepers 12-19
SHORT_RAMP = dict(
    track__n_bays=25,
    solver__ramp_length=8.0,
    wheel__exit_bay=21.0,
    evaluation__first_sleeper=12,
    evaluation__last_sleeper=19,
)


@pytest.fixture(scope="module")
def rigid_runs():
    hertz = _with(study.model_at(CONFIG, {}), **SHORT_RAMP)
    base = _with(hertz, wheel__contact="rigid")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)  # 25 pairs: sigma_B's sections differ by 0.1-0.2 %
        runs = {n: maxima(simulate(_with(base, solver__n_modes=n))) for n in (25, 80, 160)}
    runs["hertz"] = maxima(simulate(_with(hertz, solver__n_modes=80)))
    runs["base"] = base
    return runs


@pytest.mark.verifies(
    section="start",
    claim="rigid contact on the Timoshenko rail converges in the number of modes (25 / 80 / 160 pairs); 200 pairs are refused as unstable",
    reference="convergence",
    tolerance="σA, σC 0.5 %, σB 1.5 %; F 0.5 % (25), 2 % (160)",
)
def test_rigid_contact_timoshenko_converges_in_modes(rigid_runs):
    """Rigid contact on the Timoshenko rail, 25 / 80 / 160 pairs (measured on the default track with the Sh1
    sleeper: 160 pairs sigma_A 2.830, sigma_B 1.605, sigma_C 40.30 MPa, force 102.0 kN). The stresses converge; the
    force's peak grows slowly with the mode count: a short spike after each pad kink that the high modes resolve.
    At 200 pairs (3.7 kHz) the wheel held rigidly on the residual flexibility makes the coupled model unstable
    (the measured spike sharpened as the step shrank): the guard refuses it."""
    ref = rigid_runs[80]
    for n in (25, 160):
        for key, tol in (("sigma_rail_seat", 0.005), ("sigma_rail", 0.005), ("sigma_sleeper_centre", 0.015)):
            assert abs(rigid_runs[n][key]["value"] / ref[key]["value"] - 1) < tol, (n, key)
    assert abs(rigid_runs[25]["contact_force"]["value"] / ref["contact_force"]["value"] - 1) < 0.005
    assert abs(rigid_runs[160]["contact_force"]["value"] / ref["contact_force"]["value"] - 1) < 0.02
    from railtrack.dynamics.guards import NumericalGuardError

    with pytest.raises(NumericalGuardError, match="unstable"):
        simulate(_with(rigid_runs["base"], solver__n_modes=200))


@pytest.mark.verifies(
    section="start",
    claim="rigid against Hertz contact at 80 pairs",
    reference="second contact law",
    tolerance="1.2 % (≤ 0.95 % measured)",
)
def test_rigid_against_hertz(rigid_runs):
    """Measured at 80 pairs: sigma_A +0.23 %, sigma_B +0.95 %, sigma_C -0.15 %, force +0.17 %."""
    for key in KEYS:
        assert abs(rigid_runs[80][key]["value"] / rigid_runs["hertz"][key]["value"] - 1) < 0.012, key


@pytest.mark.verifies(
    section="start",
    claim="rigid contact: LSODA against the exponential integrator",
    reference="second solver",
    tolerance="0.1 %",
)
def test_rigid_lsoda_matches_exponential():
    m = _with(
        study.model_at(CONFIG, {}),
        wheel__contact="rigid",
        solver__n_modes=25,
        solver__ramp_length=8.0,
        track__n_bays=16,
        wheel__exit_bay=13.0,
        evaluation__first_sleeper=11,
        evaluation__last_sleeper=12,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)  # a two-sleeper zone: the edge flag is expected
        a = maxima(simulate(m))
        b = maxima(simulate(_with(m, solver__integrator="lsoda")))
    for key in KEYS:
        assert abs(a[key]["value"] / b[key]["value"] - 1) < 1e-3, key


def test_rigid_timoshenko_without_residual_or_direct_is_refused():
    from railtrack.errors import ModelError
    from railtrack.model.parameters import validate_model

    with pytest.raises(ModelError, match="solver.residual = true"):
        study.model_at(_with_config(wheel_contact="rigid", residual=False), {})
    with pytest.raises(ModelError, match="solver.method = modal"):
        validate_model({"wheel": {"contact": "rigid"}, "solver": {"method": "direct"}})
    # Euler-Bernoulli: the paper's eq. 6 in both solvers
    validate_model(
        {
            "wheel": {"contact": "rigid"},
            "solver": {"method": "direct"},
            "track": {"rail": {"theory": "euler-bernoulli"}},
        }
    )


def _with_config(wheel_contact, residual):
    cfg = copy.deepcopy(CONFIG)
    cfg["base_model"].setdefault("wheel", {})["contact"] = wheel_contact
    cfg["base_model"].setdefault("solver", {})["residual"] = residual
    return cfg


@pytest.mark.verifies(
    section="start",
    claim="`solver.residual: false` warns with the bias it names",
    reference="analytical (static ratio of kept modes)",
    tolerance="8 %",
)
def test_no_residual_warns_with_the_bias():
    m = _with(study.model_at(CONFIG, {}), solver__residual=False)
    with pytest.warns(RailtrackAccuracyWarning, match="solver.residual = false"):
        r = simulate(m)
    mx = maxima(r)
    # the ratio named in the warning predicts the dynamic bias: measured 1.25 vs 1.30 (sigma_A),
    # 2.29 vs 2.41 (sigma_B), 0.50 vs 0.50 (sigma_C)
    for key in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"):
        ratio = r.info[f"truncation_static_ratio_{key}"]
        assert abs(ratio - 1.0) > 0.2, key
        assert mx[key]["normalised"] == pytest.approx(ratio, rel=0.08), key


@pytest.mark.parametrize("start", ["moving", "ramp"])
@pytest.mark.verifies(
    section="start",
    claim="the moving and ramp starts agree between the modal and the direct solver",
    reference="second solver",
    tolerance="1 % of F₀",
)
def test_start_options_agree_between_modal_and_direct(start):
    """The quasi-steady and the ramp start, implemented separately in both solvers, give the same run."""
    m = {
        "track": {"n_bays": 12},
        "wheel": {"entry_bay": 2.0, "exit_bay": 9.0},
        "solver": {"start": start, "ramp_length": 3.0, "n_modes": 60},
        "evaluation": {"first_sleeper": 6, "last_sleeper": 8},
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)  # a short zone: steadiness flags expected
        modal, direct = simulate(m), simulate(_with(m, solver__method="direct"))
    F0 = 99e3
    assert np.abs(modal.contact_force - direct.contact_force).max() < 0.01 * F0
    if start == "moving":
        # the quasi-steady start excites the wheel-on-track mode less than the start from rest: the force's
        # largest deviation from F0 over the first two bays (measured 4.7 kN against 7.1 kN; the rest of the
        # transient is the sleeper-passing response building up from zero, which only the ramp avoids)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RailtrackAccuracyWarning)
            rest = simulate(_with(m, solver__start="rest"))
        first = modal.wheel_position < 4.0 * 0.5
        dev_moving = np.abs(modal.contact_force[first] - F0).max()
        dev_rest = np.abs(rest.contact_force[first] - F0).max()
        assert dev_moving < 0.75 * dev_rest
