"""A fraction's estimates against the full factorial (railtrack.doe.alias_check), synthetic responses."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from study_designs import standard_design

from railtrack.doe import (
    DesignError,
    FactorialDesign,
    alias_comparison,
    analyse,
    chain_members,
    fraction_responses,
    full_effects,
)

LETTERS = list("ABCDEFGH")


def _model_response(full, terms, noise=0.0, seed=0):
    """y = 100 + sum_w (e_w / 2) x_w over the full factorial (effects e_w given)."""
    y = np.full(full.n_runs, 100.0)
    for w, e in terms.items():
        y = y + e / 2.0 * full.column(w)
    if noise:
        y = y + np.random.default_rng(seed).normal(0.0, noise, full.n_runs)
    return pd.Series(y, index=full.factorial_runs)


TERMS = {
    "A": 8.0,
    "C": -5.0,
    "F": 3.0,
    "AB": 2.0,
    "CF": -0.5,
    "DG": 1.25,
    "AE": 0.75,
    "BCF": 0.4,
    "ABCD": -0.3,
    "ACEGH": 0.2,
}


@pytest.fixture(scope="module")
def full():
    return FactorialDesign.full(LETTERS)


@pytest.fixture(scope="module")
def data(full):
    return pd.DataFrame(
        {"y": _model_response(full, TERMS), "z": _model_response(full, {"B": 1.0, "AC": 0.5}, noise=0.1, seed=3)}
    )


@pytest.mark.verifies(
    section="doe", claim="full-factorial effects recover a synthetic model", reference="analytical", tolerance="1e-12"
)
def test_full_effects_recover_the_model(full, data):
    eff = full_effects(full, data)
    assert len(eff) == 256  # mean + 255 contrasts
    assert (eff.kind == "2fi").sum() == 28 and (eff.kind == "main").sum() == 8
    assert eff.loc["mean", "y"] == pytest.approx(100.0)
    for w in eff.index[1:]:
        assert eff.loc[w, "y"] == pytest.approx(TERMS.get(w, 0.0), abs=1e-12)
    with pytest.raises(DesignError):
        full_effects(standard_design("2^(8-3)_IV"), data)


def test_fraction_points_are_a_subset_with_the_study_run_ids(full, data):
    frac = standard_design("2^(8-3)_IV", center_points=1)
    sub = fraction_responses(frac, full, data)
    assert list(sub.index) == frac.factorial_runs
    # the same coded point in both designs
    coded_full = full.coded
    for run in ("r01", "r17", "r32"):
        pt = frac.coded.loc[run]
        match = (coded_full == pt).all(axis=1)
        assert match.sum() == 1
        assert sub.loc[run, "y"] == data.loc[match[match].index[0], "y"]


@pytest.mark.parametrize("name", ["2^(8-3)_IV", "2^(8-2)_V"])
@pytest.mark.verifies(
    section="doe",
    claim="each fraction estimate is the sum of all its aliased full-factorial effects",
    reference="identity",
    tolerance="1e-10 of the scale",
)
def test_estimate_equals_the_sum_of_all_aliased_effects(full, data, name):
    frac = standard_design(name)
    eff = full_effects(full, data)
    fa = analyse(frac, fraction_responses(frac, full, data))
    table = alias_comparison(frac, eff, fa.effects)
    assert len(table) == 2 * frac.n_runs  # two responses x (mean + n_runs - 1 contrasts)
    scale = np.abs(table.estimate).max()
    assert np.abs(table.identity_error).max() < 1e-10 * scale
    # parts add up
    parts = table.main_sum + table.two_factor_sum + table.higher_order_sum
    assert np.allclose(parts, table.aliased_sum)


@pytest.mark.verifies(
    section="doe", claim="which chain holds which interaction", reference="analytical", tolerance="1e-12"
)
def test_which_chain_holds_which_interaction(full, data):
    frac = standard_design("2^(8-3)_IV")
    eff = full_effects(full, data)
    fa = analyse(frac, fraction_responses(frac, full, data))
    t = alias_comparison(frac, eff, fa.effects).set_index(["response", "term"])
    ab = t.loc[("y", "AB=CF=DG")]
    # the chain AB=CF=DG holds AB + CF + DG = 2 - 0.5 + 1.25 and no 3fi+ term of the model
    mem = chain_members(frac, eff, ["y"])
    chain = mem[mem.term == "AB=CF=DG"]
    assert set(chain[chain.order == 2].member.str.lstrip("-")) == {"AB", "CF", "DG"}
    assert ab.two_factor_sum == pytest.approx(2.0 - 0.5 + 1.25)
    assert ab.largest_member == "AB" and ab.higher_order_sum == pytest.approx(0.0, abs=1e-12)
    # ABCD = DF * ABCF = CG * ABDG: the 4fi sits in the chain CG=DF, which the 2fis leave empty
    cg = t.loc[("y", "CG=DF")]
    assert cg.two_factor_sum == pytest.approx(0.0, abs=1e-12) and cg.higher_order_sum == pytest.approx(-0.3)
    assert cg.estimate == pytest.approx(-0.3)
    # main effect A carries BCF (a 3fi alias, +0.4 here)
    a = t.loc[("y", "A")]
    assert a.main_sum == pytest.approx(8.0) and a.higher_order_sum == pytest.approx(0.4)
    assert a.estimate == pytest.approx(8.4)
    # the clear 2fi AE holds only AE among the 2fis
    ae = t.loc[("y", "AE")]
    assert ae.two_factor_sum == pytest.approx(0.75) and ae.members.startswith("AE:")
    # the mean row: fraction mean = grand mean + coefficients of the defining words (ACEGH: 0.2 / 2)
    m = t.loc[("y", "mean")]
    assert m.estimate == pytest.approx(100.0 + 0.1)
    assert m.identity_error == pytest.approx(0.0, abs=1e-10)


def test_without_fraction_effects_the_estimate_is_the_identity(full, data):
    frac = standard_design("2^(8-3)_IV")
    t = alias_comparison(frac, full_effects(full, data), responses=["y"])
    assert (t.identity_error == 0).all() and set(t.response) == {"y"}
