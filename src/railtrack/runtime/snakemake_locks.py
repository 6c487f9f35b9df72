"""Resume a Snakemake study after the main process was killed (SIGKILL, power loss, OOM killer).

Snakemake locks the working directory while it runs (``.snakemake/locks``) and removes the lock when it
ends, also after Ctrl-C. A killed process leaves the lock behind, and the next run stops with
"Directory cannot be locked" until the user runs ``--unlock``. The workflow records which process holds
the lock (host name and PID in ``.snakemake/railtrack_lock_owner``); when the next run finds the lock
and its owner is a process of this host that no longer exists, it removes the stale lock. Locks of a
live process, of another host or without an owner record are left to Snakemake. The incomplete outputs
of the killed run are then rerun by ``rerun-incomplete`` in the default profile.
"""

from __future__ import annotations

import os
import socket
from pathlib import Path

OWNER_FILE = "railtrack_lock_owner"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a reused PID that is not a snakemake process does not hold the lock
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return True
    return b"snakemake" in cmdline


def claim(workdir=".") -> None:
    """Record this process (host, PID) as the holder of the workflow lock in ``workdir``."""
    meta = Path(workdir) / ".snakemake"
    meta.mkdir(parents=True, exist_ok=True)
    (meta / OWNER_FILE).write_text(f"{socket.gethostname()} {os.getpid()}\n")


def release_stale_locks(workdir=".") -> str | None:
    """Remove the lock of a killed run in ``workdir``; return a message saying so, or None."""
    meta = Path(workdir) / ".snakemake"
    locks = sorted((meta / "locks").glob("*.lock"))
    owner = meta / OWNER_FILE
    if not locks or not owner.is_file():
        return None
    try:
        host, pid = owner.read_text().split()
        pid = int(pid)
    except (OSError, ValueError):
        return None
    if host != socket.gethostname() or pid == os.getpid() or _alive(pid):
        return None
    for lock in locks:
        lock.unlink(missing_ok=True)
    owner.unlink(missing_ok=True)
    return (
        f"removed the lock left by a killed snakemake run (PID {pid} on {host} no longer exists); "
        "its incomplete jobs are rerun"
    )
