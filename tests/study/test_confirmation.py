"""The optimum table: predictions beside their confirmation runs, margins, verdicts, unphysical fits."""

import numpy as np
import pandas as pd
import pytest

from railtrack.study.confirmation import (
    COMBINED,
    confirmed_optimum,
    corner_id,
    corner_levels,
    criteria,
    design_run_at,
)

LETTERS = list("ABC")
STRESSES = ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"]


def _predicted():
    rows = [
        # sigma_rail_seat: a corner of the fraction, prediction 1.0 MPa
        {"criterion": "sigma_rail_seat", "objective": 1.0e6, "A": 1, "B": 1, "C": 1},
        # sigma_sleeper_centre: outside the fraction, the fit below zero
        {"criterion": "sigma_sleeper_centre", "objective": -0.5e6, "A": 1, "B": -1, "C": 1},
        {"criterion": "sigma_rail", "objective": 30e6, "A": -1, "B": 1, "C": 1},
        {"criterion": COMBINED, "objective": 0.9, "A": 1, "B": -1, "C": 1},
    ]
    df = pd.DataFrame(rows)
    df["predicted_sigma_rail_seat"] = [1.0e6, 1.2e6, 2.0e6, 1.2e6]
    df["predicted_sigma_sleeper_centre"] = [0.4e6, -0.5e6, 0.8e6, -0.5e6]
    df["predicted_sigma_rail"] = [40e6, 39e6, 30e6, 36e6]
    return df


DESIGN = pd.DataFrame({"A": [1, -1, 0], "B": [1, 1, 0], "C": [1, -1, 0]}, index=["r01", "r02", "c1"], dtype=float)
EFFECTS = pd.DataFrame(
    {"response": STRESSES, "term": ["A"] * 3, "lenth_me": [0.02e6, 0.05e6, 1.0e6]},
)
NORM = {"sigma_rail_seat": 2.0e6, "sigma_sleeper_centre": 1.0e6, "sigma_rail": 40e6}


def _sim(a, b, c):
    return {"sigma_rail_seat": a, "sigma_sleeper_centre": b, "sigma_rail": c}


def test_every_criterion_beside_its_run_with_margins_and_verdict():
    sims = {
        "sigma_rail_seat": _sim(1.01e6, 0.4e6, 40e6),  # 0.5 ME off: confirmed
        "sigma_sleeper_centre": _sim(1.2e6, 0.15e6, 39e6),
        "sigma_rail": _sim(2.0e6, 0.8e6, 33e6),  # 3 ME above
        COMBINED: _sim(1.2e6, 0.15e6, 36e6),
    }
    t = confirmed_optimum(_predicted(), sims, EFFECTS, DESIGN, LETTERS, NORM).set_index("criterion")
    assert t.loc["sigma_rail_seat", "verdict"] == "confirmed"
    assert t.loc["sigma_rail_seat", "difference_me_sigma_rail_seat"] == pytest.approx(0.5)
    assert t.loc["sigma_rail_seat", "difference_percent_sigma_rail_seat"] == pytest.approx(1.0)
    assert t.loc["sigma_rail", "verdict"] == "not confirmed: simulated 3.0 ME above the prediction"
    # the fraction's own run at those levels, and the corners outside it flagged as extrapolated
    assert t.loc["sigma_rail_seat", "design_run"] == "r01" and not t.loc["sigma_rail_seat", "extrapolated"]
    assert t.loc["sigma_rail", "extrapolated"] and "outside the fraction" in t.loc["sigma_rail", "note"]
    # the negative maximum tension is not printed: no prediction, no objective, a note saying why
    for crit in ("sigma_sleeper_centre", COMBINED):
        assert np.isnan(t.loc[crit, "predicted_sigma_sleeper_centre"])
        assert "σB: the linear fit falls below 0" in t.loc[crit, "note"]
    assert np.isnan(t.loc["sigma_sleeper_centre", "objective"])
    assert t.loc["sigma_sleeper_centre", "verdict"] == "no valid prediction"
    assert (t.filter(like="predicted_").fillna(0) >= 0).all().all()
    # every criterion has its simulated values
    assert t.filter(like="simulated_").notna().all().all()
    # the combined criterion: max(1.2/2, 0.15/1, 36/40) = 0.9 against 0.9 predicted, sigma_C binds
    assert t.loc[COMBINED, "simulated_objective"] == pytest.approx(0.9)
    assert t.loc[COMBINED, "verdict"] == "confirmed"


def test_without_a_run_the_row_says_it_is_a_prediction_only():
    t = confirmed_optimum(_predicted(), {}, EFFECTS, DESIGN, LETTERS, NORM).set_index("criterion")
    assert (t["verdict"] == "not simulated").all()
    assert t["note"].str.contains("predictions only").all()


def test_corner_names_and_design_runs():
    levels = {"A": 1.0, "B": -1.0, "C": 1.0}
    assert corner_id(levels, LETTERS) == "pmp" and corner_levels("pmp", LETTERS) == levels
    assert design_run_at({"A": 1, "B": 1, "C": 1}, DESIGN, LETTERS) == "r01"
    assert design_run_at(levels, DESIGN, LETTERS) == ""
    with pytest.raises(ValueError, match="not a corner"):
        corner_id({"A": 0.5, "B": 1, "C": 1}, LETTERS)
    with pytest.raises(ValueError, match="expected 3 of p/m"):
        corner_levels("pmx", LETTERS)
    assert criteria(["sigma_rail", "contact_force", "sigma_rail_seat"]) == ["sigma_rail_seat", "sigma_rail", COMBINED]
