"""`snakemake --lint` is clean, every rule names the conda environment, and that environment pins what
requirements-lock.txt pins (the stack CI tests) for every dependency of the package."""

from __future__ import annotations

import importlib.util
import re
import tomllib

import pytest
import yaml
from snakemake_jobs import REPO, run_snakemake

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")
ENV = REPO / "workflow" / "envs" / "railtrack.yaml"


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~ \[]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def test_lint_is_clean(tmp_path):
    res = run_snakemake(["--lint", "-s", REPO / "Snakefile", "--directory", tmp_path])
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "good condition" in res.stdout + res.stderr


def test_the_conda_environment_pins_the_locked_dependencies():
    lock = {}
    for line in (REPO / "requirements-lock.txt").read_text().splitlines():
        if "==" in line and not line.startswith("#"):
            name, version = line.split("==", 1)
            lock[name.lower().replace("_", "-")] = version.strip()
    env = yaml.safe_load(ENV.read_text())
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    pinned = {_name(p): p.split("==", 1)[1] for p in pip}
    needed = {_name(d) for d in tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["dependencies"]}
    assert set(pinned) == needed
    assert pinned == {name: lock[name] for name in needed}
    assert (ENV.parent / "railtrack.post-deploy.sh").stat().st_mode & 0o111  # executable


def test_every_rule_that_runs_something_names_the_environment():
    for path in sorted((REPO / "workflow" / "rules").glob("*.smk")):
        text = path.read_text()
        runs = len(re.findall(r"^\s+script:$", text, re.M))
        assert len(re.findall(r"^\s+conda:\n\s+RAILTRACK_ENV$", text, re.M)) == runs, path.name
