"""A run keeps the accuracy warnings it raised: in its info, its NetCDF file, the study's table and page."""

import warnings

import netCDF4
import pytest

from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.run import simulate
from railtrack.io.netcdf import write_run
from railtrack.study.design_study import read_responses
from railtrack.study.findings import accuracy_section

# the periodic steady state with 16 samples per period does not resolve the contact force (its spectral guard)
COARSE = {"solver": {"method": "periodic", "periodic_samples": 16}, "wheel": {"speed": 30.0}}
FINE = {"solver": {"method": "periodic"}, "wheel": {"speed": 30.0}}


@pytest.mark.verifies(
    section="guards",
    claim="an accuracy warning a run raises is still issued and is also kept: info, the NetCDF file, responses.csv "
    "(accuracy_warnings, accuracy_warning_texts) and the findings page; a quiet run keeps none",
    reference="identity",
    tolerance="exact",
)
def test_a_run_keeps_its_accuracy_warnings(tmp_path):
    with pytest.warns(RailtrackAccuracyWarning, match="samples per period do not resolve") as issued:
        coarse = simulate(COARSE)
    texts = [str(w.message) for w in issued if issubclass(w.category, RailtrackAccuracyWarning)]
    assert coarse.info["n_accuracy_warnings"] == len(texts) == 1
    assert coarse.info["accuracy_warnings"] == texts[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RailtrackAccuracyWarning)  # the fine run raises none
        fine = simulate(FINE)
    assert fine.info["n_accuracy_warnings"] == 0 and fine.info["accuracy_warnings"] == ""

    paths = [write_run(coarse, tmp_path / "r01.nc"), write_run(fine, tmp_path / "r02.nc")]
    with netCDF4.Dataset(paths[0]) as ds:
        assert ds.getncattr("info_n_accuracy_warnings") == 1
        assert ds.getncattr("info_accuracy_warnings") == texts[0]
    table = read_responses(paths)
    assert table.loc["r01", "accuracy_warnings"] == 1 and table.loc["r02", "accuracy_warnings"] == 0
    assert table.loc["r01", "accuracy_warning_texts"] == texts[0]
    page = "\n".join(accuracy_section(table))
    assert "1 of 2 runs warned" in page and f"- r01: {texts[0]}" in page and "r02" not in page


def test_an_error_filter_still_fails_the_run_and_an_ignore_filter_still_records():
    # the record does not swallow warnings: under an "error" filter simulate raises as before
    with warnings.catch_warnings():
        warnings.simplefilter("error", RailtrackAccuracyWarning)
        with pytest.raises(RailtrackAccuracyWarning, match="samples per period"):
            simulate(COARSE)
    # and a caller who hides them does not lose them from the result
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("ignore")
        quiet = simulate(COARSE)
    assert not shown and quiet.info["n_accuracy_warnings"] == 1
