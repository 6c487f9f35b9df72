"""Command-line conveniences: --version, python -m, describe formats and pipes, plot folders, progress."""

from __future__ import annotations

import io
import json
import subprocess
import sys

import pytest
import yaml

import railtrack
from railtrack import cli
from railtrack.dynamics.run import simulate
from railtrack.model.parameters import MODEL_SPEC
from railtrack.runtime import progress

TINY = {
    "track": {"n_bays": 10, "rail": {"elements_per_bay": 2}, "sleeper": {"elements_per_segment": 1}},
    "wheel": {"entry_bay": 2, "exit_bay": 7},
    "solver": {"n_modes": 20, "time_step": 2.0e-4, "start": "rest"},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 6},
}


def run_module(*args, **kw):
    return subprocess.run([sys.executable, "-m", "railtrack", *args], capture_output=True, text=True, timeout=120, **kw)


def test_version_and_python_dash_m():
    res = run_module("--version")
    assert res.returncode == 0 and res.stdout.strip() == f"railtrack {railtrack.__version__}"


def _leaves(spec):
    return sum(_leaves(v) if isinstance(v, dict) else 1 for v in spec.values())


def test_describe_formats_list_every_key(capsys):
    assert cli.main(["describe", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert len(rows) == _leaves(MODEL_SPEC)
    pad = {r["key"]: r for r in rows}["track.pad.stiffness"]
    assert pad["unit"] == "N/m" and isinstance(pad["default"], float)
    assert cli.main(["describe", "--format", "markdown"]) == 0
    md = capsys.readouterr().out.splitlines()
    assert md[0].startswith("| key | unit |") and len(md) == 2 + len(rows)
    assert all(line.count(" | ") == 4 for line in md[2:])  # a '|' in a meaning is escaped
    from railtrack.model.spec import keys_markdown

    assert "\n".join(md) in keys_markdown()  # the docs table of model keys, row for row
    assert cli.main(["describe"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("track.n_bays [1]: default 36; allowed: whole number; >= 2\n")
    assert text.count("\n    ") == len(rows)
    assert "track.pad.stiffness [N/m]: default 200000000; allowed: > 0\n" in text


def test_describe_into_a_closed_pipe_has_no_traceback():
    p = subprocess.Popen(
        [sys.executable, "-m", "railtrack", "describe"], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    p.stdout.close()  # like `| head` that has gone before the first write
    err = p.stderr.read().decode()
    p.wait(timeout=60)
    assert "Traceback" not in err and "BrokenPipeError" not in err
    assert p.returncode == 141


def test_plot_creates_the_output_folder(tmp_path):
    model = tmp_path / "tiny.yaml"
    model.write_text(yaml.safe_dump(TINY))
    assert cli.main(["simulate", str(model), "-o", str(tmp_path / "run.nc"), "-q"]) == 0
    out = tmp_path / "new" / "dir" / "fig.png"
    assert cli.main(["plot", str(tmp_path / "run.nc"), "-o", str(out), "--kind", "contact"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert cli.main(["plot", str(tmp_path / "run.nc"), "-o", str(blocker / "fig.png")]) == 2  # parent is a file


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_only_on_a_terminal():
    quiet = io.StringIO()
    p = progress.Progress(1000, "solver", stream=quiet, delay=0.0, interval=0.0)
    assert p.every == progress.NEVER
    p(500)
    p.close()
    assert quiet.getvalue() == ""
    tty = Terminal()
    p = progress.Progress(1000, "solver", stream=tty, delay=0.0, interval=0.0)
    assert p.every == 2  # 500 updates at most
    p(500)
    assert "\rsolver:  50 % (step 500 of 1000)" in tty.getvalue()
    p.close()
    assert tty.getvalue().endswith("\n")


def test_progress_can_be_switched_off(monkeypatch):
    monkeypatch.setenv("RAILTRACK_PROGRESS", "0")
    assert progress.Progress(1000, "solver", stream=Terminal()).every == progress.NEVER


def test_progress_not_before_the_delay():
    tty = Terminal()
    p = progress.Progress(1000, "solver", stream=tty, delay=60.0)
    p(500)
    p.close()
    assert tty.getvalue() == ""


@pytest.mark.parametrize("method", ["modal", "direct"])
def test_solver_loops_report_progress_on_a_terminal(monkeypatch, method):
    tty = Terminal()
    monkeypatch.setattr(sys, "stderr", tty)
    monkeypatch.setattr(progress, "DELAY", 0.0)
    monkeypatch.setattr(progress, "INTERVAL", 0.0)
    model = yaml.safe_load(yaml.safe_dump(TINY))
    model["solver"]["method"] = method
    simulate(model)
    label = {"modal": "modal solver", "direct": "direct solver"}[method]
    assert f"\r{label}: " in tty.getvalue() and f"{label}: done in" in tty.getvalue()


NO_SNAKEMAKE = """
import importlib.abc, sys
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "snakemake" or name.startswith("snakemake."):
            raise ImportError("snakemake is not installed (blocked by the test)")
sys.meta_path.insert(0, Block())
import railtrack.doe, railtrack.dynamics.exact, railtrack.io.netcdf, railtrack.plotting.histories, railtrack.plotting.effects, railtrack.plotting.receptance, railtrack.dynamics.resonance, railtrack.study.design_study, railtrack.study.speed_sweep, railtrack.study.alias_check, railtrack.study.followup
from railtrack import cli
sys.exit(cli.main(sys.argv[1:]))
"""


def test_library_and_cli_work_without_snakemake(tmp_path):
    model = tmp_path / "tiny.yaml"
    model.write_text(yaml.safe_dump(TINY))
    res = subprocess.run(
        [sys.executable, "-c", NO_SNAKEMAKE, "simulate", str(model), "-o", str(tmp_path / "r.nc")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    assert (tmp_path / "r.nc").is_file() and "sigma_rail_seat" in res.stdout
