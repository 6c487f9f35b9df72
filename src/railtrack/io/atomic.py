"""Atomic file output: write to a temporary file beside the target, then rename.

A failed run leaves no half-written file that looks complete and keeps an earlier result.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

from railtrack.errors import ModelError


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path):
    """Yield a temporary path in the target's folder; rename it to ``path`` on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a result file honours the umask
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_text(text: str, path) -> Path:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def log_to(path):
    """Send stdout and stderr of a workflow script to its log file."""
    fh = open(path, "w", buffering=1)
    sys.stdout = sys.stderr = fh
    return fh


#: characters the temporary file of :func:`atomic_path` adds to the target's name (".", ".", 8 random, ".tmp")
TEMP_NAME_EXTRA = 14


def _check_name_length(path: Path, label: str) -> None:
    """A name the file system (or the atomic write's temporary name) cannot hold gets a message, not an OSError."""
    name_max = 255
    for parent in path.parents:
        try:
            if parent.exists():
                name_max = os.pathconf(parent, "PC_NAME_MAX")
                break
        except (OSError, ValueError):
            continue
    for part in path.parts:
        if len(part.encode()) > name_max:
            raise ModelError(
                f"{label}: the name {part[:40]}... has {len(part.encode())} bytes, more than the {name_max} the file "
                "system allows; choose a shorter name"
            )
    if len(path.name.encode()) + TEMP_NAME_EXTRA > name_max:
        raise ModelError(
            f"{label}: the file name has {len(path.name.encode())} bytes; at most {name_max - TEMP_NAME_EXTRA} are "
            f"allowed (the file system's {name_max} less the {TEMP_NAME_EXTRA} of the temporary file written first)"
        )


def disk_full_hint(path) -> str:
    """' (the disk holding X has N bytes free)' when it is nearly full, else ''."""
    import shutil

    try:
        free = shutil.disk_usage(next((p for p in Path(path).absolute().parents if p.exists()), Path("."))).free
    except OSError:
        return ""
    return f" (the disk holding it has only {free / 1e6:.3g} MB free: the disk is full)" if free < 50e6 else ""


def check_output_path(path, inputs=(), what="output") -> Path:
    """Refuse an output that is one of the inputs, not a regular file, or not writable, before any work.

    Creates the parent folder (as the atomic write would) and a probe file in it.
    Raises ModelError naming the path and the reason.
    """
    path = Path(path)
    label = f"{what} {path}"
    _check_name_length(path, label)
    for inp in inputs:
        if inp is not None and path.exists() and Path(inp).exists() and os.path.samefile(path, inp):
            raise ModelError(
                f"{label} is the input file {inp}: writing it would destroy the input; choose another path"
            )
    if path.exists() or path.is_symlink():
        try:
            mode = path.stat().st_mode
        except OSError as exc:
            raise ModelError(f"{label} cannot be inspected: {exc.strerror}") from None
        if not stat.S_ISREG(mode):
            kind = "a directory" if stat.S_ISDIR(mode) else "not a regular file (a device, pipe or socket)"
            raise ModelError(f"{label} is {kind}; the output must be a regular file or a new path")
    parent = path.parent
    for p in [parent, *parent.parents]:
        if p.exists():
            if not p.is_dir():
                raise ModelError(f"{label}: {p} is a file, not a directory")
            break
    try:
        parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=parent)
        os.close(fd)
        os.remove(probe)
    except OSError as exc:
        raise ModelError(f"{label} cannot be written in {parent}: {exc.strerror}") from None
    return path
