"""NetCDF output of a run: variables, units, maxima, model and info attributes, atomic writes, CF conventions."""

from __future__ import annotations

import ctypes.util
import importlib.util
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import railtrack
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.errors import ModelError
from railtrack.io.netcdf import info_of, model_of, to_dataset, write_atomic, write_run

# A small model: 12 bays, 30 mode pairs, wheel over bays 2..10, zone sleepers 4..9.
SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},  # short track: no room for the load ramp
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


@pytest.fixture(scope="module")
def small_run():
    result = simulate(SMALL)
    return result, to_dataset(result)


VEHICLE = {
    **SMALL,
    "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 1.0, "static_load": 80e3}]},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 8},
}


@pytest.fixture(scope="module")
def vehicle_run():
    result = simulate(VEHICLE)
    return result, to_dataset(result)


def test_vehicle_file_has_per_wheel_histories_and_the_single_wheel_layout(vehicle_run, small_run):
    result, ds = vehicle_run
    assert ds.sizes["wheel"] == 2 and list(ds.wheel.values) == [1, 2]
    for name in ("wheel_position", "wheel_displacement", "rail_displacement", "contact_force", "in_contact"):
        assert ds[f"vehicle_{name}"].dims == ("time", "wheel")
        assert ds[name].dims == small_run[1][name].dims  # the single-wheel variables keep their layout
        np.testing.assert_array_equal(ds[name].values, ds[f"vehicle_{name}"].values[:, 0])
    np.testing.assert_allclose(ds.wheel_offset.values, [0.0, 1.0])
    np.testing.assert_allclose(ds.vehicle_wheel_position.values[:, 0] - ds.vehicle_wheel_position.values[:, 1], 1.0)
    F = ds.max_vehicle_contact_force.values
    assert F[0] > 0.9 * 99e3 and 0.9 * 80e3 < F[1] < 0.9 * 99e3  # each wheel carries about its own load
    assert "vehicle_wheel_position" not in small_run[1]


# --------------------------------------------------------------------- dataset content
def test_dataset_coordinates(small_run):
    result, ds = small_run
    np.testing.assert_array_equal(ds["sleeper"].values, np.arange(4, 10))
    np.testing.assert_array_equal(ds["bay"].values, np.arange(5, 10))  # bays between sleepers 4 and 9
    t = ds["time"].values
    # histories thinned to evaluation.output_time_step (2e-4 s) from the 5e-5 s steps
    assert np.allclose(np.diff(t), 2e-4, rtol=1e-6)
    assert t[0] == 0.0 and t[-1] <= result.time[-1]
    assert ds["time"].attrs["units"] == "s"
    assert ds["sleeper"].attrs["units"] == "1" and ds["bay"].attrs["units"] == "1"


def test_dataset_variables_and_units(small_run):
    _, ds = small_run
    expected = {
        "wheel_position": ("m", ("time",)),
        "wheel_displacement": ("m", ("time",)),
        "rail_displacement": ("m", ("time",)),
        "contact_force": ("N", ("time",)),
        "static_wheel_displacement": ("m", ("time",)),
        "wheel_displacement_normalised": ("1", ("time",)),
        "contact_force_normalised": ("1", ("time",)),
        "sigma_rail_seat": ("Pa", ("time", "sleeper")),
        "sigma_sleeper_centre": ("Pa", ("time", "sleeper")),
        "sigma_rail": ("Pa", ("time", "bay")),
        "static_sigma_rail_seat": ("Pa", ("sleeper",)),
        "sigma_rail_normalised": ("1", ("time", "bay")),
        "max_sigma_rail_seat": ("Pa", ()),
        "max_sigma_sleeper_centre": ("Pa", ()),
        "max_sigma_rail": ("Pa", ()),
        "max_contact_force": ("N", ()),
        "max_wheel_displacement": ("m", ()),
        "min_contact_force": ("N", ()),
    }
    for name, (unit, dims) in expected.items():
        assert name in ds.variables, name
        assert ds[name].dims == dims, name
        assert ds[name].attrs["units"] == unit, name
        assert ds[name].attrs.get("long_name"), name
    for name, var in ds.variables.items():
        assert "units" in var.attrs, name  # every variable and coordinate carries its unit


@pytest.mark.verifies(
    section="output",
    claim="NetCDF maxima equal the run's maxima, with their sections",
    reference="identity",
    tolerance="exact; normalised 1e-12",
)
def test_dataset_maxima_match_the_run(small_run):
    result, ds = small_run
    mx = maxima(result)
    for name in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force", "wheel_displacement"):
        assert float(ds[f"max_{name}"]) == mx[name]["value"], name
        assert ds[f"max_{name}"].attrs["normalised"] == pytest.approx(mx[name]["normalised"], rel=1e-12)
    assert ds["max_sigma_rail_seat"].attrs["sleeper_of_maximum"] == mx["sigma_rail_seat"]["section"]
    assert ds["max_sigma_rail"].attrs["bay_of_maximum"] == mx["sigma_rail"]["section"]
    # maxima come from every step (the force: with the wheel in the zone): never below the thinned history
    x = ds["wheel_position"].values
    in_zone = (x >= 4 * 0.5) & (x <= 9 * 0.5)
    assert float(ds["max_contact_force"]) >= float(ds["contact_force"][in_zone].max())
    assert float(ds["max_sigma_rail"]) >= float(ds["sigma_rail"].max())
    assert float(ds["max_sigma_rail_seat"]) >= float(ds["sigma_rail_seat"].max())
    # the histories are the run's, thinned by 4
    np.testing.assert_array_equal(ds["contact_force"].values, result.contact_force[::4])


@pytest.mark.verifies(
    section="output", claim="the model reads back from the NetCDF file exactly", reference="identity", tolerance="exact"
)
def test_dataset_attributes_hold_model_and_version(small_run):
    result, ds = small_run
    a = ds.attrs
    assert a["railtrack_version"] == railtrack.__version__
    assert a["Conventions"].startswith("CF-")
    assert all(re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", k) for k in a), [k for k in a if "." in k]
    model = model_of(ds)
    assert model == result.model.to_dict()  # the whole model, nested, exactly as run
    assert model["track"]["pad"]["stiffness"] == 1.5e8 and model["track"]["n_bays"] == 12
    assert model["solver"]["residual"] is True and model["solver"]["max_frequency"] is None
    units = json.loads(a["railtrack_model_units"])
    assert units["track.pad.stiffness"] == "N/m" and units["wheel.speed"] == "m/s"
    assert units["wheel.static_load"] == "N"
    assert a["info_n_steps"] == result.info["n_steps"]
    assert info_of(ds)["n_steps"] == result.info["n_steps"]
    flags = ds["in_contact"].attrs
    assert list(flags["flag_values"]) == [0, 1] and flags["flag_meanings"].split() == ["contact_lost", "in_contact"]


def test_model_of_reads_files_with_dotted_model_attributes(small_run):
    _, ds = small_run
    old = ds.copy()
    old.attrs = {
        "track.sleeper_spacing": 0.5,
        "track.sleeper_spacing.units": "m",
        "wheel.static_load": 9.9e4,
        "info.n_steps": 10,
        "solver.method": "modal",
    }  # the attributes of earlier versions
    assert model_of(old) == {
        "track": {"sleeper_spacing": 0.5},
        "wheel": {"static_load": 9.9e4},
        "solver": {"method": "modal"},
    }
    old.attrs = {"title": "x"}
    with pytest.raises(ModelError, match="railtrack_model"):
        model_of(old)


def test_write_atomic_roundtrip(small_run, tmp_path):
    result, ds = small_run
    out = write_atomic(ds, tmp_path / "deep" / "run.nc")  # creates missing folders
    assert out.exists()
    assert sorted(os.listdir(out.parent)) == ["run.nc"]  # no temporary left over
    with xr.open_dataset(out, engine="netcdf4") as back:
        back.load()
    np.testing.assert_allclose(back["contact_force"].values, ds["contact_force"].values, rtol=0, atol=0)
    np.testing.assert_array_equal(back["sleeper"].values, ds["sleeper"].values)
    assert back["sigma_rail_seat"].attrs["units"] == "Pa"
    assert float(back["max_sigma_rail"]) == float(ds["max_sigma_rail"])
    assert back.attrs["railtrack_version"] == railtrack.__version__
    assert model_of(back) == result.model.to_dict()  # exact round trip through the file
    assert info_of(back) == json.loads(json.dumps(result.info))
    assert ds["in_contact"].dtype == back["in_contact"].dtype


@pytest.mark.verifies(
    section="output",
    claim="the light netCDF4 writer gives the file xarray writes",
    reference="second implementation",
    tolerance="identical",
)
def test_write_run_equals_the_xarray_file(small_run, tmp_path):
    """The light netCDF4 writer (no xarray import) gives the file xarray writes from to_dataset:
    identical variables, attributes and on-disk dtypes after reading both back."""
    result, ds = small_run
    write_atomic(ds, tmp_path / "xr.nc")
    write_run(result, tmp_path / "light.nc")
    with xr.open_dataset(tmp_path / "xr.nc") as a, xr.open_dataset(tmp_path / "light.nc") as b:
        a.load(), b.load()
        xr.testing.assert_identical(a, b)
        for name in a.variables:
            assert a[name].encoding.get("dtype") == b[name].encoding.get("dtype"), name
    assert sorted(os.listdir(tmp_path)) == ["light.nc", "xr.nc"]


def _failing_to_netcdf(self, path, *args, **kwargs):
    with open(path, "wb") as fh:  # a partial file, as a crash mid-write leaves it
        fh.write(b"CDF\x01 truncated")
    raise OSError("disk full (simulated)")


def test_write_atomic_failure_keeps_existing_file(small_run, tmp_path, monkeypatch):
    _, ds = small_run
    target = tmp_path / "run.nc"
    target.write_bytes(b"previous result")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _failing_to_netcdf)
    with pytest.raises(OSError, match="disk full"):
        write_atomic(ds, target)
    assert target.read_bytes() == b"previous result"
    assert sorted(os.listdir(tmp_path)) == ["run.nc"]


def test_write_atomic_failure_leaves_no_file(small_run, tmp_path, monkeypatch):
    _, ds = small_run
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _failing_to_netcdf)
    with pytest.raises(OSError):
        write_atomic(ds, tmp_path / "new.nc")
    assert os.listdir(tmp_path) == []


# --------------------------------------------------------------------- CF conventions
CF_TABLES = Path(__file__).parents[1] / "data" / "cf"  # local copies of the CF tables: no network


@pytest.mark.skipif(
    importlib.util.find_spec("cfchecker") is None or ctypes.util.find_library("udunits2") is None,
    reason="cfchecker or the udunits2 library not installed (pip install cfchecker; libudunits2-0)",
)
@pytest.mark.parametrize("run", ["small_run", "vehicle_run"])
@pytest.mark.verifies(
    section="output",
    claim="the files pass the CF checker with 0 errors and 0 warnings (when `cfchecker` is installed)",
    reference="CF conventions 1.8",
    tolerance="0 / 0",
)
def test_netcdf_passes_the_cf_checker(run, request, tmp_path):
    result, _ = request.getfixturevalue(run)
    path = write_run(result, tmp_path / "run.nc")
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "cfchecker.cfchecks",
            "-v",
            "1.8",
            "-s",
            str(CF_TABLES / "standard-name-table.xml"),
            "-a",
            str(CF_TABLES / "area-type-table.xml"),
            "-r",
            str(CF_TABLES / "region-names.xml"),
            str(path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    out = res.stdout + res.stderr
    counts = dict(re.findall(r"^(ERRORS|WARNINGS) (?:detected|given): (\d+)", out, re.M))
    assert counts == {"ERRORS": "0", "WARNINGS": "0"}, "\n".join(
        line for line in out.splitlines() if line.startswith(("ERROR", "WARN"))
    )
