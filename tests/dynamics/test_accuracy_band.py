"""The a-posteriori mode-band check (railtrack.dynamics.accuracy.check_mode_band): the run again on a reduced band."""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

from railtrack.dynamics.accuracy import MAX_BAND_CHANGE
from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima

# 12 bays on a soft centre (the study's r06-like corner: ballast 1e7 N/m^2 at the centre, 8e7 at the ends)
SOFT_CENTRE = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}, "ballast": {"stiffness_centre": 1e7, "stiffness_end": 8e7}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"start": "rest", "time_step": 5e-5},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def _run(**solver):
    m = copy.deepcopy(SOFT_CENTRE)
    m["solver"].update(solver)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(m)
    return result, [str(w.message) for w in caught if issubclass(w.category, RailtrackAccuracyWarning)]


@pytest.fixture(scope="module")
def direct():
    """The direct solver: the full finite-element model, no mode band to truncate."""
    return maxima(_run(method="direct")[0])["sigma_sleeper_centre"]["value"]


@pytest.mark.verifies(
    section="guards",
    claim="the mode-band check (the run again on the modes below 0.75 of the band's top) warns naming "
    "`solver.n_modes` where sigma_B is off by 1 % against the direct solver (40 pairs on a soft centre) and "
    "stays quiet at 80 pairs (0.45 % off)",
    reference="second solver (direct, no truncation)",
    tolerance="1 % (MAX_BAND_CHANGE)",
)
def test_a_truncated_band_is_warned_naming_the_key(direct):
    result, caught = _run(n_modes=40)
    msg = [m for m in caught if "mode band" in m]
    assert msg and "solver.n_modes" in msg[0] and "use 60" in msg[0], caught
    assert result.info["accuracy_band_change"] > MAX_BAND_CHANGE
    # and it was wrong: sigma_B 1.05 % off against the untruncated direct solver
    assert abs(maxima(result)["sigma_sleeper_centre"]["value"] / direct - 1) > MAX_BAND_CHANGE


def test_a_wide_band_is_quiet(direct):
    result, caught = _run(n_modes=80)
    assert not [m for m in caught if "mode band" in m], caught
    assert result.info["accuracy_band_change"] < MAX_BAND_CHANGE
    assert abs(maxima(result)["sigma_sleeper_centre"]["value"] / direct - 1) < MAX_BAND_CHANGE


def test_the_check_leaves_the_run_untouched():
    """The reduced band runs on a copy of the solver: the run's histories are those of a run without the check."""
    from railtrack.dynamics import solvers

    result, _ = _run(n_modes=40)
    original = solvers.SecondSolution.check_accuracy
    try:
        solvers.SecondSolution.check_accuracy = lambda self, res: {}
        plain, _ = _run(n_modes=40)
    finally:
        solvers.SecondSolution.check_accuracy = original
    for name in ("contact_force", "wheel_displacement"):
        np.testing.assert_array_equal(getattr(result, name), getattr(plain, name))
    for name, arr in plain.histories.items():
        np.testing.assert_array_equal(result.histories[name], arr)
