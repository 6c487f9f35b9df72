"""A stage's code as one file Snakemake can watch.

Snakemake reruns a job when an input is newer than its outputs, but it does not see edits to an imported
package. Each stage therefore reads one fingerprint file: the SHA-256 and path of every package file the
stage depends on, rewritten only when one of them changes, so that its mtime moves with the code. (Listing
the package files themselves as inputs works too, but then every job's log lists them all.)
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]  # the railtrack package this module belongs to
CODE_SUFFIXES = {".py", ".yaml"}


@functools.cache
def package_files(*parts, package: Path = PACKAGE) -> tuple[Path, ...]:
    """The files of ``parts`` (subpackage names or module paths, relative to the package) and of every
    railtrack module they import, directly or not (read from their import statements, function-level ones
    included), with the package ``__init__`` files on the way and the data files beside each module; sorted."""
    files: set[Path] = set()
    for part in parts:
        path = package / part
        if path.is_dir():
            files.update(p for p in path.rglob("*") if p.suffix in CODE_SUFFIXES)
        elif path.is_file():
            files.add(path)
        else:
            raise FileNotFoundError(f"railtrack: the workflow names package code {part!r}, which {package} lacks")
    todo = [f for f in files if f.suffix == ".py"]
    while todo:
        path = todo.pop()
        own = ".".join(path.relative_to(package.parent).with_suffix("").parts).removesuffix(".__init__")
        for module in _imported_modules(path, package) | {own}:
            for f in _module_files(module, package):
                if f not in files:
                    files.add(f)
                    if f.suffix == ".py":
                        todo.append(f)
    return tuple(sorted(files))


@functools.cache  # a process reads each file once: the workflow asks for ~90 fingerprints, most overlapping
def _imported_modules(path: Path, package: Path) -> frozenset[str]:
    """Dotted names of the railtrack modules ``path`` imports (``from railtrack.x import y``: also ``x.y``)."""
    here = path.relative_to(package.parent).with_suffix("").parts
    here = here[:-1] if here[-1] == "__init__" else here
    names: set[str] = set()
    for node in import_statements(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from the module's own package upwards
                anchor = here[: len(here) - node.level + (path.name == "__init__.py")]
                base = ".".join([*anchor, *filter(None, [base])])
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return frozenset(n for n in names if n == package.name or n.startswith(package.name + "."))


#: the fields of a statement that hold statements (an ``except`` clause's and a ``case``'s through their ``body``)
_STATEMENT_FIELDS = ("body", "orelse", "finalbody", "handlers", "cases")


def import_statements(tree: ast.Module):
    """Every ``import`` and ``from ... import`` statement of a module, function-level ones included.

    An import is a statement, and statements sit only in the statement lists of other statements, so only
    those are walked: the expressions, nine nodes in ten, are not (``ast.walk`` visits them all; it made
    this scan 0.3 of the 0.6 s of CPU that the package's fingerprints cost a Snakemake start-up)."""
    todo = list(tree.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
            continue
        for field in _STATEMENT_FIELDS:
            todo.extend(getattr(node, field, ()))


@functools.cache
def _module_files(module: str, package: Path) -> tuple[Path, ...]:
    """The file of a dotted railtrack module (none for a name that is not a module), the ``__init__`` of
    each package on its way, and the data files (``*.yaml``) beside it and in its ``data/`` folder."""
    parts = module.split(".")[1:]
    out = [package / "/".join(parts[:i]) / "__init__.py" for i in range(len(parts) + 1)]
    target = package.joinpath(*parts)
    folder = target if target.is_dir() else target.parent
    if target.with_suffix(".py").is_file():
        out.append(target.with_suffix(".py"))
    out += [*folder.glob("*.yaml"), *(folder / "data").glob("*.yaml")]
    return tuple(f for f in out if f.is_file())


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
