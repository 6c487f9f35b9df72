"""A stage's code as one file Snakemake can watch.

Snakemake reruns a job when an input is newer than its outputs, but it does not see edits to an imported
package. Each stage therefore reads one fingerprint file: the SHA-256 and path of every package file the
stage depends on, rewritten only when one of them changes, so that its mtime moves with the code. (Listing
the package files themselves as inputs works too, but then every job's log lists them all.)
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]  # the railtrack package this module belongs to
CODE_SUFFIXES = {".py", ".yaml"}


def package_files(*parts, package: Path = PACKAGE) -> list[Path]:
    """The files of ``parts`` (subpackage names or module paths, relative to the package), sorted."""
    files: list[Path] = []
    for part in parts:
        path = package / part
        if path.is_dir():
            files += sorted(p for p in path.rglob("*") if p.suffix in CODE_SUFFIXES)
        elif path.is_file():
            files.append(path)
        else:
            raise FileNotFoundError(f"railtrack: the workflow names package code {part!r}, which {package} lacks")
    return files


def fingerprint_text(files, package: Path = PACKAGE) -> str:
    """One line per file: its SHA-256 and its path relative to the package."""
    return "".join(f"{hashlib.sha256(f.read_bytes()).hexdigest()}  {f.relative_to(package)}\n" for f in files)


def write_fingerprint(target: Path, files, package: Path = PACKAGE) -> Path:
    """Write ``target`` only when its text would change (atomically: cluster jobs parse the workflow too)."""
    text = fingerprint_text(files, package)
    target = Path(target)
    if not target.is_file() or target.read_text() != text:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f"{target.name}.{os.getpid()}.tmp")
        tmp.write_text(text)
        os.replace(tmp, target)
    return target


def stage_fingerprint(*parts, directory: Path = Path(".snakemake") / "railtrack-code") -> str:
    """The fingerprint file of the code of ``parts``, named after them, up to date; its path as a string."""
    name = "+".join(part.replace("/", ".") for part in parts)
    return str(write_fingerprint(Path(directory) / f"{name}.sha256", package_files(*parts)))
