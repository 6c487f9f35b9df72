"""Every figure function of railtrack.plotting draws a PNG from small inputs (smoke tests)."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest
from short_tracks import track_only
from study_designs import standard_design

from railtrack.doe import (
    FactorialDesign,
    alias_comparison,
    analyse,
    central_composite,
    chain_members,
    fit_quadratic,
    fraction_responses,
    full_effects,
)
from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.run import simulate
from railtrack.io.netcdf import to_dataset
from railtrack.model.responses import MAIN_RESPONSES, STRESSES
from railtrack.plotting import alias_check, effects, followup, histories, receptance, speed
from railtrack.plotting.style import label

TINY = {
    "track": {"n_bays": 10, "rail": {"elements_per_bay": 2}, "sleeper": {"elements_per_segment": 1}},
    "wheel": {"entry_bay": 2, "exit_bay": 7},
    "solver": {"n_modes": 20, "time_step": 2.0e-4, "start": "rest"},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 6},
}
PNG = b"\x89PNG\r\n\x1a\n"


def assert_png(path, min_bytes=5_000):
    data = path.read_bytes()
    assert data[:8] == PNG and len(data) > min_bytes, (path, len(data))


@pytest.fixture(scope="module")
def run():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)  # too short to be steady; drawn all the same
        return to_dataset(simulate(TINY))


@pytest.mark.parametrize("draw", ["stress_histories", "wheel_histories", "contact_force_history"])
def test_run_histories(run, draw, tmp_path):
    getattr(histories, draw)(run, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")


@pytest.fixture(scope="module")
def design_study():
    """A 2^(8-3) fraction with a centre run and linear responses in the four main responses."""
    frac = standard_design("2^(8-3)_IV", center_points=1)
    x = frac.coded
    rng = np.random.default_rng(1)
    base = {"sigma_rail_seat": 5e6, "sigma_sleeper_centre": 3e6, "sigma_rail": 40e6, "contact_force": 1.1e5}
    responses = pd.DataFrame(
        {
            r: v * (1 + 0.1 * x["A"] - 0.05 * x["C"] + 0.02 * x["A"] * x["B"] + 0.001 * rng.normal(size=len(x)))
            for r, v in base.items()
        },
        index=x.index,
    )
    return frac, x.loc[frac.factorial_runs], responses, analyse(frac, responses).effects


@pytest.mark.verifies(
    section="model",
    claim="every figure function writes a PNG",
    reference="smoke test",
    tolerance="non-empty PNG above a minimum size",
)
def test_design_study_figures(design_study, tmp_path):
    frac, coded, responses, eff = design_study
    effects.main_effects(coded, responses, list(MAIN_RESPONSES), tmp_path / "main.png", {"A": "pad stiffness"})
    effects.half_normal(eff, list(STRESSES), tmp_path / "half.png")
    chain = eff.loc[(eff.kind == "2fi chain") & eff.term.str.contains("="), "term"].iloc[0]
    effects.interaction(coded, responses, "sigma_rail", chain, tmp_path / "interaction.png")
    pvs = pd.DataFrame([{"response": r, "simulated": v, "predicted": 1.01 * v} for r in STRESSES for v in responses[r]])
    effects.predicted_vs_simulated(pvs, tmp_path / "pvs.png")
    for name in ("main", "half", "interaction", "pvs"):
        assert_png(tmp_path / f"{name}.png")


def test_speed_sweep_figure(tmp_path):
    speeds = [40.0, 80.0, 120.0]
    table = pd.DataFrame(
        [
            {
                "point": p,
                "speed_kmh": v,
                **{r: (1 + v / 400) * (2e6 if r != "contact_force" else 1e5) for r in MAIN_RESPONSES},
            }
            for p in ("centre", "best")
            for v in speeds
        ]
    )
    resonance = pd.DataFrame(
        {"point": ["centre", "best"], "f_res_sleeper_hz": [80.0, 95.0], "critical_speed_sleeper_kmh": [173.0, 205.0]}
    )
    speed.speed_sweep(table, resonance, tmp_path / "speed.png")
    assert_png(tmp_path / "speed.png")


def test_alias_check_figure(tmp_path):
    full = FactorialDesign.full(list("ABCDEFGH"))
    y = 100 + 4 * full.column("A") - 2 * full.column("C") + full.column("AB") + 0.5 * full.column("CDE")
    data = pd.DataFrame({"y": y}, index=full.factorial_runs)
    frac = standard_design("2^(8-3)_IV")
    eff = full_effects(full, data)
    comparison = alias_comparison(frac, eff, analyse(frac, fraction_responses(frac, full, data)).effects)
    alias_check.alias_check(comparison, chain_members(frac, eff, ["y"]), tmp_path / "alias.png")
    assert_png(tmp_path / "alias.png")


def test_followup_figure(tmp_path):
    factors = ["A", "B", "C"]
    table = central_composite(factors)
    y = 2e6 * (1 + 0.1 * table["A"] - 0.05 * table["B"] ** 2 + 0.02 * table["A"] * table["C"])
    fit = fit_quadratic(table, y, factors, response="sigma_rail")
    functions = {"sigma_rail": {"function": fit.function.to_dict(), "fit": fit.summary(), "factors": factors}}
    pvs = pd.DataFrame(
        {"run": table.index, "kind": table["kind"], "response": "sigma_rail", "simulated": y, "predicted": fit.fitted}
    )
    followup.followup(table, pvs, functions, tmp_path / "followup.png")
    assert_png(tmp_path / "followup.png")


def test_receptance_figure(tmp_path):
    out = receptance.plot_receptance_comparison(
        track_only({"track": {"n_bays": 6}}), tmp_path / "rec.png", f_max=3000, n_freq=60, meshes=((2, 1), (4, 2))
    )
    assert_png(tmp_path / "rec.png", min_bytes=10_000)
    assert out["exact"].shape == (60, 2) and len(out["fe"]) == 2


def test_labels_come_from_the_registry():
    assert label("sigma_rail") == r"$\sigma_C$ rail foot, midspan"
    assert label("not_a_response") == "not_a_response"
