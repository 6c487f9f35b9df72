"""The a-posteriori step check of vehicle runs (several wheels on a bogie): the same second solution as one wheel."""

from __future__ import annotations

import pytest
from small_models import accuracy_run

from railtrack.dynamics.accuracy import MAX_BAND_CHANGE, MAX_STEP_ERROR
from railtrack.dynamics.stresses import maxima

# two wheels 1 m apart on a bogie frame, 16 bays, 40 mode pairs, a short dip (0.15 m) in the zone
BOGIE = {
    "track": {"n_bays": 16, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 4, "exit_bay": 14},
    "solver": {"n_modes": 40, "start": "rest"},
    "evaluation": {"first_sleeper": 8, "last_sleeper": 12},
    "irregularity": {"kind": "sinusoidal", "amplitude": 3e-4, "wavelength": 0.15, "start": 4.6},
    "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 1.0}], "bogie": {"enabled": True}},
}
RESPONSES = ("contact_force", "sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail")


def _run(time_step, method="modal"):
    result, caught = accuracy_run(BOGIE, time_step=time_step, method=method)
    return result, [s for s in caught if "step error" in s or "twice the step" in s]


def _true_errors(result, reference):
    got, ref = maxima(result), maxima(reference)
    return {k: abs(got[k]["value"] / ref[k]["value"] - 1.0) for k in RESPONSES}


@pytest.fixture(scope="module")
def reference():
    return _run(2.5e-5)[0]


@pytest.mark.verifies(
    section="guards",
    claim="a bogie run (two wheels, frame on primary springs) gets the second solution at twice the step: warned "
    "at 3e-4 s (estimate 0.92 %, true errors up to 1.9 %), quiet at 5e-5 s (estimate 0.13 %, true below 0.1 %)",
    reference="convergence study (h = 2.5e-5 s reference)",
    tolerance="0.5 % (MAX_STEP_ERROR)",
)
def test_a_coarse_bogie_step_is_warned_naming_the_key(reference):
    result, caught = _run(3e-4)
    assert caught and "solver.time_step" in caught[0], caught
    assert result.info["accuracy_step_error"] > MAX_STEP_ERROR
    # and the warning is right: a maximum is off by more than the threshold (sigma_A 1.9 % against 2.5e-5 s)
    assert max(_true_errors(result, reference).values()) > MAX_STEP_ERROR


def test_a_fine_bogie_step_is_quiet_and_right(reference):
    result, caught = _run(5e-5)
    assert not caught
    assert result.info["accuracy_step_error"] < MAX_STEP_ERROR / 2
    assert max(_true_errors(result, reference).values()) < MAX_STEP_ERROR / 2


def test_the_direct_vehicle_solver_is_checked_too():
    """Newmark with several wheels: at 3e-4 s the estimate is 2.4 % (sigma_B) and it warns."""
    result, caught = _run(3e-4, method="direct")
    assert caught and "solver.time_step" in caught[0], caught
    assert result.info["accuracy_step_error_response"] in RESPONSES


@pytest.mark.verifies(
    section="guards",
    claim="a bogie run on a narrow mode band (40 pairs, 485 Hz: sigma_B 2.6 % low against the direct solver) is "
    "warned naming `solver.n_modes`; on 80 pairs (0.14 % off) it is quiet",
    reference="second solver (direct, no truncation)",
    tolerance="1 % (MAX_BAND_CHANGE)",
)
def test_a_bogie_on_a_narrow_band_is_warned_and_a_wide_one_is_quiet():
    direct = maxima(accuracy_run(BOGIE, time_step=5e-5, method="direct")[0])["sigma_sleeper_centre"]["value"]
    for n_modes, warned in ((40, True), (80, False)):
        result, caught = accuracy_run(BOGIE, time_step=5e-5, n_modes=n_modes)
        band = [m for m in caught if "mode band" in m]
        assert bool(band) == warned, (n_modes, caught)
        off = abs(maxima(result)["sigma_sleeper_centre"]["value"] / direct - 1)
        assert (off > MAX_BAND_CHANGE) == warned, (n_modes, off)
        if warned:
            assert "solver.n_modes (now 40 pairs; use 60)" in band[0]
