"""Second-order follow-up designs, quadratic fits and their optimum (railtrack.doe.response_surface)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from railtrack.doe import (
    DesignError,
    EmpiricalFunction,
    canonical_analysis,
    central_composite,
    fit_quadratic,
    model_matrix,
    optimise,
    quadratic_terms,
    three_level,
)


@pytest.mark.parametrize("k, runs", [(1, 2 + 2 + 1), (2, 4 + 4 + 1), (3, 8 + 6 + 1), (4, 16 + 8 + 1)])
@pytest.mark.verifies(
    section="doe",
    claim="central composite design: run counts and levels",
    reference="analytical (2^k + 2k + 1)",
    tolerance="exact",
)
def test_ccd_run_count_and_levels(k, runs):
    d = central_composite("ABCD"[:k])
    assert len(d) == runs
    assert list(d.columns) == ["kind"] + list("ABCD"[:k])
    assert d["kind"].value_counts().to_dict() == {"factorial": 2**k, "axial": 2 * k, "centre": 1}
    # face-centred: three levels, all inside [-1, 1]
    for f in "ABCD"[:k]:
        assert sorted(set(d[f])) == [-1.0, 0.0, 1.0]
    # axial points: one factor at +-1, the others at 0
    ax = d[d.kind == "axial"]
    assert ((ax[list("ABCD"[:k])] != 0).sum(axis=1) == 1).all()


@pytest.mark.verifies(
    section="doe", claim="CCD axial distance α and centre points", reference="analytical", tolerance="exact"
)
def test_ccd_alpha_and_centre_points():
    d = central_composite("AB", alpha=1.5, center_points=3)
    assert len(d) == 4 + 4 + 3 and d.A.abs().max() == 1.5
    assert list(d.index[:2]) == ["q01", "q02"]
    with pytest.raises(DesignError):
        central_composite("AB", alpha=0)
    with pytest.raises(DesignError):
        central_composite("AA")


@pytest.mark.parametrize("k", [1, 2, 3, 4])
@pytest.mark.verifies(section="doe", claim="3^k design run count", reference="analytical", tolerance="exact")
def test_three_level_run_count(k):
    d = three_level("ABCD"[:k])
    assert len(d) == 3**k
    assert len(d.drop(columns="kind").drop_duplicates()) == 3**k
    assert (d.kind == "centre").sum() == 1 and (d.kind == "factorial").sum() == 2**k
    # first factor fastest
    assert list(d["A"].iloc[:3]) == [-1.0, 0.0, 1.0]


@pytest.mark.verifies(section="doe", claim="quadratic model terms", reference="analytical", tolerance="exact")
def test_quadratic_terms():
    labels = [t for t, _ in quadratic_terms("ABC")]
    assert labels == ["A", "B", "C", "AB", "AC", "BC", "A^2", "B^2", "C^2"]
    X = model_matrix(pd.DataFrame({"A": [2.0], "B": [3.0], "C": [5.0]}), "ABC")
    assert X.tolist() == [[1, 2, 3, 5, 6, 10, 15, 4, 9, 25]]


TRUE = {
    "mean": 10.0,
    "A": 1.5,
    "B": -2.0,
    "C": 0.25,
    "AB": 0.75,
    "AC": -0.5,
    "BC": 0.125,
    "A^2": 3.0,
    "B^2": -1.25,
    "C^2": 0.5,
}


def _truth(df):
    y = np.full(len(df), TRUE["mean"])
    for t, c in TRUE.items():
        if t == "mean":
            continue
        rep = t[0] * 2 if t.endswith("^2") else t
        term = np.ones(len(df))
        for ch in rep:
            term = term * df[ch].to_numpy()
        y = y + c * term
    return y


@pytest.mark.parametrize("make", [lambda: central_composite("ABC"), lambda: three_level("ABC")])
@pytest.mark.verifies(
    section="doe",
    claim="the quadratic fit recovers known coefficients exactly",
    reference="analytical",
    tolerance="1e-12",
)
def test_fit_recovers_known_quadratic_exactly(make):
    d = make()
    y = pd.Series(_truth(d), index=d.index)
    fit = fit_quadratic(d, y, "ABC", response="y", all_factors="ABCDEFGH")
    coefs = fit.to_frame().set_index("term")["coefficient"]
    for t, c in TRUE.items():
        assert coefs[t] == pytest.approx(c, abs=1e-12)
    assert fit.r2 == pytest.approx(1.0)
    assert np.abs(fit.residuals).max() < 1e-12
    assert fit.dof == len(d) - 10
    # the fitted function is an EmpiricalFunction over all eight letters, evaluated from the k used ones
    fn = fit.function
    assert fn.factors == tuple("ABCDEFGH")
    pt = {"A": 0.3, "B": -0.7, "C": 0.9}
    assert fn(pt) == pytest.approx(_truth(pd.DataFrame([pt]))[0])
    # and round-trips through JSON
    back = EmpiricalFunction.from_dict(json.loads(json.dumps(fn.to_dict())))
    assert back(pt) == pytest.approx(fn(pt))
    kinds = fit.to_frame().set_index("term")["kind"]
    assert kinds["A^2"] == "quadratic" and kinds["AB"] == "2fi" and kinds["A"] == "linear"


def test_two_level_design_cannot_fit_quadratic():
    d = central_composite("ABC")
    corners = d[d.kind != "axial"]
    with pytest.raises(DesignError, match="cannot estimate"):
        fit_quadratic(corners, np.ones(len(corners)), "ABC")


def _bowl(centre, scale=1.0, offset=5.0):
    """y = offset + scale * sum (x_i - c_i)^2 as an EmpiricalFunction."""
    fs = list(centre)
    coefs, reps = {}, {}
    intercept = offset + scale * sum(c * c for c in centre.values())
    for f, c in centre.items():
        coefs[f], reps[f] = -2.0 * scale * c, f
        coefs[f + "^2"], reps[f + "^2"] = scale, f + f
    return EmpiricalFunction("bowl", intercept, coefs, reps, tuple(fs))


@pytest.mark.verifies(
    section="doe",
    claim="optimum of a known bowl, inside the box and on its boundary",
    reference="analytical",
    tolerance="1e-5 (location), 1e-9 (value)",
)
def test_optimum_of_a_known_bowl_inside_and_on_the_boundary():
    inside = _bowl({"A": 0.31, "B": -0.47})
    out = optimise({"y": inside}, "AB", criterion="each", grid=11)
    row = out.loc["y"]
    assert row["A"] == pytest.approx(0.31, abs=1e-5) and row["B"] == pytest.approx(-0.47, abs=1e-5)
    assert row["objective"] == pytest.approx(5.0, abs=1e-9)
    assert row["on_boundary"] == ""
    outside = _bowl({"A": 1.8, "B": 0.2})  # minimum outside the box: the optimum sits on the face A = 1
    row = optimise({"y": outside}, "AB", criterion="each", grid=11).loc["y"]
    assert row["A"] == pytest.approx(1.0) and row["B"] == pytest.approx(0.2, abs=1e-5)
    assert row["on_boundary"] == "A"
    assert row["objective"] == pytest.approx(5.0 + 0.8**2, abs=1e-9)


@pytest.mark.verifies(
    section="doe",
    claim="canonical analysis: stationary point and nature of a bowl and a saddle",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_canonical_analysis_of_a_bowl_and_a_saddle():
    ca = canonical_analysis(_bowl({"A": 0.2, "B": -0.4, "C": 0.1}), "ABC")
    assert ca["nature"] == "minimum" and ca["inside_box"]
    assert ca["stationary_point"]["B"] == pytest.approx(-0.4)
    assert ca["value_at_stationary_point"] == pytest.approx(5.0)
    saddle = EmpiricalFunction("s", 0.0, {"A^2": 1.0, "B^2": -1.0}, {"A^2": "AA", "B^2": "BB"}, ("A", "B"))
    assert canonical_analysis(saddle, "AB")["nature"] == "saddle"


@pytest.mark.verifies(
    section="doe",
    claim="combined criterion balances two responses",
    reference="analytical; grid search",
    tolerance="1e-6",
)
def test_combined_criterion_balances_two_responses():
    # y1 grows with A, y2 falls with A; both 1 at A = 0: the min of max(y1, y2) is at their crossing
    y1 = EmpiricalFunction("y1", 1.0, {"A": 0.5}, {"A": "A"}, ("A", "B"))
    y2 = EmpiricalFunction("y2", 1.0, {"A": -0.25, "A^2": 0.25}, {"A": "A", "A^2": "AA"}, ("A", "B"))
    out = optimise({"y1": y1, "y2": y2}, "A", normalise_by={"y1": 1.0, "y2": 1.0}, grid=21, fixed={"B": 1.0})
    row = out.loc["max_normalised"]
    # crossing: 0.5 a = -0.25 a + 0.25 a^2 -> a = 0 or a = 3 (outside); the min over [-1, 1] of max(...)
    a = row["A"]
    assert row["objective"] == pytest.approx(max(1 + 0.5 * a, 1 - 0.25 * a + 0.25 * a * a))
    grid = np.linspace(-1, 1, 20001)
    best = np.maximum(1 + 0.5 * grid, 1 - 0.25 * grid + 0.25 * grid**2)
    assert row["objective"] == pytest.approx(best.min(), abs=1e-6)
    assert row["B"] == 1.0 and set(out.index) == {"y1", "y2", "max_normalised"}
