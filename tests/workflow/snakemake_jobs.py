"""Run Snakemake in a subprocess and read its job counts from Snakemake itself.

Snakemake logs the jobs it plans (a dry run) or is about to run as a ``RUN_INFO`` record whose
``stats`` attribute maps each rule to its job count plus ``total`` (``snakemake.dag.DAG.stats``;
the "Job stats" table is printed from the same dict). A small driver attaches a logging handler
to the ``snakemake`` logger, keeps the first such dict (the plan before any checkpoint is
re-evaluated) and writes it as JSON; :func:`run_snakemake` returns it as ``result.jobs``
(``{}`` when there is nothing to be done).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

DRIVER = """
import json, logging, sys
from snakemake_interface_logger_plugins.common import LogEvent

class JobStats(logging.Handler):
    def __init__(self, path):
        super().__init__(logging.INFO)
        self.path, self.seen = path, False
    def emit(self, record):
        if not self.seen and getattr(record, "event", None) == LogEvent.RUN_INFO and hasattr(record, "stats"):
            self.seen = True
            with open(self.path, "w") as fh:
                json.dump(dict(record.stats), fh)

logging.getLogger("snakemake").addHandler(JobStats(sys.argv[1]))
from snakemake.cli import main
sys.argv = ["snakemake"] + sys.argv[2:]
main()
"""


REPO = Path(__file__).resolve().parents[2]
SMOKE = REPO / "config" / "test" / "smoke.yaml"


def study(workdir, *configfiles, options=(), targets=(), env=None) -> subprocess.CompletedProcess:
    """The repository's workflow at -c2 in ``workdir`` with ``configfiles`` (default: the smoke study)
    merged on top of config/config.yaml; ``result.jobs`` as in :func:`run_snakemake`."""
    cmd = ["-s", REPO / "Snakefile", "-c2", "--directory", workdir, *options, "--configfile", *(configfiles or [SMOKE])]
    return run_snakemake([*cmd, "--", *targets] if targets else cmd, env=env)


def run_snakemake(args, cwd=None, timeout=600, env=None) -> subprocess.CompletedProcess:
    """``snakemake *args`` with this Python (and ``env``, default this process's environment); the result
    carries ``jobs``: rule -> job count, and ``total``."""
    with tempfile.TemporaryDirectory() as tmp:
        stats = Path(tmp) / "jobs.json"
        res = subprocess.run(
            [sys.executable, "-c", DRIVER, str(stats), *map(str, args)],
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        res.jobs = json.loads(stats.read_text()) if stats.is_file() else {}
    return res


def copy_study(source, target) -> Path:
    """Copy a finished study's working directory to ``target``: outputs, logs and Snakemake's metadata with
    their modification times (copy2), so that Snakemake finds the copy as up to date as ``source``."""
    shutil.copytree(source, target, symlinks=True, copy_function=shutil.copy2)
    return Path(target)
