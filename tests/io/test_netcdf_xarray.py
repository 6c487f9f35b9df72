"""The NetCDF files as xarray users read them: a run's file (no _FillValue on coordinates, no attribute named
like a coordinate, what labels the histories as coordinates) and the study's own dataset (results/study.nc:
runs with their factor levels, effects with their terms), both through the CF checker where it is installed.

Reference: the CF-1.8 conventions (coordinate variables have no missing values, sections 2.5.1 and 5),
checked by the independent cfchecker with the offline tables of tests/data/cf."""

from __future__ import annotations

import ctypes.util
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import netCDF4
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from railtrack.dynamics.run import simulate
from railtrack.io.netcdf import write_run
from railtrack.io.study_netcdf import write_study

SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 8},
    "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 1.0, "static_load": 80e3}]},
}
CF_TABLES = Path(__file__).parents[1] / "data" / "cf"
HAS_CF = importlib.util.find_spec("cfchecker") is not None and ctypes.util.find_library("udunits2") is not None


def cf_counts(path) -> dict:
    args = ["-v", "1.8", "-s", CF_TABLES / "standard-name-table.xml", "-a", CF_TABLES / "area-type-table.xml"]
    args += ["-r", CF_TABLES / "region-names.xml", path]
    res = subprocess.run(
        [sys.executable, "-m", "cfchecker.cfchecks", *map(str, args)], capture_output=True, text=True, timeout=120
    )
    out = res.stdout + res.stderr
    return dict(re.findall(r"^(ERRORS|WARNINGS) (?:detected|given): (\d+)", out, re.M)) | {"out": out}


@pytest.fixture(scope="module")
def vehicle_file(tmp_path_factory):
    return write_run(simulate(SMALL), tmp_path_factory.mktemp("nc") / "run.nc")


def test_coordinates_have_no_fill_value_and_no_attribute_is_named_like_one(vehicle_file):
    with netCDF4.Dataset(vehicle_file) as nc:
        for name in ("time", "sleeper", "bay", "wheel", "wheel_position", "wheel_offset"):
            assert "_FillValue" not in nc[name].ncattrs(), name
        assert "_FillValue" in nc["contact_force"].ncattrs()  # a result may be missing (NaN), a coordinate not
    with xr.open_dataset(vehicle_file) as ds:
        for name in [v for v in ds.data_vars if v.startswith("max_")]:
            assert not set(ds[name].attrs) & set(ds.coords), name
        assert ds["max_sigma_rail_seat"].attrs["sleeper_of_maximum"] in ds.sleeper.values
        assert ds["max_sigma_rail"].attrs["bay_of_maximum"] in ds.bay.values


def test_wheel_positions_and_per_wheel_constants_are_coordinates(vehicle_file):
    with xr.open_dataset(vehicle_file) as ds:
        for name in ("wheel_position", "vehicle_wheel_position", "wheel_offset", "wheel_static_load", "wheel_mass"):
            assert name in ds.coords and name not in ds.data_vars, name
        assert ds.wheel_static_load.values.tolist() == [ds.wheel_static_load.values[0], 80e3]
        # each wheel's force carries that wheel's position along: plot(x="vehicle_wheel_position") needs no lookup
        second = ds.vehicle_contact_force.sel(wheel=2)
        assert "vehicle_wheel_position" in second.coords and "wheel_position" in ds.contact_force.coords
        assert np.array_equal(ds.vehicle_wheel_position.sel(wheel=1), ds.wheel_position)  # the first wheel's
        assert not np.array_equal(second.vehicle_wheel_position, ds.wheel_position)


@pytest.mark.skipif(not HAS_CF, reason="cfchecker or the udunits2 library not installed")
def test_a_run_file_passes_the_cf_checker(vehicle_file):
    counts = cf_counts(vehicle_file)
    assert (counts.get("ERRORS"), counts.get("WARNINGS")) == ("0", "0"), counts["out"][-3000:]


FACTORS = {
    "A": {"name": "k_pad", "key": "track.pad.stiffness", "low": 1e8, "high": 3e8},
    "B": {"name": "S", "key": "track.sleeper_spacing", "low": 0.5, "high": 0.6},
}


def _study_tables(tmp_path):
    """A 2^2 design with a centre run; sigma_rail_seat = 10 + 3 A - 2 B (so its effects are 6 and -4)."""
    coded = pd.DataFrame({"run": ["r1", "r2", "r3", "r4", "c1"], "A": [-1, 1, -1, 1, 0], "B": [-1, -1, 1, 1, 0]})
    design = coded.assign(kind=["factorial"] * 4 + ["centre"])
    design["k_pad [N/m]"] = 2e8 + 1e8 * design["A"]
    design["S [m]"] = 0.55 + 0.05 * design["B"]
    sigma = 10 + 3 * coded["A"] - 2 * coded["B"]
    responses = pd.DataFrame({"run": coded["run"], "sigma_rail_seat": sigma, "steady": [True] * 4 + [False]})
    effects = pd.DataFrame(
        {
            "response": "sigma_rail_seat",
            "term": ["mean", "A", "B", "AB"],
            "kind": ["mean", "main", "main", "interaction"],
            "aliases": ["I", "A", "B", "AB"],
            "effect": [np.nan, 6.0, -4.0, 0.0],
            "coefficient": [10.0, 3.0, -2.0, 0.0],
            "lenth_me": 1.5,
        }
    )
    paths = [tmp_path / f"{n}.csv" for n in ("design", "responses", "effects")]
    for table, path in zip((design, responses, effects), paths):
        table.to_csv(path, index=False)
    return paths


def test_the_study_dataset_has_runs_with_levels_and_effects_with_terms(tmp_path):
    path = write_study(*_study_tables(tmp_path), FACTORS, tmp_path / "study.nc")
    with xr.open_dataset(path) as ds:
        ds.load()
    assert ds.sizes == {"run": 5, "term": 3}
    assert list(ds.run_id.values) == ["r1", "r2", "r3", "r4", "c1"]
    assert ds.sigma_rail_seat.attrs["units"] == "Pa" and ds.k_pad.attrs["units"] == "N m-1"
    # the factor levels as coordinates: the response averaged over A's levels shows A's effect of 6
    means = ds.sigma_rail_seat.where(ds.kind == "factorial", drop=True).groupby("A").mean()
    assert float(means.sel(A=1) - means.sel(A=-1)) == pytest.approx(6.0)
    assert ds.swap_dims(run="run_id").k_pad.sel(run_id="r2") == 3e8
    effects = ds.swap_dims(term="term_name").effect_sigma_rail_seat
    assert effects.sel(term_name="B") == -4.0 and list(ds.term_kind.values) == ["main", "main", "interaction"]
    assert float(ds.mean_sigma_rail_seat) == 10.0 and float(ds.lenth_me_sigma_rail_seat) == 1.5
    assert ds.steady.values.tolist() == [1, 1, 1, 1, 0]
    with netCDF4.Dataset(path) as nc:
        assert not any("_FillValue" in nc[c].ncattrs() for c in ("A", "B", "k_pad", "run_id"))


@pytest.mark.skipif(not HAS_CF, reason="cfchecker or the udunits2 library not installed")
def test_the_study_dataset_passes_the_cf_checker(tmp_path):
    counts = cf_counts(write_study(*_study_tables(tmp_path), FACTORS, tmp_path / "study.nc"))
    assert (counts.get("ERRORS"), counts.get("WARNINGS")) == ("0", "0"), counts["out"][-3000:]
