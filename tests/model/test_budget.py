"""Sizes checked before allocation (railtrack.model.budget): the issue's cases refused quickly, by name."""

from __future__ import annotations

import copy
import time
from pathlib import Path

import pytest
from short_tracks import with_settings

from railtrack.dynamics.run import simulate
from railtrack.errors import ModelError
from railtrack.io.modelfile import read_yaml
from railtrack.model import budget
from railtrack.model.typed import parse_model

CENTRE = read_yaml(Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml")


def _with(**keys):
    return with_settings(copy.deepcopy(CENTRE), keys)


@pytest.fixture
def sixteen_gb(monkeypatch):
    """A 16 GB machine with 8 GB free, whatever this one has."""
    monkeypatch.setattr(budget, "machine_memory", lambda: (16e9, 8e9))


@pytest.mark.parametrize(
    "keys, named",
    [
        ({"solver__time_step": 1e-9}, "solver.time_step = 1e-09 s"),
        ({"track__rail__elements_per_bay": 100000}, "track.rail.elements_per_bay = 100000"),
        ({"track__n_bays": 5000, "solver__n_modes": 4000}, "solver.n_modes = 4000"),
        ({"track__n_bays": 1000000}, "track.n_bays = 1000000"),
    ],
)
def test_runs_that_cannot_fit_are_refused_before_allocation(sixteen_gb, keys, named):
    t0 = time.process_time()
    with pytest.raises(ModelError, match="this run needs about .* GB, more than the machine's 16 GB") as exc:
        simulate(_with(**keys))
    assert named in str(exc.value)
    assert time.process_time() - t0 < 5.0  # refused from the keys, not after assembling (CPU time, not wall)


def test_estimate_of_the_centre_point_is_close_to_its_sizes():
    """DOFs within 1 % of the assembled track (1188), the steps exact, memory within the measured factor."""
    e = budget.estimate(parse_model(CENTRE))
    assert abs(e["n_dof"] - 1188) / 1188 < 0.01
    assert e["n_steps"] == 9721
    assert 5e6 < e["memory"] < 2e8  # measured peak RSS 105 MB, of which about 90 MB the interpreter


def test_a_long_run_is_warned_about_with_the_estimate(sixteen_gb):
    m = parse_model(_with(solver__time_step=1e-7))
    with pytest.warns(budget.RailtrackCostWarning, match=r"this run will take about .* s .*solver\.time_step = 1e-07"):
        budget.check_budget(m)


def test_the_default_run_passes_silently(sixteen_gb, recwarn):
    budget.check_budget(parse_model(CENTRE))
    assert not [w for w in recwarn if issubclass(w.category, budget.RailtrackCostWarning)]


def test_a_periodic_run_is_estimated_as_one_and_not_as_a_time_domain_run(sixteen_gb):
    """The periodic steady state has no steps or modes: a slow wheel (v -> 0, its verification regime) is no
    cost, and a window that cannot fit is refused naming its keys (tester's cases, 2026-12-20)."""
    import warnings

    slow = parse_model(_with(solver__method="periodic", wheel__speed=1e-6))
    with warnings.catch_warnings():
        warnings.simplefilter("error", budget.RailtrackCostWarning)
        budget.check_budget(slow)  # the time-domain estimate asked for 2.98e5 GB here
    assert budget.estimate(slow)["memory"] < 2e8
    huge = _with(solver__method="periodic", solver__periodic_samples=1024, solver__periodic_bays=1024)
    with pytest.raises(ModelError, match=r"more than the machine's 16 GB: .*solver\.periodic_bays = 1024"):
        simulate(huge)
