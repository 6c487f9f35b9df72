"""The SLURM start-up check (railtrack.runtime.slurm, called in onstart of common.smk) against stand-in
sacct binaries: a cluster without accounting is named with the fix before any job is submitted."""

from __future__ import annotations

import importlib.util

import pytest
from snakemake_jobs import REPO, SMOKE, run_snakemake

from railtrack.runtime.slurm import accounting_problem

DISABLED = "sacct: error: Slurm accounting storage is disabled"


def fake_bin(tmp_path, sacct_exit: int):
    """A bin folder whose sacct prints the no-accounting error (exit 1) or nothing (exit 0)."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    scripts = {
        "sacct": f'#!/bin/sh\n[ {sacct_exit} = 0 ] || echo "{DISABLED}" >&2\nexit {sacct_exit}\n',
        "sinfo": "#!/bin/sh\necho up\n",
        "squeue": "#!/bin/sh\nexit 0\n",
        "scontrol": '#!/bin/sh\necho "MinJobAge = 300 sec"\n',
        "sbatch": '#!/bin/sh\necho "sbatch: stand-in, no cluster" >&2\nexit 1\n',
    }
    for name, text in scripts.items():
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    return bin_dir


def test_sacct_without_accounting_is_a_problem_with_the_fix(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", f"{fake_bin(tmp_path, 1)}:/usr/bin:/bin")
    problem = accounting_problem(None)
    assert DISABLED in problem and "--slurm-status-command squeue" in problem
    assert accounting_problem("squeue") is None  # squeue does not need the database


def test_a_working_sacct_is_no_problem(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", f"{fake_bin(tmp_path, 0)}:/usr/bin:/bin")
    assert accounting_problem("sacct") is None


@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None, reason="snakemake-executor-plugin-slurm"
)
def test_the_slurm_executor_stops_before_submitting(tmp_path, monkeypatch):
    import os

    env = {**os.environ, "PATH": f"{fake_bin(tmp_path, 1)}:{os.environ['PATH']}"}
    args = ["-s", REPO / "Snakefile", "--directory", tmp_path / "w", "--configfile", SMOKE, "--executor", "slurm"]
    res = run_snakemake([*args, "-j2", "results/runs/r01.nc"], env=env)
    assert res.returncode != 0 and DISABLED in res.stderr and "--slurm-status-command squeue" in res.stderr
    assert "sbatch: stand-in" not in res.stderr and not (tmp_path / "w" / "results" / "runs").exists()
