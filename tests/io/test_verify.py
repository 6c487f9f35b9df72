"""Run files are verified before use: checksums, possible values, and the model the run should have."""

from __future__ import annotations

import shutil
import struct

import netCDF4
import numpy as np
import pytest
from small_models import SMALL

from railtrack import cli
from railtrack.dynamics.run import simulate
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import write_run
from railtrack.io.verify import CorruptRunError, verify_run
from railtrack.study.design_study import read_responses


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """Two runs of a study folder (r01, r02: pad stiffness 1.5e8 and 3e8) with their rNN.yaml, as the workflow writes them."""
    d = tmp_path_factory.mktemp("runs")
    for run, k in (("r01", 1.5e8), ("r02", 3.0e8)):
        model = {**SMALL, "track": {"n_bays": 12, "pad": {"stiffness": k}}}
        result = simulate(model)
        write_run(result, d / f"{run}.nc")
        dump_model(result.model.to_dict(), d / f"{run}.yaml")
    return d


def _copy(src_dir, dst_dir):
    for p in src_dir.iterdir():
        shutil.copy(p, dst_dir / p.name)
    return dst_dir


def test_intact_runs_are_accepted_and_carry_their_model(two_runs):
    model = verify_run(two_runs / "r02.nc")
    assert model["track"]["pad"]["stiffness"] == 3.0e8
    assert list(read_responses([two_runs / "r01.nc", two_runs / "r02.nc"]).index) == ["r01", "r02"]


def test_a_run_file_copied_over_another_is_refused_naming_the_key(two_runs, tmp_path):
    d = _copy(two_runs, tmp_path)
    shutil.copy(d / "r02.nc", d / "r01.nc")  # the case: one run's NetCDF over another
    with pytest.raises(
        CorruptRunError, match=r"r01\.nc carries a different model than .*r01\.yaml.*track\.pad\.stiffness"
    ):
        read_responses([d / "r01.nc", d / "r02.nc"])


def test_a_given_expected_model_is_compared(two_runs):
    with pytest.raises(CorruptRunError, match="track.pad.stiffness"):
        verify_run(two_runs / "r01.nc", expected={**SMALL, "track": {"n_bays": 12, "pad": {"stiffness": 2e8}}})


def _flip_history_bytes(path, name):
    """Overwrite one value of history ``name`` in the file's bytes with 8.4e9 (as a bit flip could)."""
    with netCDF4.Dataset(path) as nc:
        values = np.ma.filled(nc[name][...], np.nan).ravel()
    data = bytearray(path.read_bytes())
    target = next(v for v in values[len(values) // 2 :] if np.isfinite(v) and v != 0.0)
    i = data.find(struct.pack("<d", target))
    assert i > 0
    data[i : i + 8] = struct.pack("<d", 8.4e9)
    path.write_bytes(bytes(data))


def test_flipped_bytes_in_a_history_are_detected_by_the_checksum(two_runs, tmp_path):
    d = _copy(two_runs, tmp_path)
    _flip_history_bytes(d / "r01.nc", "sigma_sleeper_centre")
    with pytest.raises(CorruptRunError, match="corrupt.*sigma_sleeper_centre"):
        verify_run(d / "r01.nc")


def test_an_edited_auxiliary_coordinate_is_detected_by_the_checksum(two_runs, tmp_path):
    d = _copy(two_runs, tmp_path)
    with netCDF4.Dataset(
        d / "r01.nc", "a"
    ) as nc:  # rewritten through HDF5: Fletcher-32 is recomputed, only the digest sees it
        assert "wheel_position" in nc.variables and "wheel_position" not in nc.dimensions  # auxiliary, not a dimension
        nc["wheel_position"][10] = nc["wheel_position"][10] + 0.25
    with pytest.raises(CorruptRunError, match="corrupt.*wheel_position"):
        verify_run(d / "r01.nc")


def test_a_damaged_scalar_maximum_is_detected_by_the_attribute_digest(two_runs, tmp_path):
    d = _copy(two_runs, tmp_path)
    with netCDF4.Dataset(d / "r01.nc", "a") as nc:
        nc["max_sigma_sleeper_centre"][...] = 1.0e6  # an edit HDF5 cannot checksum (a scalar)
    with pytest.raises(CorruptRunError, match="max_sigma_sleeper_centre"):
        verify_run(d / "r01.nc")


def test_impossible_values_are_refused_without_checksums(two_runs, tmp_path):
    d = _copy(two_runs, tmp_path)
    with netCDF4.Dataset(d / "r01.nc", "a") as nc:
        nc.delncattr("railtrack_checksums")  # a file of an earlier version: only the value checks apply
        nc["sigma_sleeper_centre"][5, 0] = 8.4e9
    with pytest.raises(CorruptRunError, match=r"sigma_sleeper_centre reaches 8.4e\+09 Pa"):
        verify_run(d / "r01.nc")


def test_truncated_and_foreign_files_are_named(two_runs, tmp_path):
    p = tmp_path / "r01.nc"
    p.write_bytes((two_runs / "r01.nc").read_bytes()[:4000])
    with pytest.raises(CorruptRunError, match="cannot be read as a NetCDF-4 file"):
        verify_run(p)
    q = tmp_path / "x.nc"
    q.write_text("not netcdf")
    with pytest.raises(CorruptRunError, match=r"x\.nc cannot be read"):
        verify_run(q)


def test_plot_refuses_a_corrupt_run_and_draws_an_intact_one(two_runs, tmp_path, capsys):
    d = _copy(two_runs, tmp_path)
    assert cli.main(["plot", str(d / "r02.nc"), "-o", str(d / "f.png")]) == 0
    assert (d / "f.png").read_bytes()[:4] == b"\x89PNG"
    _flip_history_bytes(d / "r01.nc", "sigma_sleeper_centre")
    assert cli.main(["plot", str(d / "r01.nc"), "--kind", "stresses", "-o", str(d / "g.png")]) == 2
    assert "corrupt" in capsys.readouterr().err
    assert not (d / "g.png").exists()


def test_a_user_model_file_beside_the_run_is_not_taken_for_its_intended_model(two_runs, tmp_path):
    """``railtrack simulate m.yaml --set ... -o m.nc``: m.yaml is an input, not the run's record."""
    shutil.copy(two_runs / "r01.nc", tmp_path / "m.nc")
    (tmp_path / "m.yaml").write_text("track: {n_bays: 40}\n")
    verify_run(tmp_path / "m.nc")
