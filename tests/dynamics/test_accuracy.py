"""A-posteriori accuracy checks (railtrack.dynamics.accuracy): each reproduces a case the guards missed."""

from __future__ import annotations

import copy

import pytest
from small_models import accuracy_run

from railtrack.dynamics.accuracy import MAX_STEP_ERROR
from railtrack.dynamics.guards import NumericalGuardError, RailtrackAccuracyWarning
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima

# 12 bays, 30 mode pairs, a short dip (0.3 m) in the zone: a run whose maxima depend on the step
SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
    "irregularity": {"kind": "sinusoidal", "amplitude": 3e-4, "wavelength": 0.3, "start": 2.2},
}


def _run(**solver):
    return accuracy_run(SMALL, **solver)


@pytest.fixture(scope="module")
def reference():
    return maxima(_run(time_step=1e-5)[0])


@pytest.mark.verifies(
    section="guards",
    claim="the step-halving estimate (run against the same run at twice the step, second order) is within a factor 2 of the error against a 25 times finer step; a step out of its regime is warned naming `solver.time_step`",
    reference="convergence study (h = 1e-5 s reference)",
    tolerance="factor 2",
)
def test_step_error_estimate_matches_the_true_error(reference):
    """At 2.5e-4 s the Richardson estimate (run against the same run at twice the step) is within a
    factor 2 of the error against a 25 times finer step, for the maximum it names."""
    result, _ = _run(time_step=2.5e-4)
    name = result.info["accuracy_step_error_response"]
    true = abs(maxima(result)[name]["value"] - reference[name]["value"]) / reference[name]["value"]
    assert true > 1e-3  # the case has a real step error
    assert true / 2 < result.info["accuracy_step_error"] < 2 * true


def test_a_step_out_of_its_regime_is_warned_naming_the_key(reference):
    result, caught = _run(time_step=5e-4)
    msg = [m for m in caught if "twice the step" in m]
    assert msg and "solver.time_step" in msg[0], caught
    # and it was wrong: sigma_B 1.4 % low against the fine step
    err = abs(maxima(result)["sigma_sleeper_centre"]["value"] / reference["sigma_sleeper_centre"]["value"] - 1)
    assert err > 0.01


def test_a_fine_step_gets_no_step_warning():
    result, caught = _run(time_step=5e-5)
    assert result.info["accuracy_step_error"] < 1e-3
    assert not [m for m in caught if "twice the step" in m or "step error" in m]


def test_lsoda_loose_atol_is_refused_naming_the_key():
    """The issue's case (rtol = atol = 1e-3: sigma_A 9.18 MPa against 2.83 on the centre point)."""
    m = copy.deepcopy(SMALL)
    m["solver"].update(integrator="lsoda", rtol=1e-3, atol=1e-3)
    with pytest.raises(NumericalGuardError, match=r"solver\.atol = 0\.001 m is .* times the static wheel displacement"):
        simulate(m)


@pytest.mark.verifies(
    section="guards",
    claim="LSODA with loose allowed tolerances is caught by the exponential integrator on the same grid; a loose `solver.atol` and a 1e15 N/m primary suspension are refused by name",
    reference="second solver",
    tolerance="1 %",
)
def test_lsoda_loose_allowed_tolerances_are_caught_by_the_second_solver():
    """rtol = 1e-3 (the bound) with atol = 1e-7 m (allowed): LSODA's maxima off by 5 % on this short path; the
    exponential integrator on the same grid catches it and the warning names the keys."""
    m = copy.deepcopy(SMALL)
    m.update(wheel={"entry_bay": 3, "exit_bay": 7}, evaluation={"first_sleeper": 4, "last_sleeper": 6})
    m["irregularity"]["start"] = 2.0
    m["solver"].update(integrator="lsoda", rtol=1e-3, atol=1e-7)
    with pytest.warns(RailtrackAccuracyWarning, match=r"LSODA left its accuracy regime; tighten solver\.rtol"):
        result = simulate(m)
    assert result.info["accuracy_lsoda_vs_exponential"] > 0.01


def test_rigid_primary_suspension_is_refused_naming_the_key():
    """The issue's case: a bogie on 1e15 N/m primary springs (0.12 steps per period of their 166 kHz mode)."""
    m = copy.deepcopy(SMALL)
    del m["irregularity"]
    m["vehicle"] = {"wheels": [{"offset": 0.0}, {"offset": 1.0}], "bogie": {"enabled": True, "primary_stiffness": 1e15}}
    m["evaluation"] = {"first_sleeper": 4, "last_sleeper": 8}
    with pytest.raises(NumericalGuardError, match=r"vehicle\.bogie\.primary_stiffness = 1e\+15 N/m"):
        simulate(m)


def test_direct_solver_step_error_is_estimated_too():
    """The direct (Newmark) solver gets the same second solution: at 2.5e-4 s on the dip its estimate bounds the
    error against 5e-5 s from above and stays below the warning threshold (measured: 0.087 % estimated,
    0.008 % true for sigma_A: conservative, no false alarm).
    On the centre-point track at 300 km/h on undamped 1e9 N/m pads it warned at 2.5e-5 s (2.4 % estimated;
    sigma_B 2.166 MPa against 2.067 at 1.25e-5 s and 2.057 modal)."""
    runs = {}
    for h in (2.5e-4, 5e-5):
        runs[h], _ = _run(method="direct", time_step=h)
    coarse, fine = runs[2.5e-4], runs[5e-5]
    name = coarse.info["accuracy_step_error_response"]
    true = abs(maxima(coarse)[name]["value"] / maxima(fine)[name]["value"] - 1)
    assert true <= coarse.info["accuracy_step_error"] < MAX_STEP_ERROR
