"""A start-up check for the SLURM profile: does the executor plugin's job-status source answer?

snakemake-executor-plugin-slurm asks ``sacct`` for job states whenever the binary exists. On a cluster
without an accounting database ``sacct`` fails ("Slurm accounting storage is disabled"), the plugin never
learns that a job finished and waits forever, with no message saying why. :func:`accounting_problem`
asks ``sacct`` once, as the plugin would, and returns what to do instead (docs/cluster.md).
"""

from __future__ import annotations

import shutil
import subprocess


def accounting_problem(status_command: str | None) -> str | None:
    """Why job states will not be seen with ``status_command`` (the plugin's ``--slurm-status-command``;
    None: its default, sacct where the binary exists), and the fix; None when there is no problem."""
    if status_command == "squeue" or shutil.which("sacct") is None:
        return None
    try:
        res = subprocess.run(["sacct", "-n", "-X", "-o", "JobID"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as exc:
        answer = str(exc)
    else:
        if res.returncode == 0:
            return None
        answer = (res.stderr or res.stdout).strip() or f"exit status {res.returncode}"
    return (
        f"the SLURM plugin asks sacct for job states, and sacct fails here ({answer}): Snakemake would never see a "
        "job finish and wait forever. Without an accounting database use squeue: pass --slurm-status-command squeue "
        "or uncomment `slurm-status-command: squeue` in profiles/slurm/config.yaml (squeue needs MinJobAge >= 120 s; "
        "docs/cluster.md)"
    )
