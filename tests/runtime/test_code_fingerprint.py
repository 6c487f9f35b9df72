"""The stage fingerprints Snakemake watches instead of every package file (railtrack.runtime.code_fingerprint)."""

from __future__ import annotations

import os

import pytest

from railtrack.runtime import code_fingerprint


@pytest.fixture
def package(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "dynamics").mkdir(parents=True)
    (pkg / "dynamics" / "solver.py").write_text("x = 1\n")
    (pkg / "dynamics" / "notes.txt").write_text("not code\n")
    (pkg / "model.yaml").write_text("a: 1\n")
    return pkg


def test_a_fingerprint_lists_each_code_file_with_its_digest(package, tmp_path):
    files = code_fingerprint.package_files("dynamics", "model.yaml", package=package)
    assert [f.relative_to(package).as_posix() for f in files] == ["dynamics/solver.py", "model.yaml"]
    target = code_fingerprint.write_fingerprint(tmp_path / "fp" / "stage.sha256", files, package=package)
    lines = target.read_text().splitlines()
    # as `sha256sum` prints the two files
    assert lines == [
        "9e26bf369911c45c243c684147b23fc9e1dcfcf257d299a1c632016a6fcd33f4  dynamics/solver.py",
        "37b128c59f1f5097f73f82691cb519f1f568667faab5ced1b4ab979d36837eae  model.yaml",
    ]


def test_unchanged_code_leaves_the_fingerprint_untouched_and_an_edit_rewrites_it(package, tmp_path):
    files = code_fingerprint.package_files("dynamics", package=package)
    target = code_fingerprint.write_fingerprint(tmp_path / "stage.sha256", files, package=package)
    os.utime(target, (1_000_000, 1_000_000))
    before = target.read_text()
    code_fingerprint.write_fingerprint(target, files, package=package)
    assert target.stat().st_mtime == 1_000_000  # no edit: its jobs stay done
    (package / "dynamics" / "solver.py").write_text("x = 2\n")
    code_fingerprint.write_fingerprint(target, files, package=package)
    assert target.stat().st_mtime > 1_000_000 and target.read_text() != before  # an edit: its jobs rerun
    assert not list(tmp_path.glob("*.tmp"))


def test_a_missing_part_is_named(package):
    with pytest.raises(FileNotFoundError, match="'dynamics/gone.py'"):
        code_fingerprint.package_files("dynamics/gone.py", package=package)


def test_a_stage_depends_on_the_modules_its_code_imports(tmp_path):
    """Edits to a module a stage only imports (here through a relative, a function-level and a
    from-package import) rerun the stage too; modules it does not import do not."""
    pkg = tmp_path / "pkg"
    for name, text in {
        "__init__.py": "",
        "study/__init__.py": "",
        "study/run.py": "from ..io import writer\n\ndef go():\n    import pkg.dynamics.solver\n",
        "io/__init__.py": "",
        "io/writer.py": "from pkg.io.atomic import replace\n",
        "io/atomic.py": "",
        "io/unused.py": "",
        "dynamics/__init__.py": "",
        "dynamics/solver.py": "from pkg import errors\n",
        "dynamics/data/table.yaml": "a: 1\n",
        "errors.py": "",
    }.items():
        (pkg / name).parent.mkdir(parents=True, exist_ok=True)
        (pkg / name).write_text(text)
    files = code_fingerprint.package_files("study/run.py", package=pkg)
    assert sorted(f.relative_to(pkg).as_posix() for f in files) == [
        "__init__.py",
        "dynamics/__init__.py",
        "dynamics/data/table.yaml",
        "dynamics/solver.py",
        "errors.py",
        "io/__init__.py",
        "io/atomic.py",
        "io/writer.py",
        "study/__init__.py",
        "study/run.py",
    ]
