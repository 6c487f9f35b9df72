"""The opt-in targets beyond the paper on the smoke config: speed sweep, follow-up and solver check end to end,
the 256-run alias check and the fold-over option as dry runs (job counts), the default untouched.

Runs ``snakemake -s <repo>/Snakefile --configfile config/test/smoke.yaml <extra.yaml> --directory <tmp>``; the
end-to-end targets in a copy of the session's smoke study (conftest.py), whose 17 runs the solver check reuses.
"""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pandas as pd
import pytest
import yaml
from snakemake_jobs import SMOKE, copy_study, study

from railtrack.study.design_study import read_responses

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")

BEYOND = {
    "speed_sweep": {"speeds_kmh": [30, 70, 120], "points": ["centre"]},
    # two factors given, the others at the centre: no dependency on the study (9 runs)
    "followup": {"factors": ["B", "F"], "kind": "ccd", "others": "centre", "grid": 11},
}


def run(workdir, extra, *targets, options=()):
    """``snakemake`` on the smoke config with ``extra`` merged on top (a second --configfile);
    ``result.jobs``: the job counts Snakemake planned."""
    extra_file = workdir.parent / "extra.yaml"
    extra_file.write_text(yaml.safe_dump(extra or {}))
    return study(workdir, SMOKE, extra_file, options=options, targets=targets)


@pytest.fixture(scope="module")
def beyond(smoke_run, tmp_path_factory):
    """The speed sweep, the follow-up and the solver check run in a copy of the finished smoke study."""
    work = copy_study(smoke_run[0], tmp_path_factory.mktemp("beyond") / "work")
    res = run(work, BEYOND, "speed_sweep", "followup", "solver_check")
    assert res.returncode == 0, res.stderr[-3000:]
    return work


@pytest.mark.verifies(
    section="output",
    claim="the speed sweep's sleeper-passing frequency, critical speed and time steps",
    reference="analytical (v/S, f_res S)",
    tolerance="1e-2 (step), 1e-5 (frequencies)",
)
def test_speed_sweep_table_and_figure(beyond):
    r = beyond / "results" / "speed"
    sweep = pd.read_csv(r / "sweep.csv")
    assert list(sweep.speed_kmh) == [30.0, 70.0, 120.0] and set(sweep.point) == {"centre"}
    # the sleeper-passing frequency v/S and the coupled wheel-track resonance are reported
    assert np.allclose(sweep.sleeper_passing_hz, sweep.speed_kmh / 3.6 / 0.5)
    assert sweep.f_res_sleeper_hz.between(10, 200).all()
    assert sweep.critical_speed_sleeper_kmh.iloc[0] == pytest.approx(sweep.f_res_sleeper_hz.iloc[0] * 0.5 * 3.6)
    # constant distance per step: time step x speed is the study's 1e-4 s x 100 km/h, capped at 5e-4 s
    assert np.allclose(sweep.time_step * sweep.speed_kmh, 1e-4 * 100, rtol=1e-2)
    # smooth rail: stresses and contact force stay within a few per cent of their static values
    for name in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force"):
        assert sweep[f"{name}_normalised"].between(0.9, 1.2).all(), name
    assert (r / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    model = yaml.safe_load((r / "runs" / "centre_30.yaml").read_text())
    assert model["wheel"]["speed"] == pytest.approx(30 / 3.6)


@pytest.mark.verifies(
    section="output",
    claim="the follow-up quadratic model fits and its optimum is confirmed",
    reference="convergence (R²)",
    tolerance="R² > 0.95",
)
def test_followup_quadratic_model_and_optimum(beyond):
    r = beyond / "results" / "followup"
    design = pd.read_csv(r / "design.csv", index_col="run")
    assert len(design) == 4 + 4 + 1  # face-centred CCD in B, F
    assert set(design.factors) == {"BF"}
    assert (design[list("ACDEGH")] == 0).all().all()
    assert sorted(set(design.B)) == [-1.0, 0.0, 1.0]
    coef = pd.read_csv(r / "quadratic.csv")
    terms = set(coef[coef.response == "sigma_rail"].term)
    assert terms == {"mean", "B", "F", "BF", "B^2", "F^2"}
    assert (coef.r2 > 0.95).all()
    functions = json.loads((r / "quadratic.json").read_text())
    assert functions["sigma_rail"]["function"]["representatives"]["B^2"] == "BB"
    opt = pd.read_csv(r / "optimum.csv").set_index("criterion")
    row = opt.loc["max_normalised"]
    assert -1 <= row.B <= 1 and -1 <= row.F <= 1
    # the confirmation run of the follow-up optimum went through the solver
    assert np.isfinite(row.simulated_sigma_rail) and row.simulated_sigma_rail > 0
    assert (r / "quadratic.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.verifies(
    section="output",
    claim="the solver check runs every design run with the direct solver; the contact force agrees on every run",
    reference="second solver",
    tolerance="0.5 % (0.18 % measured, smoke track)",
)
def test_solver_check_compares_every_design_run_with_the_direct_solver(beyond):
    r = beyond / "results"
    maxima = pd.read_csv(r / "solver_check" / "maxima.csv")
    responses = read_responses(sorted((r / "runs").glob("*.nc")))  # the study's runs, which the check ran
    assert set(maxima.run) == set(responses.index) and len(responses) == 17
    # the modal column is the study's own table; the direct runs are the same models with the direct solver
    for name, group in maxima.groupby("response"):
        np.testing.assert_array_equal(group.set_index("run").modal.sort_index(), responses[name].sort_index())
    model = yaml.safe_load((r / "solver_check" / "runs" / "r01.yaml").read_text())
    study_model = yaml.safe_load((r / "runs" / "r01.yaml").read_text())
    assert model["solver"]["method"] == "direct" and model["solver"]["time_step"] == 2.5e-5
    assert {k: v for k, v in model.items() if k != "solver"} == {k: v for k, v in study_model.items() if k != "solver"}
    # a second solver on every run: the contact force within 0.5 % (measured 0.18 % on the smoke track)
    force = maxima[maxima.response == "contact_force"]
    assert force.relative_difference.abs().max() < 0.005 and force.within_tolerance.all()
    conclusions = pd.read_csv(r / "solver_check" / "conclusions.csv").set_index("response")
    assert set(conclusions.index) == set(maxima.response)
    beyond_tolerance = maxima.groupby("response").within_tolerance.agg(lambda ok: int((~ok).sum()))
    assert conclusions.runs_beyond_tolerance.to_dict() == beyond_tolerance.to_dict()
    levels = pd.read_csv(r / "solver_check" / "best_levels.csv")
    assert set(levels.solver) == {"modal", "direct"} and len(levels) == 2 * levels.criterion.nunique()


def test_opt_in_targets_rerun_nothing_and_leave_the_default_study_alone(beyond, tmp_path):
    work = copy_study(beyond, tmp_path / "work")  # a dry run writes into the study (fingerprints, logs)
    res = run(work, BEYOND, "speed_sweep", "followup", "solver_check", options=["-n"])
    assert res.returncode == 0 and "Nothing to be done" in res.stdout + res.stderr
    opt_in = {"simulate_speed", "simulate_full", "followup_fit", "simulate_direct", "solver_check_tables"}
    # the default study (run before the opt-in targets, with the smoke config only): the opt-in targets and
    # their config keys changed none of its runs (the findings page, which reports their tables, is redone)
    counts = run(work, BEYOND, options=["-n"]).jobs
    assert "simulate" not in counts and "analyse" not in counts and not set(counts) & opt_in, counts
    # the default target with the opt-in keys is still the paper's study: nothing of the opt-in targets in it
    (tmp_path / "empty").mkdir()
    counts = run(tmp_path / "empty", BEYOND, options=["-n"]).jobs
    assert counts.get("simulate") == 17 and counts.get("analyse") == 1, counts
    assert not set(counts) & opt_in, counts


def test_the_solver_check_runs_the_study_runs_it_compares_with(tmp_path):
    """From an empty directory the solver check plans the study's own 17 runs (results/runs, the jobs of the
    default target) beside its 17 direct ones: the modal column is the study's, not a copy."""
    (tmp_path / "work").mkdir()
    res = run(tmp_path / "work", BEYOND, "solver_check", options=["-n"])
    assert res.returncode == 0, res.stderr[-2000:]
    counts = res.jobs
    assert counts.get("simulate") == 17 and counts.get("simulate_direct") == 17, counts
    assert "analyse" not in counts, counts  # the check compares the runs' maxima itself


def test_alias_check_dry_run_runs_the_full_factorial_reusing_the_design(tmp_path):
    (tmp_path / "work").mkdir()
    res = run(tmp_path / "work", {}, "alias_check", options=["-n"])
    assert res.returncode == 0, res.stderr[-2000:]
    counts = res.jobs
    # 2^8 = 256 points: the 16 of the smoke design from results/runs, 240 new ones
    assert counts.get("simulate") == 16 and counts.get("simulate_full") == 240
    assert counts.get("full_responses") == 1 and counts.get("alias_check_tables") == 1
    res = run(tmp_path / "work", {"alias_check": {"reuse_study_runs": False}}, "alias_check", options=["-n"])
    counts = res.jobs
    assert counts.get("simulate_full") == 256 and "simulate" not in counts


def test_fold_over_option_doubles_the_design(tmp_path):
    (tmp_path / "work").mkdir()
    for fold in ("full", "E"):
        res = run(
            tmp_path / "work",
            {"design": {"generators": ["E=BCD", "F=ACD", "G=ABC", "H=ABD"], "fold_over": fold}},
            options=["-n"],
        )
        assert res.returncode == 0, res.stderr[-2000:]
        counts = res.jobs
        assert counts.get("simulate") == 32 + 1, (fold, counts)  # 16 runs + their mirror images + centre
    res = run(tmp_path / "work", {"design": {"fold_over": "Z"}}, options=["-n"])
    assert res.returncode != 0 and "Z" in res.stdout + res.stderr


def test_speed_sweep_best_and_worst_points_run_the_study_first(tmp_path):
    (tmp_path / "work").mkdir()
    res = run(
        tmp_path / "work",
        {"speed_sweep": {"speeds_kmh": [50], "points": ["centre", "best", "worst"]}},
        "speed_sweep",
        options=["-n"],
    )
    assert res.returncode == 0, res.stderr[-2000:]
    counts = res.jobs
    # the study (16 + 1 runs and its optimum with one confirmation run per criterion), then the checkpoint of both points
    assert counts.get("simulate") == 17 and counts.get("confirm") == 4 and counts.get("speed_points") == 1
