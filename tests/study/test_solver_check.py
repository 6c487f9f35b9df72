"""The solver check's comparison of two response tables (railtrack.study.solver_check), on the study's
2^(8-3) design with synthetic responses: a known linear model for the direct runs and controlled
errors for the modal ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from railtrack.io.studyconfig import load_study_config
from railtrack.study.config_keys import with_defaults
from railtrack.study.models import build_design
from railtrack.study.solver_check import compare_conclusions, compare_maxima, direct_model

CONFIG = with_defaults(load_study_config([Path(__file__).resolve().parents[2] / "config" / "config.yaml"]))
NAMES = ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"]
STRESS_CONFIG = CONFIG | {"analysis": CONFIG["analysis"] | {"responses": NAMES}}  # the study analysing the stresses


@pytest.fixture(scope="module")
def design():
    return build_design(CONFIG)


def responses(design, noise=0.0, seed=0):
    """sigma = base (1 + 0.1 A - 0.05 F + 0.03 AB) with a few per mille of noise: three large effects."""
    x = design.coded
    rng = np.random.default_rng(seed)
    base = {"sigma_rail_seat": 3e6, "sigma_sleeper_centre": 1.6e6, "sigma_rail": 4e7}
    out = pd.DataFrame(
        {
            r: v * (1 + 0.1 * x.A - 0.05 * x.F + 0.03 * x.A * x.B + noise * rng.standard_normal(len(x)))
            for r, v in base.items()
        },
        index=x.index,
    )
    out["steady_flags"] = ""
    return out


def test_direct_model_sets_the_solver_and_leaves_the_study_model_alone():
    model = {"track": {"n_bays": 36}, "solver": {"method": "modal", "n_modes": 116}}
    out = direct_model(model, 2.5e-5)
    assert out["solver"] == {"method": "direct", "n_modes": 116, "time_step": 2.5e-5}
    assert model["solver"]["method"] == "modal" and out["track"] == model["track"]


@pytest.mark.verifies(
    section="output",
    claim="the solver check's differences, tolerance and steadiness flags per run",
    reference="analytical (synthetic runs)",
    tolerance="1e-12",
)
def test_maxima_differences_against_the_run_and_the_centre_run(design):
    direct = responses(design, noise=0.003)
    modal = direct.copy()
    modal.loc["r05", "sigma_sleeper_centre"] *= 1.02  # 2 % off in one run
    modal.loc["r07", "sigma_rail"] *= 1 - 0.004  # inside 0.5 %
    modal.loc["r05", "steady_flags"] = "sigma_sleeper_centre:transient,sigma_rail:edge"
    t = compare_maxima(modal, direct, NAMES, "c1", 0.005).set_index(["run", "response"])
    assert len(t) == len(direct) * len(NAMES)
    row = t.loc[("r05", "sigma_sleeper_centre")]
    assert row.relative_difference == pytest.approx(0.02, rel=1e-12)
    assert row.difference == pytest.approx(0.02 * direct.loc["r05", "sigma_sleeper_centre"], rel=1e-12)
    centre = direct.loc["c1", "sigma_sleeper_centre"]
    assert row.centre_relative_difference == pytest.approx(row.difference / centre, rel=1e-12)
    assert not row.within_tolerance and not row.modal_steady
    # the flag names sigma_rail, not sigma_rail_seat: a prefix is not a match
    assert not t.loc[("r05", "sigma_rail"), "modal_steady"] and t.loc[("r05", "sigma_rail_seat"), "modal_steady"]
    assert t.loc[("r07", "sigma_rail"), "within_tolerance"]
    assert t.within_tolerance.sum() == len(t) - 1
    with pytest.raises(ValueError, match="r01"):
        compare_maxima(modal.drop("r01"), direct, NAMES, "c1", 0.005)


@pytest.mark.verifies(
    section="output",
    claim="a uniform 1e-4 error leaves the conclusions; one run's error moves every effect by 2 error / N",
    reference="analytical",
    tolerance="5 %; 1e-9",
)
def test_same_conclusions_from_a_small_uniform_error(design):
    direct = responses(design, noise=0.003)
    modal = direct.copy()
    modal[NAMES] *= 1 + 1e-4
    maxima = compare_maxima(modal, direct, NAMES, "c1", 0.005)
    out = compare_conclusions(STRESS_CONFIG, design, modal, direct, maxima)
    c = out["conclusions"].set_index("response")
    assert c.same_significant_terms.all() and c.same_largest_effect.all()
    assert (c.runs_beyond_tolerance == 0).all()
    assert (c.significant_modal_only.fillna("") == "").all()
    largest = c.loc["sigma_rail", "largest_abs_effect"]
    assert largest == pytest.approx(0.2 * 4e7, rel=0.02)  # effect of A: 2 x 0.1 x base
    assert c.loc["sigma_rail", "max_abs_effect_difference"] == pytest.approx(1e-4 * largest, rel=0.05)
    assert out["best_levels"].same.all()


@pytest.mark.verifies(
    section="output",
    claim="a uniform 1e-4 error leaves the conclusions; one run's error moves every effect by 2 error / N",
    reference="analytical",
    tolerance="5 %; 1e-9",
)
def test_an_error_in_one_run_changes_the_significant_terms(design):
    direct = responses(design, noise=0.0005)
    modal = direct.copy()
    # a 3 % error in one run moves all 31 contrasts by 2 x error / 32, far above this noise: Lenth's PSE
    # changes, and with it which of the small effects count as significant
    modal.loc["r03", "sigma_sleeper_centre"] *= 1.03
    maxima = compare_maxima(modal, direct, NAMES, "c1", 0.005)
    out = compare_conclusions(STRESS_CONFIG, design, modal, direct, maxima)
    c = out["conclusions"].set_index("response")
    assert c.loc["sigma_sleeper_centre", "runs_beyond_tolerance"] == 1
    assert c.loc["sigma_sleeper_centre", "worst_run"] == "r03"
    assert not c.loc["sigma_sleeper_centre", "same_significant_terms"]
    only = [c.loc["sigma_sleeper_centre", k] for k in ("significant_modal_only", "significant_direct_only")]
    assert any(isinstance(t, str) and t for t in only)
    assert c.loc["sigma_rail", "same_significant_terms"] and c.loc["sigma_rail_seat", "same_significant_terms"]
    # one run's error moves every effect by 2 x error / N
    err = 0.03 * direct.loc["r03", "sigma_sleeper_centre"]
    assert c.loc["sigma_sleeper_centre", "max_abs_effect_difference"] == pytest.approx(2 * err / 32, rel=1e-9)
