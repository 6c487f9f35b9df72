"""The workflow's profiles as users meet them: with the default profile a study interrupted by Ctrl-C or
killed resumes with a plain `snakemake` (no -c, no flags), and the SLURM profile runs the smoke study where
a SLURM cluster answers."""

from __future__ import annotations

import base64
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from snakemake_jobs import run_snakemake

REPO = Path(__file__).resolve().parents[2]
SMOKE = REPO / "config" / "test" / "smoke.yaml"
_BESIDE = Path(sys.executable).with_name("snakemake")  # the environment's own, also when it is not on PATH
SNAKEMAKE = str(_BESIDE) if _BESIDE.is_file() else shutil.which("snakemake")

pytestmark = pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake not installed")


def plain(workdir, *args, timeout=600):
    """`snakemake` as a user types it in the working directory: no -c, no --unlock, no --rerun-incomplete;
    ``result.jobs``: the job counts Snakemake planned."""
    cmd = ["-s", str(REPO / "Snakefile"), *args, "--configfile", str(SMOKE)]  # it takes nargs=+
    return run_snakemake(cmd, cwd=workdir, timeout=timeout)


RUN_TARGETS = [f"results/runs/r{i:02d}.nc" for i in range(1, 7)]


def _finished(workdir):
    """Runs that Snakemake has recorded as finished: for both outputs of the run (the NetCDF file and the
    model file; Snakemake finalises them one after the other) metadata written and no incomplete marker."""
    meta = workdir / ".snakemake"

    def recorded(path):
        key = base64.b64encode(path.encode()).decode()
        return (meta / "metadata" / key).is_file() and not (meta / "incomplete" / key).exists()

    return [t for t in RUN_TARGETS if recorded(t) and recorded(t.removesuffix(".nc") + ".yaml")]


def _kept(workdir):
    """Runs a rerun keeps, as Snakemake decides it: both outputs present and neither marked incomplete
    (a SIGKILL after a job's end but before Snakemake recorded it leaves a finished run whose metadata
    is missing; Snakemake keeps it, so the count must not depend on the metadata)."""
    incomplete = workdir / ".snakemake" / "incomplete"

    def present(path):
        key = base64.b64encode(path.encode()).decode()
        return (workdir / path).is_file() and not (incomplete / key).exists()

    return [t for t in RUN_TARGETS if present(t) and present(t.removesuffix(".nc") + ".yaml")]


# Imported by every Python process that has the gate's directory on PYTHONPATH; only the solver job scripts
# act on it: the first two go on, each later one waits until the test has interrupted the study. So the
# interruption comes at a known point (two runs finished, two held), whatever the machine's load.
GATE = """
import os, sys, time
gate = os.environ.get("RAILTRACK_TEST_GATE")
if gate and sys.argv and sys.argv[0].endswith("simulate.py"):
    marker = os.path.join(gate, "job-%d" % os.getpid())
    open(marker, "w").close()
    if len([f for f in os.listdir(gate) if not f.endswith(".held")]) > 2:  # the third solver job or later
        open(marker + ".held", "w").close()
        while True:
            time.sleep(0.1)
"""


def _default_sigint():
    """In the study's process, before snakemake starts: SIGINT back to its default. A process started in the
    background by a non-interactive shell (`cmd &` in a script, some CI runners) inherits SIGINT ignored, and
    Python then installs no KeyboardInterrupt handler: snakemake and its jobs would ignore the Ctrl-C."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt_midway(workdir, sig):
    """Run RUN_TARGETS, send `sig` to the whole process group once two more runs have finished and the
    next two are held by the gate (GATE)."""
    before = len(_finished(workdir))
    gate, site = workdir / f".gate-{sig.name}", workdir / ".gate-site"
    gate.mkdir()
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text(GATE)
    env = {**os.environ, "RAILTRACK_TEST_GATE": str(gate), "PYTHONPATH": str(site)}
    proc = subprocess.Popen(
        [SNAKEMAKE, "-s", str(REPO / "Snakefile"), *RUN_TARGETS, "--configfile", str(SMOKE)],
        cwd=workdir,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=_default_sigint,
    )
    try:
        deadline = time.monotonic() + 600  # a bound for a broken study, not a race: the gate holds the runs
        while len(_finished(workdir)) < before + 2 or len(list(gate.glob("*.held"))) < 2:
            assert proc.poll() is None, "the study ended before it could be interrupted"
            assert time.monotonic() < deadline
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, sig)
        proc.wait(timeout=120)
    done = len(_finished(workdir))
    assert done == before + 2, f"{done} runs finished, {before + 2} expected: the gate did not hold the others"
    return done


def test_study_resumes_after_ctrl_c_and_after_sigkill_with_a_plain_rerun(tmp_path):
    locks = tmp_path / ".snakemake" / "locks"
    _interrupt_midway(tmp_path, signal.SIGINT)  # Ctrl-C: snakemake stops its jobs and releases the lock
    assert not list(locks.glob("*.lock"))
    _interrupt_midway(tmp_path, signal.SIGKILL)  # the plain rerun resumes; now kill it outright
    assert list(locks.glob("*.lock"))  # the killed process left its lock behind
    done = len(_kept(tmp_path))
    assert 0 < done < len(RUN_TARGETS)
    res = plain(tmp_path, *RUN_TARGETS)  # no -c, no --unlock, no --rerun-incomplete
    assert res.returncode == 0, res.stderr[-3000:]
    # the default profile applies: it gives the cores (a real run without -c fails otherwise) and
    # rerun-incomplete
    assert "Using workflow specific profile" in res.stderr and "profiles/default" in res.stderr
    assert "removed the lock left by a killed snakemake run" in res.stderr
    assert all((tmp_path / t).is_file() for t in RUN_TARGETS)
    assert res.jobs["total"] == len(RUN_TARGETS) - done, res.jobs  # the finished runs are kept, the rest rerun
    assert not list(locks.glob("*.lock"))


def _slurm_answers() -> bool:
    if shutil.which("sbatch") is None or shutil.which("sinfo") is None:
        return False
    try:
        res = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return res.returncode == 0 and bool(res.stdout.split())


def _local_rules():
    """LOCAL_RULES of workflow/rules/common.smk: the short jobs that run in the snakemake process itself."""
    text = (REPO / "workflow" / "rules" / "common.smk").read_text()
    block = re.search(r"^LOCAL_RULES = \[(.*?)\]", text, re.S | re.M)
    return set(re.findall(r'"(\w+)"', block.group(1)))


def slurm_jobs(*configfiles):
    """(SLURM jobs, local jobs) of a study from its dry run: every job of a rule not in LOCAL_RULES is a
    SLURM job; the local ones include the target rule ``all``."""
    args = [
        "-s",
        REPO / "Snakefile",
        "-n",
        "--directory",
        tempfile.mkdtemp(prefix="railtrack-dry-"),
        "--configfile",
        *configfiles,
    ]
    res = run_snakemake(args)
    assert res.returncode == 0, res.stderr[-2000:]
    return slurm_split(res.jobs)


def slurm_split(plan):
    """(SLURM jobs, local jobs) of Snakemake's plan ``plan`` (rule -> job count, and ``total``)."""
    jobs = {rule: n for rule, n in plan.items() if rule != "total"}
    local = _local_rules() | {"all"}
    remote = sum(n for rule, n in jobs.items() if rule not in local)
    return remote, plan["total"] - remote


def test_cluster_docs_give_the_job_counts_of_a_dry_run(smoke_run):
    """docs/cluster.md's figures are what Snakemake plans: the smoke study's SLURM and local jobs (the plan of
    the session's smoke study, conftest.py, made in an empty directory) and the default study's SLURM jobs."""
    text = " ".join((REPO / "docs" / "cluster.md").read_text().split())
    smoke = re.search(r"The smoke study is (\d+) SLURM jobs \(.*?\) and (\d+) local ones", text)
    default = re.search(r"the default study (\d+) SLURM jobs", text)
    assert smoke and default, "docs/cluster.md no longer states the job counts"
    assert tuple(map(int, smoke.groups())) == slurm_split(smoke_run[1].jobs)
    assert int(default.group(1)) == slurm_jobs(REPO / "config" / "config.yaml")[0]


@pytest.mark.slow
@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm not installed (pip install -e '.[slurm]')",
)
@pytest.mark.skipif(not _slurm_answers(), reason="no SLURM cluster answers (sbatch/sinfo)")
def test_smoke_study_through_slurm(tmp_path):
    args = [
        "--profile",
        str(REPO / "profiles" / "slurm"),
        "--directory",
        str(tmp_path),
        "--slurm-init-seconds-before-status-checks",
        "5",
    ]
    sacct = (
        subprocess.run(["sacct", "-n", "-X", "-o", "JobID"], capture_output=True, text=True)
        if shutil.which("sacct")
        else None
    )
    if sacct is None or sacct.returncode != 0:  # no accounting database: ask squeue instead (docs/cluster.md)
        args += ["--slurm-status-command", "squeue"]
    res = plain(REPO, *args, timeout=1800)
    assert res.returncode == 0, res.stderr[-3000:]
    # the solver runs are SLURM jobs, the short jobs localrules (common.smk), as the dry run plans them.
    # Counted by Snakemake job id: a job retried (profile: retries: 1) is submitted twice, one job still.
    submitted = set(re.findall(r"Job (\d+) has been submitted with SLURM jobid", res.stderr + res.stdout))
    assert len(submitted) == slurm_jobs(SMOKE)[0], sorted(submitted)
    resp = pd.read_csv(tmp_path / "results" / "responses.csv", index_col="run")
    assert len(resp) == 17 and np.isfinite(resp["sigma_rail_seat"]).all()
    assert (resp["sigma_rail_seat"] > 0).all()
