"""The opt-in targets' options are refused when the config is read, at the limits the jobs themselves apply
(railtrack.study.config_checks): each bound is the job's guard or budget, not a second copy of it."""

from __future__ import annotations

import copy
import re
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from railtrack.doe import optimise
from railtrack.doe.empirical import EmpiricalFunction
from railtrack.doe.response_surface import MAX_GRID_POINTS, max_grid
from railtrack.dynamics import guards
from railtrack.dynamics.contact import contact_stiffness
from railtrack.errors import ModelError
from railtrack.io.studyconfig import load_study_config
from railtrack.model.budget import estimate, machine_memory
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.study import config_checks
from railtrack.study.config_keys import with_defaults
from railtrack.study.models import run_models
from railtrack.study.solver_check import direct_model

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def study():
    config = with_defaults(load_study_config([ROOT / "config" / "config.yaml"]))
    return config, run_models(config)


def _with(config, section, key, value):
    out = copy.deepcopy(config)
    out[section][key] = value
    return out


def test_the_default_options_pass(study):
    config, models = study
    config_checks.check_late_options(config, models)


def test_a_solver_check_step_beyond_the_memory_budget_is_refused_and_the_step_it_names_fits(study):
    config, models = study
    with pytest.raises(ModelError, match=r"solver_check.time_step = 1e-12 s: .* GB, more than the machine's") as exc:
        config_checks.check_solver_check(_with(config, "solver_check", "time_step", 1.0e-12), models)
    allowed = float(re.search(r"a step of about ([0-9.e+-]+) s or more", str(exc.value)).group(1))
    total, _ = machine_memory()
    for run, m in models.items():  # the job's own budget (model.budget.estimate) accepts the step it names
        assert estimate(parse_model(direct_model(m, 1.5 * allowed)))["memory"] <= total, run
    config_checks.check_solver_check(_with(config, "solver_check", "time_step", 1.5 * allowed), models)


def test_a_followup_grid_beyond_the_search_budget_is_refused_as_the_search_refuses_it(study):
    config, _ = study
    k = config["followup"]["n_factors"]
    config_checks.check_followup(_with(config, "followup", "grid", max_grid(k)))
    with pytest.raises(ModelError, match=rf"followup.grid = {max_grid(k) + 1}: .* allowed for {k} factors: 3 .. "):
        config_checks.check_followup(_with(config, "followup", "grid", max_grid(k) + 1))
    assert max_grid(k) ** k <= MAX_GRID_POINTS < (max_grid(k) + 1) ** k
    # the job's search (doe.optimise) refuses the same grid before it evaluates anything
    letters = tuple("ABCDEF"[:k])
    f = EmpiricalFunction("linear", 1.0, {"A": 0.1}, {"A": "A"}, letters)
    with pytest.raises(ValueError, match="too large"):
        optimise({"y": f}, letters, grid=max_grid(k) + 1)


def test_the_letters_of_the_followup_set_k(study):
    config, _ = study
    cfg = _with(config, "followup", "factors", ["A", "B"])
    config_checks.check_followup(_with(cfg, "followup", "grid", max_grid(2)))
    with pytest.raises(ModelError, match="over 2 factors"):
        config_checks.check_followup(_with(cfg, "followup", "grid", max_grid(2) + 1))


def test_a_speed_sweep_cap_beyond_the_contact_period_rule_is_refused_at_the_guards_limit(study):
    config, models = study
    with pytest.raises(ModelError, match=r"speed_sweep.max_time_step = 1 s: .* allowed: at most") as exc:
        config_checks.check_speed_sweep(_with(config, "speed_sweep", "max_time_step", 1.0), models)
    limit = float(re.search(r"allowed: at most ([0-9.e+-]+) s", str(exc.value)).group(1))
    config_checks.check_speed_sweep(_with(config, "speed_sweep", "max_time_step", 0.99 * limit), models)
    # the guard of the run itself (guards.check_step_accuracy): silent at the limit, warns just beyond it
    slowest = min(config["speed_sweep"]["speeds_kmh"]) / 3.6
    model = parse_model(set_value(models["c1"], "wheel.speed", slowest))
    k = contact_stiffness(model.wheel)
    for step, warns in ((0.99 * limit, False), (1.05 * limit, True)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            guards.check_step_accuracy(model, SimpleNamespace(dt=step, speed=slowest), k, {})
        assert any("wheel-on-contact" in str(w.message) for w in caught) == warns, step
    # without constant_step_length the cap is not used
    free = _with(_with(config, "speed_sweep", "max_time_step", 1.0), "speed_sweep", "constant_step_length", False)
    config_checks.check_speed_sweep(free, models)


def test_a_study_profile_is_taken_relative_to_its_config_file_and_a_bad_one_named_by_its_key(tmp_path, study):
    config, _ = study
    (tmp_path / "p.csv").write_text("0,0\n5,1e-4\n20,0\n")
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"base_model": {"irregularity": {"kind": "profile", "file": "p.csv"}}}))
    merged = load_study_config([ROOT / "config" / "config.yaml", cfg])
    assert merged["base_model"]["irregularity"]["file"] == str(tmp_path / "p.csv")
    config_checks.check_profile(merged)
    samples = parse_model(set_value({}, "irregularity", merged["base_model"]["irregularity"])).irregularity.samples
    np.testing.assert_array_equal(samples, [[0, 0], [5, 1e-4], [20, 0]])
    (tmp_path / "p.csv").unlink()
    with pytest.raises(ModelError, match=r"base_model.irregularity.file .*p.csv.* does not exist; allowed: a CSV"):
        config_checks.check_profile(merged)
