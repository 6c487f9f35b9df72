"""The sub-studies (paper, bogie, paper_hybrid) as Snakemake modules of the workflow: one DAG, every run its own job,
outputs under results/NAME/ (not results/NAME/results/); the study config read with the YAML 1.2 rule.

Dry runs (``-n``): the job counts are Snakemake's own plan (snakemake_jobs.py); one dry run plans the three
sub-studies together and one Snakemake run writes both sub-studies' centre-run model files (the paper's and
the hybrid's), shared by the tests of this module.
"""

from __future__ import annotations

import importlib.util

import pytest
import yaml
from snakemake_jobs import SMOKE, study

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")


@pytest.fixture(scope="module")
def substudy_plan(tmp_path_factory):
    """One dry run of the sub-studies paper, bogie and paper_hybrid in an empty directory."""
    res = study(tmp_path_factory.mktemp("plan"), options=["-n"], targets=["paper", "bogie", "paper_hybrid"])
    assert res.returncode == 0, res.stderr[-2000:]
    return res


@pytest.fixture(scope="module")
def substudy_centre_runs(tmp_path_factory):
    """The centre run c1 of the paper and of the paper_hybrid sub-study, each by its own simulate rule, in
    an empty directory (one Snakemake run)."""
    work = tmp_path_factory.mktemp("substudies")
    targets = ["results/paper/runs/c1.yaml", "results/paper_hybrid/runs/c1.yaml"]
    res = study(work, targets=targets, options=["--allowed-rules", "paper_simulate", "paper_hybrid_simulate"])
    assert res.returncode == 0, res.stderr[-3000:]
    return work


def test_paper_and_bogie_show_every_run_in_one_dry_run(substudy_plan):
    res = substudy_plan
    jobs = res.jobs
    n_runs = 17  # the smoke design: 16 runs and the centre run
    assert jobs["paper_simulate"] == n_runs and jobs["bogie_simulate"] == n_runs, jobs
    assert jobs["paper_findings"] == 1 and jobs["bogie_verification"] == 1, jobs
    assert "simulate" not in jobs  # the default study is not part of the sub-studies
    out = res.stdout + res.stderr
    assert "results/paper/runs/r01.nc" in out and "results/bogie/findings.md" in out
    assert "results/paper/results" not in out and "logs/paper/simulate/r01.log" in out


def test_a_substudy_run_gets_the_substudy_model(substudy_centre_runs):
    """The paper sub-study's run models carry config/paper.yaml (25 bays, rigid contact) on top of the study."""
    work = substudy_centre_runs
    model = yaml.safe_load((work / "results" / "paper" / "runs" / "c1.yaml").read_text())
    assert model["track"]["n_bays"] == 25 and model["wheel"]["contact"] == "rigid"
    assert not (work / "results" / "runs").exists()


def test_the_paper_hybrid_substudy_gets_both_configfiles(substudy_plan, substudy_centre_runs):
    """paper_hybrid is config/paper.yaml, then config/paper_hybrid.yaml: the paper's track and the seed's hybrid
    (residual terms out of the interaction, Hertz contact), its runs and confirmation runs under results/paper_hybrid/."""
    jobs = substudy_plan.jobs
    assert jobs["paper_hybrid_simulate"] == 17 and jobs["paper_hybrid_confirm"] == 4, jobs
    model = yaml.safe_load((substudy_centre_runs / "results" / "paper_hybrid" / "runs" / "c1.yaml").read_text())
    assert model["track"]["n_bays"] == 25 and model["wheel"]["contact"] == "hertz"
    assert model["solver"]["residual_interaction"] is False


def test_study_config_numbers_follow_yaml_1_2_in_files_and_overrides(tmp_path):
    """2.5e8 is a number in a configfile (Snakemake's YAML 1.1 loader makes it a string) and in a nested
    --config override; a misspelt key gets "did you mean"."""
    extra = tmp_path / "extra.yaml"
    extra.write_text("factors:\n  D: {high: 2.5e8}\n")
    res = study(tmp_path / "w", SMOKE, extra, options=["-n", "--config", "base_model={track: {n_bays: 12}}"])
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.jobs["simulate"] == 17
    typo = tmp_path / "typo.yaml"
    typo.write_text("design:\n  generator: [F=ABC]\n")
    res = study(tmp_path / "w", SMOKE, typo, options=["-n"])
    assert res.returncode != 0
    assert "config key design.generator is not known; did you mean design.generators?" in res.stdout + res.stderr


def test_the_default_target_lists_what_study_targets_gives(smoke_run):
    res = smoke_run[1]  # the session's smoke study (conftest.py): its plan from an empty directory
    assert res.jobs["all"] == 1 and res.jobs["findings_page"] == 1 and res.jobs["simulate"] == 17
