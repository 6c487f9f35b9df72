"""The findings page shows the full-factorial check and the paper/hybrid comparison once their results exist.

A small study of four factors (2^(4-1) + centre) with known responses is written as the workflow would write
it (the same railtrack functions make each table), with the full 2^4, the corner search, and a paper and a
hybrid study beside it; the page must carry every section, with the values of those tables.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from railtrack.doe import FactorialDesign
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import MODEL_ATTR
from railtrack.model.responses import MAIN_RESPONSES, STRESSES
from railtrack.study.alias_check import alias_check_tables
from railtrack.study.confirmation import COMBINED, box_optimum, centre_values, confirmed_optimum, corner_id
from railtrack.study.corner_search import search_full, summary
from railtrack.study.design_study import analyse_study
from railtrack.study.findings import study_findings

LETTERS = list("ABCD")
NAMES = list(MAIN_RESPONSES)
CONFIG = {"analysis": {"responses": NAMES, "significance": "me", "empirical_terms": "all"}}


def _responses(x, shift=0.0):
    """Maxima [Pa, N] at coded points ``x`` (n, 4): main effects, an AB interaction, a curvature in sigma_rail."""
    a, b, c, d = x.T
    rest = np.sin(5 * a + 3 * b + 2 * c + 7 * d)  # small higher-order terms: Lenth's PSE is not zero
    return pd.DataFrame(
        {
            "sigma_rail_seat": 2.0e6 + 3e5 * a - 2e5 * b + 1e4 * c + 5e3 * d + 8e4 * a * b + 2e3 * rest + shift,
            "sigma_sleeper_centre": 1.5e6 - 4e5 * c + 3e5 * d + 2e4 * a + 1e4 * b + 2e3 * rest,
            "sigma_rail": 4.0e7 - 2e6 * a + 1e6 * c - 5e5 * d + 3e5 * b + 5e6 * (1 - (x**2).mean(axis=1)) + 4e4 * rest,
            "contact_force": 1.0e5 + 500 * a - 200 * b + 50 * c + 20 * d + rest,
        }
    )


def _study(root, shift=0.0):
    """A study directory as the workflow writes it; returns (design, full responses by corner)."""
    design = FactorialDesign.from_generators(LETTERS, ["D=ABC"], center_points=1)
    coded = design.coded
    resp = _responses(coded[LETTERS].to_numpy(float), shift).set_index(coded.index)
    (root / "design").mkdir(parents=True)
    table = coded.copy()
    table.insert(0, "kind", ["centre" if r in design.centre_runs else "factorial" for r in coded.index])
    table.to_csv(root / "design" / "design.csv")
    resp.assign(steady=True, steady_flags="").to_csv(root / "responses.csv")
    out = analyse_study(CONFIG, design, resp)
    out["effects"].to_csv(root / "effects.csv", index=False)
    out["curvature"].to_csv(root / "curvature.csv", index=False)
    norm = centre_values(resp, coded, list(STRESSES))

    def run_at(predicted):
        x = predicted[LETTERS].to_numpy(float)
        return {c: row for c, (_, row) in zip(predicted["criterion"], _responses(x, shift).iterrows())}

    optimum = confirmed_optimum(out["optimum"], run_at(out["optimum"]), out["effects"], coded, LETTERS, norm)
    optimum.to_csv(root / "optimum.csv", index=False)
    box_pred = out["box_optimum"]
    box_runs = {k: v for k, v in run_at(box_pred).items() if k == COMBINED}
    box = box_optimum(box_pred, optimum, box_runs, out["effects"], coded, LETTERS, norm, out["curvature"])
    box.to_csv(root / "box_optimum.csv", index=False)
    full = FactorialDesign.full(LETTERS)
    full_resp = _responses(full.coded[LETTERS].to_numpy(float), shift).set_index(full.coded.index)
    return design, full, full_resp, norm


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    root = tmp_path_factory.mktemp("results")
    design, full, full_resp, norm = _study(root)
    (root / "full").mkdir()
    full_resp.to_csv(root / "full" / "responses.csv")
    tables = alias_check_tables(CONFIG, design, full, full_resp)
    (root / "alias_check").mkdir()
    tables["comparison"].to_csv(root / "alias_check" / "alias_check.csv", index=False)
    by_corner = full_resp.set_axis([corner_id(full.coded.loc[r].to_dict(), LETTERS) for r in full_resp.index])
    criteria = [*STRESSES, COMBINED]
    state = search_full(by_corner, criteria, dict.fromkeys(criteria, "mmmm"), [], norm, LETTERS)
    (root / "corners").mkdir()
    summary(state, by_corner).to_csv(root / "corners" / "corner_search.csv", index=False)
    for name, shift in (("paper", 1e5), ("paper_hybrid", 2e5)):
        _study(root / name, shift)
        runs = root / name / "runs"
        runs.mkdir()
        level = 1.0 if name == "paper" else 0.6  # x_a/x_stat about 1 with the residual terms, below 1 without
        model = {"track": {"sleeper_spacing": 0.5}, "solver": {"residual": True, "residual_interaction": False}}
        x = np.linspace(0.0, 6.0, 61)
        ds = xr.Dataset(
            {
                "wheel_displacement_normalised": ("time", level + 0.02 * np.sin(x)),
                "contact_force_normalised": ("time", 1 + 0.01 * np.cos(x)),
            },
            coords={"wheel_position": ("time", x), "sleeper": ("sleeper", np.arange(4, 9))},
            attrs={MODEL_ATTR: json.dumps(model)},
        )
        ds.to_netcdf(runs / "c1.nc")
        dump_model({"wheel": {"contact": "hertz"}, "solver": {"residual_interaction": False}}, runs / "c1.yaml")
    page = study_findings(root, root / "paper", paper_hybrid_directory=root / "paper_hybrid")
    return root, page, full_resp, norm


def _section(page, heading):
    return page.split(heading, 1)[1].split("\n## ", 1)[0]


def test_the_full_factorial_gives_the_simulated_best_corners(results):
    root, page, full_resp, norm = results
    sec = _section(page, "## The full 2^4 factorial (`snakemake -c2 alias_check`: all 16 corners simulated)")
    best_table = sec.split("\n\n")[1]
    rows = [r for r in best_table.splitlines() if r.startswith("| σ")]
    assert len(rows) == len(STRESSES) and "| largest σ / centre σ |" in best_table
    for line, r in zip(rows, STRESSES):
        best = full_resp[r].min() / 1e6  # the true best of the 16 corners, simulated
        assert f"| {best:.4g} MPa |" in line, line
    assert "The fraction's significant estimates against the full factorial's effects" in sec
    assert "| σA | AB=CD |" in sec  # the AB interaction, aliased with CD in the 2^(4-1)


def test_the_corner_search_is_checked_against_the_full_factorial(results):
    _, page, _, _ = results
    sec = _section(page, "## Best corner found with the solver")
    assert "best of all 16 (full factorial)" in sec
    assert "Against the full factorial: 4 of 4 criteria found the true best corner." in sec


def test_the_box_optimum_names_corners_and_interior_points(results):
    root, page, _, _ = results
    sec = _section(page, "## Best point inside the box")
    box = pd.read_csv(root / "box_optimum.csv")
    assert (
        set(box["point"]) <= {"corner", "interior"} and (box.loc[box.criterion != COMBINED, "point"] == "corner").all()
    )
    assert np.all(np.abs(box[LETTERS].to_numpy()) <= 1)
    assert (box["verdict"] != "not simulated").all()
    assert "σC" in sec.split("curvature in ", 1)[1].split(" ", 1)[0]  # sigma_rail curved at the centre: said


def test_the_paper_and_hybrid_comparison_is_on_the_page(results):
    _, page, _, _ = results
    sec = page.split("## The seed's hybrid (residual terms in the stresses only, Hertz contact) against")[1]
    assert "Main effects" in sec and "Significant terms" in sec and "their confirmation run" in sec
    # x_a/x_stat of the centre runs from their files: about 1 with the residual terms, 0.6 without
    x = np.linspace(0.0, 6.0, 61)
    zone = 0.02 * np.sin(x[(x >= 2.0) & (x <= 4.0)])  # sleepers 4-8 at 0.5 m
    for label, level in (("paper's method (residual terms in the interaction)", 1.0), ("seed's hybrid", 0.6)):
        v = level + zone
        assert f"| {label} | {v.min():.3f} | {v.mean():.3f} | {v.max():.3f} |" in sec
    # the reason for Hertz contact is the model check's own refusal of the rigid hybrid
    assert "refused by the model check" in sec and "use wheel.contact = hertz for the hybrid" in sec
