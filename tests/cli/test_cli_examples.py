"""The example models shipped as package data: `railtrack example` lists and writes them from any folder
(what the help's example needs after `pip install .`), and the written file is the checkout's own."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import yaml

from railtrack import examples
from railtrack.io.modelfile import load_model

REPO = Path(__file__).resolve().parents[2]


def railtrack(*args, cwd):
    return subprocess.run([sys.executable, "-m", "railtrack", *args], cwd=cwd, capture_output=True, text=True)


def test_the_examples_are_the_checkouts_model_files():
    assert examples.names() == sorted(p.stem for p in (REPO / "config" / "models").glob("*.yaml"))
    for name in examples.names():
        assert examples.text(name) == (REPO / "config" / "models" / f"{name}.yaml").read_text()


def test_the_help_example_works_outside_the_checkout(tmp_path):
    listing = railtrack("example", "--list", cwd=tmp_path)
    assert listing.returncode == 0 and "centre_point" in listing.stdout and "wheel_flat" in listing.stdout
    assert "railtrack example centre_point -o centre.yaml" in railtrack("--help", cwd=tmp_path).stdout
    res = railtrack("example", "centre_point", "-o", "centre.yaml", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    written = load_model(tmp_path / "centre.yaml")
    assert written == load_model(REPO / "config" / "models" / "centre_point.yaml")
    assert written["track"]["rail"]["section"] == {"between": ["R65", "R75"], "fraction": 0.5}
    checked = railtrack("check", "centre.yaml", cwd=tmp_path)
    assert checked.returncode == 0, checked.stderr
    assert yaml.safe_load(checked.stdout)["solver"]["n_modes"] == 116


def test_an_unknown_example_names_the_ones_there_are(tmp_path):
    res = railtrack("example", "centre", "-o", "x.yaml", cwd=tmp_path)
    assert res.returncode == 2 and "no example model 'centre'" in res.stderr and "centre_point" in res.stderr
    assert not (tmp_path / "x.yaml").exists()
