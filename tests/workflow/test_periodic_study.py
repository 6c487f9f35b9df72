"""The workflow with the periodic steady state by one config switch (config/periodic.yaml).

- the study, the speed sweep, the alias check and the solver comparison planned with it (dry run: the job counts);
- every run's model has solver.method periodic, the design and factors are the default study's;
- the speed sweep end to end on two speeds (two periodic runs in two batch jobs, the table, the figure).
"""

from __future__ import annotations

import importlib.util

import pandas as pd
import pytest
import xarray as xr
import yaml
from snakemake_jobs import REPO, study

from railtrack.io.studyconfig import load_study_config
from railtrack.study.models import build_design, run_models

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")

PERIODIC = REPO / "config" / "periodic.yaml"


def merged_config():
    """config/config.yaml with config/periodic.yaml merged on top, read as the workflow reads them."""
    return load_study_config([REPO / "config" / "config.yaml", PERIODIC])


def test_every_study_run_is_periodic_and_the_design_is_the_default():
    config = merged_config()
    models = run_models(config, build_design(config))
    assert len(models) == 33
    assert {m["solver"]["method"] for m in models.values()} == {"periodic"}
    speeds = config["speed_sweep"]["speeds_kmh"]
    assert min(speeds) == 10 and max(speeds) == 400 and len(speeds) >= 60  # every 5 km/h or finer


def test_study_speed_sweep_and_alias_check_are_planned(tmp_path):
    targets = ["all", "speed_sweep", "alias_check", "solver_comparison"]
    res = study(tmp_path, PERIODIC, options=["-n"], targets=targets)
    assert res.returncode == 0, res.stderr[-3000:]
    jobs = res.jobs
    # the periodic runs in two batch jobs per set (workflow/rules/periodic_batch.smk), none one by one; also in
    # the periodic sub-study under results/periodic/ that solver_comparison sets beside this study
    for name in (
        "simulate_periodic",
        "simulate_speed_periodic",
        "simulate_full_periodic",
        "periodic_simulate_periodic",
    ):
        assert jobs[f"{name}_1"] == jobs[f"{name}_2"] == 1
    assert not {"simulate", "simulate_speed", "simulate_full", "periodic_simulate"} & set(jobs)
    # the confirmation runs in one job, the discretisation's refined runs in the study's batches
    assert jobs["confirm_periodic"] == jobs["periodic_confirm_periodic"] == 1
    assert not {"confirm", "confirm_box", "simulate_refined", "periodic_confirm", "periodic_simulate_refined"} & set(
        jobs
    )
    assert jobs["solver_comparison"] == 1
    assert "results/periodic/runs/r01.nc" in res.stdout + res.stderr


def test_speed_sweep_runs_with_the_periodic_solver(tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    extra = tmp_path / "two_speeds.yaml"
    extra.write_text(yaml.safe_dump({"speed_sweep": {"speeds_kmh": [70, 300], "points": ["centre"]}}))
    res = study(work, PERIODIC, extra, targets=["speed_sweep"])
    assert res.returncode == 0, res.stderr[-3000:]
    sweep = pd.read_csv(work / "results" / "speed" / "sweep.csv")
    assert list(sweep.speed_kmh) == [70.0, 300.0]
    for kmh in (70, 300):
        with xr.open_dataset(work / "results" / "speed" / "runs" / f"centre_{kmh}.nc") as ds:
            assert ds.attrs["info_periodic_steady_state"] in (1, True, "true", "True")
    assert (work / "results" / "speed" / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert res.jobs["simulate_speed_periodic_1"] == res.jobs["simulate_speed_periodic_2"] == 1  # one speed each
