"""The a-posteriori mode-band checks (railtrack.dynamics.accuracy.check_mode_band): the modes beyond the band, the top of the band."""

from __future__ import annotations

import numpy as np
import pytest
from small_models import accuracy_run

from railtrack.dynamics.accuracy import MAX_BAND_CHANGE
from railtrack.dynamics.stresses import maxima

# 12 bays on a soft centre (the study's r06-like corner: ballast 1e7 N/m^2 at the centre, 8e7 at the ends)
SOFT_CENTRE = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}, "ballast": {"stiffness_centre": 1e7, "stiffness_end": 8e7}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"start": "rest", "time_step": 5e-5},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def _run(**solver):
    return accuracy_run(SOFT_CENTRE, **solver)


@pytest.fixture(scope="module")
def direct():
    """The direct solver: the full finite-element model, no mode band to truncate."""
    return maxima(_run(method="direct")[0])["sigma_sleeper_centre"]["value"]


@pytest.mark.verifies(
    section="guards",
    claim="the mode-band checks warn naming `solver.n_modes` where sigma_B is off by more than 1 % against the "
    "direct solver on a soft centre (30 pairs: 1.3 % off, the modes beyond the band 2.5 %; 40 pairs: 1.05 % off, "
    "the top of the band 3.3 %) and stay quiet at 80 pairs (0.45 % off; 0.38 % and 0.44 %)",
    reference="second solver (direct, no truncation)",
    tolerance="1 % (MAX_BAND_CHANGE)",
)
@pytest.mark.parametrize(("n_modes", "which"), [(30, "the modes beyond it"), (40, "dropping its top")])
def test_a_truncated_band_is_warned_naming_the_key(direct, n_modes, which):
    result, caught = _run(n_modes=n_modes)
    msg = [m for m in caught if "mode band" in m and which in m]
    assert msg and f"solver.n_modes (now {n_modes} pairs; use {int(1.5 * n_modes)})" in msg[0], caught
    # and it was wrong: sigma_B more than 1 % off against the untruncated direct solver
    assert abs(maxima(result)["sigma_sleeper_centre"]["value"] / direct - 1) > MAX_BAND_CHANGE


def test_a_wide_band_is_quiet(direct):
    result, caught = _run(n_modes=80)
    assert not [m for m in caught if "mode band" in m], caught
    assert result.info["accuracy_beyond_band_change"] < MAX_BAND_CHANGE
    assert result.info["accuracy_band_top_change"] < MAX_BAND_CHANGE
    assert abs(maxima(result)["sigma_sleeper_centre"]["value"] / direct - 1) < MAX_BAND_CHANGE


def test_the_check_leaves_the_run_untouched():
    """The checks run on a copy of the solver: the run's histories are those of a run without them."""
    from railtrack.dynamics import solvers

    result, _ = _run(n_modes=40)
    assert "accuracy_band_top_change" in result.info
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


@pytest.mark.verifies(
    section="guards",
    claim="the response of the modes beyond the band (next two terms of their receptance, K^-1 C K^-1 and "
    "K^-1 M K^-1 - K^-1 C K^-1 C K^-1 less the kept modes' share) added to 30 pairs' sigma_A history brings its "
    "maximum from 0.38 % to within 0.1 % of the direct solver",
    reference="second solver (direct, no truncation)",
    tolerance="0.1 %",
)
def test_the_modes_beyond_the_band_are_estimated_right():
    from railtrack.dynamics import accuracy, solvers
    from railtrack.dynamics.stresses import zone, zone_histories

    seen = {}
    original = solvers.SecondSolution.check_accuracy
    try:
        solvers.SecondSolution.check_accuracy = lambda self, res: (
            seen.update(beyond=accuracy.beyond_band_stresses(self, res)) or {}
        )
        result, _ = _run(n_modes=30)
    finally:
        solvers.SecondSolution.check_accuracy = original
    direct = maxima(_run(method="direct")[0])["sigma_rail_seat"]["value"]
    _, _, in_zone = zone(result)
    _, sigma = zone_histories(result)["sigma_rail_seat"]
    extra = seen["beyond"]["sigma_rail_seat"]  # the zone's sleepers, as the run's histories
    plain, corrected = sigma[in_zone].max(), (sigma + extra)[in_zone].max()
    assert abs(plain / direct - 1) > 3e-3  # the 30 pairs' error
    assert abs(corrected / direct - 1) < 1e-3


@pytest.mark.verifies(
    section="guards",
    claim="a reduced band whose coupled wheel-track model is unstable is not run: the top-of-band check reports "
    "'not checked' with the step guard's reason, and no warning (r28 of the default design: the band to 515 Hz is "
    "unstable with the 135 Hz wheel-on-contact resonance; unguarded its run gave sigma_B 47 times the run's)",
    reference="the run's own step guard",
    tolerance="exact",
)
def test_an_unstable_reduced_band_is_not_reported_as_a_band_change():
    import math
    import warnings
    from pathlib import Path

    import yaml

    from railtrack.dynamics.run import simulate
    from railtrack.study.models import run_models

    config = yaml.safe_load((Path(__file__).parents[2] / "config" / "config.yaml").read_text())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(run_models(config)["r28"])
    info = result.info
    assert math.isnan(info["accuracy_band_top_change"])
    assert info["accuracy_band_top_change_response"].startswith("not checked: the band to")
    assert "unstable" in info["accuracy_band_top_change_response"]
    assert not [w for w in caught if "dropping its top" in str(w.message)]
    assert info["accuracy_beyond_band_change"] > MAX_BAND_CHANGE  # the other check still speaks (2.3 %)
