"""The command line: ``railtrack simulate`` and ``railtrack check`` on model files, and their errors."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest
import xarray as xr
import yaml

from railtrack import cli
from railtrack.io.netcdf import model_of

# A small model: 12 bays, 30 mode pairs, wheel over bays 2..10, zone sleepers 4..9.
SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},  # short track: no room for the load ramp
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def write_yaml(path, data):
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_cli_simulate_small_model(tmp_path, capsys):
    model = write_yaml(tmp_path / "small.yaml", SMALL)
    out = tmp_path / "out" / "small.nc"
    code = cli.main(["simulate", str(model), "-o", str(out), "--set", "solver.n_modes=25", "--set", "wheel.speed=20.0"])
    assert code == 0
    printed = capsys.readouterr().out
    assert "contact_force" in printed and "sigma_rail_seat" in printed and str(out) in printed
    # each maximum with its SI unit, and where the stresses peak (the NetCDF max_* values, printed)
    lines = dict(line.split(": ", 1) for line in printed.splitlines() if line.startswith(("sigma_", "contact_f")))
    assert re.fullmatch(r"[0-9.e+]+ Pa at sleeper \d+, t = [0-9.e+-]+ s", lines["sigma_rail_seat"])
    assert re.fullmatch(r"[0-9.e+]+ Pa at bay \d+, t = [0-9.e+-]+ s", lines["sigma_rail"])
    assert re.fullmatch(r"[0-9.e+]+ N, t = [0-9.e+-]+ s", lines["contact_force"])
    with xr.open_dataset(out, engine="netcdf4") as ds:
        ds.load()
    assert model_of(ds)["solver"]["n_modes"] == 25
    assert model_of(ds)["wheel"]["speed"] == 20.0
    assert ds.attrs["info_n_mode_pairs"] == 25
    assert 0.9e5 < float(ds["max_contact_force"]) < 1.2e5  # ~F0 = 99 kN at 72 km/h
    assert sorted(os.listdir(out.parent)) == ["small.nc"]


def test_cli_check_entry_point(tmp_path):
    """The installed console entry point: ``check`` prints the model with defaults filled in."""
    model = write_yaml(tmp_path / "small.yaml", SMALL)
    p = subprocess.run([sys.executable, "-m", "railtrack.cli", "check", str(model)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    full = yaml.safe_load(p.stdout)
    assert full["track"]["pad"]["stiffness"] == 1.5e8
    assert full["wheel"]["mass"] == 1925.0  # a default filled in
    bad = write_yaml(tmp_path / "bad.yaml", {"track": {"pad": {"stiffness": -1.0}}})
    p = subprocess.run([sys.executable, "-m", "railtrack.cli", "check", str(bad)], capture_output=True, text=True)
    assert p.returncode == 2 and "track.pad.stiffness" in p.stderr


BAD_MODELS = {
    "unknown key": ({"track": {"pad": {"stifness": 2e8}}}, "track.pad.stifness"),
    "unknown section": ({"trak": {"n_bays": 12}}, "trak"),
    "negative stiffness": ({"track": {"pad": {"stiffness": -2e8}}}, "track.pad.stiffness"),
    "string for number": ({"wheel": {"speed": "fast"}}, "wheel.speed"),
    "quoted number": (None, "track.ballast.stiffness_end"),  # a quoted "6.0e7" stays a string
    "unknown rail": ({"track": {"rail": {"section": "R99"}}}, "track.rail.section"),
    "bad rail mix": (
        {"track": {"rail": {"section": {"between": ["R65", "R99"], "fraction": 0.5}}}},
        "track.rail.section",
    ),
    "bad choice": ({"solver": {"method": "euler"}}, "solver.method"),
}


@pytest.mark.parametrize("case", list(BAD_MODELS))
def test_cli_bad_model_file(case, tmp_path, capsys):
    data, key = BAD_MODELS[case]
    path = tmp_path / "bad.yaml"
    if data is None:
        path.write_text("track:\n  ballast:\n    stiffness_end: '6.0e7'\n")
    else:
        write_yaml(path, data)
    out = tmp_path / "out.nc"
    code = cli.main(["simulate", str(path), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert key in err, err
    assert "railtrack: error:" in err and "Traceback" not in err
    assert not out.exists()


def test_cli_missing_model_file(tmp_path, capsys):
    missing = tmp_path / "nope.yaml"
    code = cli.main(["simulate", str(missing), "-o", str(tmp_path / "out.nc")])
    err = capsys.readouterr().err
    assert code == 2
    assert str(missing) in err and "does not exist" in err


@pytest.mark.parametrize(
    "setting, key",
    [
        ("track.pad.stiffness=-5", "track.pad.stiffness"),
        ("wheel.sped=20", "wheel.sped"),
        ("wheel.speed=fast", "wheel.speed"),
        ("solver.n_modes=2.5", "solver.n_modes"),
        ("track.rail.section=R99", "track.rail.section"),
    ],
)
def test_cli_bad_set_override(setting, key, tmp_path, capsys):
    model = write_yaml(tmp_path / "small.yaml", SMALL)
    out = tmp_path / "out.nc"
    code = cli.main(["simulate", str(model), "-o", str(out), "--set", setting])
    err = capsys.readouterr().err
    assert code == 2
    assert key in err, err
    assert f"with the override {key}=" in err, err  # the bad value is the override's, not the file's
    assert not out.exists()


def test_cli_set_without_equals(tmp_path, capsys):
    model = write_yaml(tmp_path / "small.yaml", SMALL)
    assert cli.main(["simulate", str(model), "-o", str(tmp_path / "o.nc"), "--set", "wheel.speed"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err


def test_cli_prints_every_wheels_contact_force(tmp_path, capsys):
    # the contact_force line is the first listed wheel's; a vehicle run also prints each wheel's maximum over the
    # zone (a heavier rear wheel is not hidden behind the first)
    from pathlib import Path

    import numpy as np

    example = Path(cli.__file__).parent / "examples" / "m62_bogie.yaml"
    out = tmp_path / "bogie.nc"
    model = yaml.safe_load(example.read_text())
    model["solver"] = {"method": "periodic"}
    model["vehicle"]["wheels"][2]["static_load"] = 1.3e5
    write_yaml(tmp_path / "bogie.yaml", model)
    assert cli.main(["simulate", str(tmp_path / "bogie.yaml"), "-o", str(out)]) == 0
    line = [x for x in capsys.readouterr().out.splitlines() if x.startswith("contact_force per wheel")][0]
    printed = [float(v) for v in re.findall(r"wheel \d+ ([0-9.e+]+) N", line)]
    with xr.open_dataset(out) as ds:
        x, F = ds["vehicle_wheel_position"].values, ds["vehicle_contact_force"].values
        ev = model["evaluation"]
        S = model["track"]["sleeper_spacing"]
    inside = (x >= (ev["first_sleeper"] - 1) * S) & (x <= ev["last_sleeper"] * S)
    expected = np.where(inside, F, -np.inf).max(axis=0)
    assert len(printed) == 3 and printed[2] > 1.3e5 > printed[0]
    # the file keeps the histories at evaluation.output_time_step: its maxima are at most the printed ones
    assert np.all(np.asarray(printed) >= expected * (1 - 1e-5))  # printed to 6 digits
    np.testing.assert_allclose(printed, expected, rtol=2e-3)
