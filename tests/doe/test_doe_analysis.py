"""Tests of railtrack.doe analysis: effects, Lenth, curvature, empirical
functions and best levels."""

import json
from itertools import product

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from study_designs import standard_design

from railtrack.doe import (
    DesignError,
    EmpiricalFunction,
    FactorialDesign,
    analyse,
    best_levels,
    lenth,
    to_physical,
)

# Montgomery, Design and Analysis of Experiments, Example 6.2 (filtration rate,
# 2^4 full factorial), responses in standard order (1), a, b, ab, c, ...
FILTRATION = [45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96]
# Montgomery Table 6.11: effect estimates of that example
FILTRATION_EFFECTS = {
    "A": 21.625,
    "B": 3.125,
    "C": 9.875,
    "D": 14.625,
    "AB": 0.125,
    "AC": -18.125,
    "AD": 16.625,
    "BC": 2.375,
    "BD": -0.375,
    "CD": -1.125,
    "ABC": 1.875,
    "ABD": 4.125,
    "ACD": -1.625,
    "BCD": -2.625,
    "ABCD": 1.375,
}


@pytest.fixture(scope="module")
def d83c():
    return standard_design("2^(8-3)_IV", center_points=1)


def synthetic(design):
    """Responses with known coefficients (coded units).

    y1 = 10 + 3A - 2B + 1.5E + 0.5H + 0.8 AB + 0.4 CF + 0.7 EH + 0.9 A^2
    AB and CF are aliased (chain AB=CF=DG): its coefficient is 0.8 + 0.4 = 1.2.
    The pure quadratic 0.9 A^2 is 0.9 at every factorial run and 0 at the centre.
    y2 = 5 - 1 D + 2 G + 0.6 AD  (AD=BG chain), no curvature.
    """
    X = design.coded
    A, B, C, D, E, F, G, H = (X[c] for c in "ABCDEFGH")
    y1 = 10 + 3 * A - 2 * B + 1.5 * E + 0.5 * H + 0.8 * A * B + 0.4 * C * F + 0.7 * E * H + 0.9 * A**2
    y2 = 5 - 1 * D + 2 * G + 0.6 * A * D
    return pd.DataFrame({"y1": y1, "y2": y2})


# --------------------------------------------------------------------------- effects
@pytest.mark.verifies(
    section="doe",
    claim="effects and coefficients recovered exactly from a synthetic response",
    reference="analytical",
    tolerance="1e-12",
)
def test_effects_recovered_exactly(d83c):
    a = analyse(d83c, synthetic(d83c))
    t = a.effect_table("y1")
    expected_coef = {"A": 3, "B": -2, "E": 1.5, "H": 0.5, "AB=CF=DG": 0.8 + 0.4, "EH": 0.7}
    for term in t.index:
        if term == "mean":
            assert t.loc[term, "coefficient"] == pytest.approx(10.9)  # 10 + 0.9 A^2
            continue
        c = expected_coef.get(term, 0.0)
        assert t.loc[term, "coefficient"] == pytest.approx(c, abs=1e-12), term
        assert t.loc[term, "effect"] == pytest.approx(2 * c, abs=1e-12), term
    assert t.loc["AB=CF=DG", "kind"] == "2fi chain"
    assert t.loc["AB=CF=DG", "aliases"] == "AB=CF=DG"
    assert t.loc["A", "aliases"] == "A=BCF=BDG"
    assert len(t) == 32  # mean + 31 contrasts
    assert list(t["kind"].value_counts().sort_index()) == [20, 3, 8, 1]
    t2 = a.effect_table("y2")
    assert t2.loc["AD=BG", "effect"] == pytest.approx(1.2)
    assert t2.loc["G", "effect"] == pytest.approx(4.0)
    assert t2.loc["D", "effect"] == pytest.approx(-2.0)
    # significant by Lenth: exactly the non-zero ones (PSE = 0 here)
    assert set(a.significant_terms("y1")) == set(expected_coef)
    assert set(a.significant_terms("y2")) == {"D", "G", "AD=BG"}


@pytest.mark.verifies(
    section="doe",
    claim="an effect is the difference of the means at the two levels; coefficients are least squares",
    reference="second implementation (lstsq)",
    tolerance="1e-12",
)
def test_effect_is_difference_of_means(d83c):
    rng = np.random.default_rng(1)
    r = pd.DataFrame({"y": rng.normal(size=33)}, index=d83c.run_ids)
    a = analyse(d83c, r)
    X = d83c.coded.loc[d83c.factorial_runs]
    y = r.loc[d83c.factorial_runs, "y"]
    t = a.effect_table("y")
    for term, col in [("A", X.A), ("H", X.H), ("CD=FG", X.C * X.D), ("ACD", X.A * X.C * X.D)]:
        diff = y[col > 0].mean() - y[col < 0].mean()
        assert t.loc[term, "effect"] == pytest.approx(diff)
    # least-squares coefficients of the saturated model equal effect / 2
    cols = [np.ones(32)] + [d83c.column(c.term.split("=")[0]) for c in d83c.alias_classes()]
    beta = np.linalg.lstsq(np.column_stack(cols), y.to_numpy(), rcond=None)[0]
    np.testing.assert_allclose(beta[1:], t["coefficient"].to_numpy()[1:], atol=1e-12)


@pytest.mark.verifies(
    section="doe",
    claim="half fraction of a textbook example",
    reference="publication (Montgomery)",
    tolerance="pytest.approx default (1e-6)",
)
def test_montgomery_half_fraction_effects():
    # Montgomery Example 8.1: 2^(4-1), D = ABC (filtration rate); Table 8.4
    d = FactorialDesign.from_generators("ABCD", {"D": "ABC"})
    # standard order of the full 2^4 runs: index = a + 2b + 4c + 8d
    X = d.coded
    idx = ((X.A > 0) * 1 + (X.B > 0) * 2 + (X.C > 0) * 4 + (X.D > 0) * 8).to_numpy()
    r = pd.DataFrame({"rate": np.array(FILTRATION)[idx]}, index=X.index)
    t = analyse(d, r).effect_table("rate")
    expected = {"A": 19.0, "B": 1.5, "C": 14.0, "D": 16.5, "AB=CD": -1.0, "AC=BD": -18.5, "AD=BC": 19.0}
    assert set(t.index) == set(expected) | {"mean"}
    for term, e in expected.items():
        assert t.loc[term, "effect"] == pytest.approx(e)
    assert t.loc["mean", "coefficient"] == pytest.approx(70.75)


# --------------------------------------------------------------------------- Lenth
@pytest.mark.verifies(
    section="doe",
    claim="Lenth's PSE, ME and SME on Montgomery's 2^4 filtration example",
    reference="analytical (hand computation; Lenth 1989)",
    tolerance="1e-4 (t quantiles)",
)
def test_lenth_worked_example():
    """Hand computation on Montgomery's 2^4 filtration effects (m = 15).

    |c| sorted: 0.125 0.375 1.125 1.375 1.625 1.875 2.375 2.625 3.125 4.125
                9.875 14.625 16.625 18.125 21.625
    median = 2.625 (8th of 15), s0 = 1.5 * 2.625 = 3.9375, 2.5 s0 = 9.84375
    kept (|c| < 9.84375): the ten smallest (9.875 is just excluded),
    median of ten = (1.625 + 1.875) / 2 = 1.75, PSE = 1.5 * 1.75 = 2.625
    d = 15/3 = 5; t(0.975; 5) = 2.5706 -> ME = 6.748
    gamma = (1 + 0.95^(1/15)) / 2 = 0.998293; t(gamma; 5) = 5.2187 -> SME = 13.699
    (Lenth 1989, Table 1, m = 15: ME factor 2.57, SME factor 5.22)
    Active by ME: A, C, D, AC, AD (the textbook conclusion); by SME: A, D, AC, AD.
    """
    r = lenth(list(FILTRATION_EFFECTS.values()))
    assert r.m == 15 and r.df == 5
    assert r.s0 == pytest.approx(3.9375)
    assert r.pse == pytest.approx(2.625)
    assert r.t_me == pytest.approx(2.5706, abs=1e-4)
    assert r.t_sme == pytest.approx(5.2187, abs=1e-4)
    assert r.gamma == pytest.approx((1 + 0.95 ** (1 / 15)) / 2)
    assert r.me == pytest.approx(stats.t.ppf(0.975, 5) * 2.625)
    assert r.sme == pytest.approx(stats.t.ppf(r.gamma, 5) * 2.625)
    assert r.me == pytest.approx(6.748, abs=1e-3) and r.sme == pytest.approx(13.699, abs=1e-3)
    # Lenth's Table 1 multipliers for m = 7 and 31
    for m, me_f, sme_f in [(7, 3.76, 9.01), (31, 2.22, 4.22)]:
        rr = lenth(np.arange(1.0, m + 1))
        assert rr.t_me == pytest.approx(me_f, abs=0.01)
        assert rr.t_sme == pytest.approx(sme_f, abs=0.01)


@pytest.mark.verifies(
    section="doe",
    claim="Lenth significance and half-normal quantiles in a full analysis",
    reference="publication (Montgomery)",
    tolerance="pytest.approx default",
)
def test_lenth_in_analysis_of_full_2_4():
    d = FactorialDesign.full("ABCD")
    r = pd.DataFrame({"rate": FILTRATION}, index=d.factorial_runs)
    a = analyse(d, r)
    t = a.effect_table("rate")
    for term, e in FILTRATION_EFFECTS.items():
        assert t.loc[term, "effect"] == pytest.approx(e)
    assert t["lenth_pse"].iloc[0] == pytest.approx(2.625)
    assert set(a.significant_terms("rate", kinds=("main", "2fi chain", "higher-order"))) == {"A", "C", "D", "AC", "AD"}
    assert set(a.significant_terms("rate", rule="sme")) == {"A", "D", "AC", "AD"}
    # half-normal plot data: rank 1 = largest |effect|; quantiles increasing with |effect|
    hn = a.half_normal("rate")
    assert list(hn["term"])[-1] == "A" and list(hn["term"])[0] == "AB"
    q = stats.norm.ppf(0.5 + 0.5 * (np.arange(1, 16) - 0.5) / 15)
    np.testing.assert_allclose(hn["half_normal_quantile"], q)
    assert t.loc["A", "rank"] == 1 and t.loc["AB", "rank"] == 15


# --------------------------------------------------------------------------- curvature
@pytest.mark.verifies(
    section="doe",
    claim="curvature check with one centre run",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_curvature_single_centre_run(d83c):
    a = analyse(d83c, synthetic(d83c))
    c = a.curvature
    assert c.loc["y1", "factorial_mean"] == pytest.approx(10.9)
    assert c.loc["y1", "centre_mean"] == pytest.approx(10.0)
    assert c.loc["y1", "difference"] == pytest.approx(0.9)
    assert c.loc["y1", "relative_difference"] == pytest.approx(0.09)
    assert c.loc["y1", "ss_curvature"] == pytest.approx(32 * 1 * 0.81 / 33)
    assert bool(c.loc["y1", "curvature_significant"])
    assert c.loc["y2", "difference"] == 0 and not c.loc["y2", "curvature_significant"]
    assert c.loc["y1", "pure_error_df"] == 0
    assert c.loc["y1", "note"] == "single centre run: no pure error; judged against Lenth's PSE"


@pytest.mark.verifies(
    section="doe",
    claim="curvature judged against Lenth's PSE",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_curvature_rule_against_pse():
    d = FactorialDesign.full("ABCD", center_points=1)
    y = list(FILTRATION)
    pse = 2.625
    se = pse / 2 * np.sqrt(1 + 16 / 1)
    thr = stats.t.ppf(0.975, 5) * se  # 14.06
    ybar = np.mean(y)
    for centre, flagged in [(ybar - 0.9 * thr, False), (ybar - 1.1 * thr, True)]:
        r = pd.DataFrame({"rate": y + [centre]}, index=d.run_ids)
        c = analyse(d, r).curvature.loc["rate"]
        assert c["se_difference"] == pytest.approx(se)
        assert c["threshold"] == pytest.approx(thr)
        assert c["ratio_to_pse"] == pytest.approx(c["difference"] / pse)
        assert bool(c["curvature_significant"]) is flagged


@pytest.mark.verifies(
    section="doe",
    claim="curvature without centre runs, with replicated centres (pure error)",
    reference="analytical",
    tolerance="exact",
)
def test_curvature_without_and_with_replicated_centres():
    d = FactorialDesign.full("ABCD", center_points=2)
    r = pd.DataFrame({"rate": FILTRATION}, index=d.factorial_runs)
    c = analyse(d, r).curvature.loc["rate"]
    assert np.isnan(c["centre_mean"]) and "no centre runs" in c["note"]
    r = pd.DataFrame({"rate": FILTRATION + [70.0, 70.0]}, index=d.run_ids)
    c = analyse(d, r).curvature.loc["rate"]
    assert c["pure_error_df"] == 1 and c["pure_error_sd"] == 0
    assert "pure-error" in c["note"]


# --------------------------------------------------------------------------- empirical fn
@pytest.mark.verifies(
    section="doe",
    claim="empirical function in coded units, extrapolation flag",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_empirical_function_and_extrapolation(d83c):
    a = analyse(d83c, synthetic(d83c))
    f = a.empirical_function("y1", terms="significant")
    assert f.intercept == pytest.approx(10.9)
    assert set(f.coefficients) == {"A", "B", "E", "H", "AB=CF=DG", "EH"}
    assert f.representatives["AB=CF=DG"] == "AB"
    p = {"A": 0.5, "B": -1, "C": 0, "D": 0, "E": 1, "F": 0, "G": 0, "H": -0.5}
    expect = 10.9 + 3 * 0.5 - 2 * (-1) + 1.5 + 0.5 * (-0.5) + 1.2 * 0.5 * (-1) + 0.7 * (-0.5)
    assert f(p) == pytest.approx(expect)
    assert f(pd.Series(p)) == pytest.approx(expect)
    assert not f.extrapolating(p)
    q = dict(p, A=1.5)
    assert f.extrapolating(q) and f.extrapolation_flags(q)["A"]
    ev = f.evaluate(pd.DataFrame([p, q]))
    assert list(ev["extrapolating"]) == [False, True] and ev["extrapolated_factors"][1] == "A"
    # linear extrapolation is allowed
    assert f(q) == pytest.approx(expect + 3 * 1.0 + 1.2 * 1.0 * (-1))
    # chain attributed to another representative
    g = a.empirical_function("y1", terms=["A", "CF"])
    assert g.representatives == {"A": "A", "AB=CF=DG": "CF"}
    h = a.empirical_function("y1", terms="all", representatives={"AB=CF=DG": "DG"})
    assert h.representatives["AB=CF=DG"] == "DG" and len(h.coefficients) == 28
    with pytest.raises(KeyError):
        a.empirical_function("y1", terms=["XY"])
    with pytest.raises(ValueError):
        f({"A": 0})  # missing factors used by the function
    # serialisation
    d = json.loads(json.dumps(f.to_dict()))
    f2 = EmpiricalFunction.from_dict(d)
    assert f2(p) == pytest.approx(f(p))
    fr = f.to_frame()
    assert fr.iloc[0]["term"] == "mean" and len(fr) == 7


@pytest.mark.verifies(
    section="doe", claim="predicted against simulated at every design point", reference="analytical", tolerance="1e-12"
)
def test_predicted_vs_simulated(d83c):
    a = analyse(d83c, synthetic(d83c))
    pvs = a.predicted_vs_simulated
    assert list(pvs.columns[:6]) == ["run", "point", "response", "simulated", "predicted", "residual"]
    assert len(pvs) == 2 * 33
    fac = pvs[pvs.point == "factorial"]
    # main + all chains reproduce the factorial runs exactly (no higher-order terms in data)
    np.testing.assert_allclose(fac["residual"], 0, atol=1e-12)
    cen = pvs[(pvs.point == "centre") & (pvs.response == "y1")].iloc[0]
    assert cen["residual"] == pytest.approx(-0.9)  # the pure quadratic shows up at the centre


@pytest.mark.verifies(
    section="doe", claim="prediction from physical levels", reference="identity", tolerance="pytest.approx default"
)
def test_predict_physical(d83c):
    a = analyse(d83c, synthetic(d83c))
    f = a.empirical_function("y2", terms="all")
    levels = {c: (0.0, 10.0) for c in "ABCDEFGH"}
    phys = to_physical(d83c.coded.loc[["r05"]], levels).iloc[0]
    assert f.predict_physical(phys, levels) == pytest.approx(a.responses.loc["r05", "y2"])


# --------------------------------------------------------------------------- best levels
def all_vertices(factors):
    return pd.DataFrame(list(product((-1.0, 1.0), repeat=len(factors))), columns=list(factors))


def brute_min(fn, factors):
    V = all_vertices(factors)
    y = fn(V).to_numpy()
    i = int(np.flatnonzero(y <= y.min() + 1e-12)[0])  # first minimum (lexicographic)
    return y[i], tuple(V.iloc[i])


@pytest.mark.verifies(
    section="doe",
    claim="best levels per response and combined",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_best_levels_each_and_combined(d83c):
    a = analyse(d83c, synthetic(d83c))
    fns = {r: a.empirical_function(r, terms="significant") for r in ("y1", "y2")}
    bl = best_levels(fns, criterion="each")
    for r, fn in fns.items():
        y, v = brute_min(fn, "ABCDEFGH")
        assert bl.loc[r, "objective"] == pytest.approx(y)
        assert tuple(bl.loc[r, list("ABCDEFGH")]) == v
        assert bl.loc[r, f"predicted_{r}"] == pytest.approx(y)
    # y1 minimum: A=-1, B=+1, E=-1 (1.5E + 0.7EH with H: 0.5H - 0.7H at E=-1 -> H=+1)
    assert bl.loc["y1", "A"] == -1 and bl.loc["y1", "B"] == 1 and bl.loc["y1", "E"] == -1
    assert bl.loc["y1", "objective"] == pytest.approx(10.9 - 3 - 2 - 1.5 + 0.5 - 1.2 - 0.7)
    assert bl.loc["y1", "free_factors"] == "CDFG"
    norm = {"y1": 10.0, "y2": 5.0}
    bc = best_levels(fns, criterion="max_normalised", normalise_by=norm)
    assert list(bc.index) == ["y1", "y2", "max_normalised"]
    V = all_vertices("ABCDEFGH")
    best = np.maximum(fns["y1"](V) / 10.0, fns["y2"](V) / 5.0).min()
    assert bc.loc["max_normalised", "objective"] == pytest.approx(best)
    row = bc.loc["max_normalised"]
    assert max(row["normalised_y1"], row["normalised_y2"]) == pytest.approx(best)


@pytest.mark.verifies(
    section="doe",
    claim="the combined optimum in the box can be interior (grid search, local polish)",
    reference="analytical",
    tolerance="pytest.approx default",
)
def test_best_levels_box_can_be_interior():
    f1 = EmpiricalFunction("u", 1.0, {"A": 1.0}, {}, ("A", "B"))
    f2 = EmpiricalFunction("v", 1.0, {"A": -1.0, "B": 0.5}, {}, ("A", "B"))
    vert = best_levels({"u": f1, "v": f2}, criterion="max_normalised", normalise_by={"u": 1.0, "v": 1.0})
    box = best_levels({"u": f1, "v": f2}, criterion="max_normalised", normalise_by={"u": 1.0, "v": 1.0}, region="box")
    # vertices: best is A=-1,B=-1 -> max(0, 1.5) = 1.5 or A=+1 -> max(2, ...) ; box: LP optimum
    assert vert.loc["max_normalised", "objective"] == pytest.approx(1.5)
    # box: min_x max(1 + A, 1 - A + 0.5 B) -> B = -1, A = -0.25, value 0.75
    assert box.loc["max_normalised", "objective"] == pytest.approx(0.75)
    assert box.loc["max_normalised", "A"] == pytest.approx(-0.25)
    assert "grid" in box.loc["max_normalised", "method"]
    # each response alone: the box optimum of a multilinear function is a vertex
    assert box.loc["u", "objective"] == vert.loc["u", "objective"] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="positive"):
        best_levels({"u": f1}, criterion="max_normalised", normalise_by={"u": -1.0})
    # with an interaction the combined box optimum is found locally, never worse than a vertex
    f3 = EmpiricalFunction("w", 1.0, {"A": -1.0, "AB": 0.3}, {"AB": "AB"}, ("A", "B"))
    fns = {"u": f1, "w": f3}
    v3 = best_levels(fns, criterion="max_normalised", normalise_by={"u": 1, "w": 1})
    b3 = best_levels(fns, criterion="max_normalised", normalise_by={"u": 1, "w": 1}, region="box")
    assert "local polish" in b3.loc["max_normalised", "method"]
    assert b3.loc["max_normalised", "objective"] < v3.loc["max_normalised", "objective"]
    x = b3.loc["max_normalised", ["A", "B"]].to_dict()
    assert b3.loc["max_normalised", "objective"] == pytest.approx(max(f1(x), f3(x)))


# --------------------------------------------------------------------------- input errors
def test_bad_responses(d83c):
    r = synthetic(d83c)
    with pytest.raises(DesignError, match="lack factorial run"):
        analyse(d83c, r.drop(index="r07"))
    with pytest.raises(DesignError, match="not in the design"):
        analyse(d83c, r.rename(index={"r07": "x7"}))
    bad = r.copy()
    bad["txt"] = "a"
    with pytest.raises(DesignError, match="not numeric"):
        analyse(d83c, bad)
    # centre runs are optional
    a = analyse(d83c, r.drop(index="c1"))
    assert a.curvature.loc["y1", "n_centre"] == 0
