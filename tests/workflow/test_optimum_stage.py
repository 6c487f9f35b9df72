"""The study's optimum stage on the small (smoke) design: every printed criterion is simulated, no
negative maximum is printed as a prediction; the best point inside the box too.

Reads the session's smoke study (conftest.py): its default target includes the optimum tables, their
confirmation runs and the findings page (study_targets() in workflow/rules/common.smk)."""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pandas as pd
import pytest

from railtrack.model.responses import STRESSES
from railtrack.study.confirmation import COMBINED

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")


@pytest.fixture
def optimum_stage(smoke_run):
    """The smoke study's directory (read only) and the job counts Snakemake planned for it."""
    work, res = smoke_run
    return work, res.jobs


def test_every_printed_criterion_has_its_own_confirmation_run(optimum_stage):
    work, jobs = optimum_stage
    optimum = pd.read_csv(work / "results" / "optimum.csv").set_index("criterion")
    assert list(optimum.index) == list(STRESSES) + [COMBINED]
    assert jobs.get("confirm") == len(optimum)  # one solver job per criterion, run in parallel by Snakemake
    for crit in optimum.index:
        assert (work / "results" / "confirmation" / f"{crit}.nc").exists()
    sim = optimum[[f"simulated_{r}" for r in STRESSES]]
    assert np.isfinite(sim.to_numpy()).all() and (sim.to_numpy() > 0).all()
    # the confirmation run of each criterion is that criterion's levels: its simulated objective
    for crit in STRESSES:
        assert optimum.loc[crit, "simulated_objective"] == optimum.loc[crit, f"simulated_{crit}"]
    assert optimum["verdict"].notna().all() and not (optimum["verdict"] == "not simulated").any()


def test_no_negative_maximum_is_printed_as_a_prediction(optimum_stage):
    work, _ = optimum_stage
    optimum = pd.read_csv(work / "results" / "optimum.csv").set_index("criterion")
    pred = optimum[[f"predicted_{r}" for r in STRESSES]]
    assert not (pred < 0).any().any()
    for crit in STRESSES:
        if np.isnan(optimum.loc[crit, f"predicted_{crit}"]):
            assert np.isnan(optimum.loc[crit, "objective"]) and "below 0" in optimum.loc[crit, "note"]
    # the findings page: each row of the best-levels table, its predicted values are not negative
    page = (work / "results" / "findings.md").read_text()
    table = page.split("## Best levels: predicted and simulated")[1].split("\n\n")[1]
    rows = [line for line in table.splitlines()[2:]]
    assert len(rows) == len(optimum)
    for line in rows:
        cells = [c.strip() for c in line.strip("|").split("|")]
        for cell in cells[3:6]:  # "pred. / run" of the three stresses
            pred = cell.split(" / ")[0]
            assert pred == "no prediction¹" or float(pred) >= 0, line  # the run may carry "± u"
    # the rows at corners outside the fraction are named
    outside = optimum["design_run"].isna().sum()
    if outside:
        assert re.search(r"Rows resting on extrapolation to corners outside the fraction: .+\.", page)


def test_the_best_point_inside_the_box_is_simulated_and_inside_the_box(optimum_stage):
    work, jobs = optimum_stage
    box = pd.read_csv(work / "results" / "box_optimum.csv").set_index("criterion")
    corners = pd.read_csv(work / "results" / "optimum.csv").set_index("criterion")
    letters = [c for c in box.columns if len(c) == 1 and c.isupper()]
    assert list(box.index) == list(STRESSES) + [COMBINED] and len(letters) == 8
    x = box[letters].to_numpy(dtype=float)
    assert np.all(np.abs(x) <= 1)  # in [-1, 1]^8
    assert jobs.get("confirm_box") == 1  # one run more: the combined criterion's point
    sim = box[[f"simulated_{r}" for r in STRESSES]].to_numpy()
    assert np.isfinite(sim).all() and (sim > 0).all()
    assert not (box["verdict"] == "not simulated").any()
    # each stress's box optimum is its best corner (multilinear fit), simulated by that corner's run
    for crit in STRESSES:
        assert box.loc[crit, "point"] == "corner"
        assert box.loc[crit, letters].tolist() == corners.loc[crit, letters].tolist()
        assert box.loc[crit, f"simulated_{crit}"] == corners.loc[crit, f"simulated_{crit}"]
    interior = np.abs(x[-1]) < 1
    assert box.loc[COMBINED, "point"] == ("interior" if interior.any() else "corner")
    assert box.loc[COMBINED, "simulated_by"] == "its own run"
    assert box.loc[COMBINED, "interior_factors"] == "".join(k for k, i in zip(letters, interior) if i) or pd.isna(
        box.loc[COMBINED, "interior_factors"]
    )
    # never a negative maximum as a prediction, in the table or on the page
    assert not (box[[f"predicted_{r}" for r in STRESSES]] < 0).any().any()
    page = (work / "results" / "findings.md").read_text()
    table = page.split("## Best point inside the box [−1, 1]^8: predicted and simulated")[1].split("\n\n")[1]
    rows = table.splitlines()[2:]
    assert len(rows) == len(box)
    for line, point in zip(rows, box["point"]):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[2] == "corner" if point == "corner" else cells[2].startswith("interior in ")
        for cell in cells[4:7]:
            pred = cell.split(" / ")[0]
            assert pred == "no prediction¹" or float(pred) >= 0, line
