"""The discretisation uncertainty: refined models, the uncertainty per response, undecided terms."""

import numpy as np
import pandas as pd
import pytest

from railtrack.errors import ModelError
from railtrack.study.discretisation import check_runs, decide, refined_model, relative_uncertainty, uncertainty_table
from railtrack.study.models import model_at

CONFIG = {
    "factors": {"A": {"name": "k_pad", "key": "track.pad.stiffness", "low": 1.0e8, "high": 3.0e8}},
    "base_model": {"solver": {"n_modes": 40}},
}


def test_refined_models_widen_the_mode_band_or_refine_the_mesh_only():
    m = model_at(CONFIG, {"A": 1})
    modes, mesh = refined_model(m, "modes", 1.5, 2), refined_model(m, "mesh", 1.5, 2)
    assert modes["solver"]["n_modes"] == 60 and modes["track"] == m["track"]
    assert mesh["track"]["rail"]["elements_per_bay"] == 2 * m["track"]["rail"]["elements_per_bay"]
    assert mesh["track"]["sleeper"]["elements_per_segment"] == 2 * m["track"]["sleeper"]["elements_per_segment"]
    assert mesh["solver"] == m["solver"]
    with pytest.raises(ValueError, match="kind must be"):
        refined_model(m, "time_step", 1.5, 2)
    with pytest.raises(ModelError, match=r"discretisation.runs = \['r99'\]"):
        check_runs(["r99"], ["r01", "r02"])


def test_uncertainty_is_the_largest_change_in_quadrature():
    base = pd.DataFrame({"s": [100.0, 200.0]}, index=["r01", "r02"])
    refined = {("r01", "modes"): {"s": 103.0}, ("r01", "mesh"): {"s": 96.0}, ("r02", "modes"): {"s": 201.0}}
    u = relative_uncertainty(uncertainty_table(base, refined, ["s"])).set_index("response").loc["s"]
    assert u.relative_uncertainty == pytest.approx(0.05)  # sqrt(0.03^2 + 0.04^2) at r01
    assert (
        u.run == "r01"
        and u.largest_modes_change == pytest.approx(0.03)
        and u.largest_mesh_change == pytest.approx(0.04)
    )


def test_a_term_whose_significance_flips_within_the_uncertainty_is_undecided():
    runs = [f"r{i:02d}" for i in range(1, 9)]
    responses = pd.DataFrame({"s": np.full(8, 1.0)}, index=runs)
    # u_e = 2/8 * sqrt(8 * (0.1 * 1)^2) = 0.0707
    effects = pd.DataFrame(
        {
            "response": "s",
            "term": ["mean", "A", "B", "C", "D"],
            "kind": ["mean", "main", "main", "main", "main"],
            "effect": [np.nan, 1.0, 0.52, 0.45, 0.1],
            "lenth_me": 0.5,
            "significant_me": [False, True, True, False, False],
        }
    )
    out = decide(effects, responses, runs, {"s": 0.1}, "me").set_index("term")
    assert out.loc["A", "discretisation_uncertainty"] == pytest.approx(2 / 8 * np.sqrt(8 * 0.01))
    assert list(out.decision) == ["", "significant", "undecided", "undecided", "not significant"]
    # without an uncertainty the decision is Lenth's
    plain = decide(effects, responses, runs, {}, "me").set_index("term")
    assert list(plain.decision[1:]) == ["significant", "significant", "not significant", "not significant"]


def test_refined_periodic_models_refine_the_samples_and_the_bloch_phases():
    # the periodic solver reads neither n_modes nor the mesh: refining those would report a zero uncertainty
    m = model_at(CONFIG, {"A": 1})
    m["solver"]["method"] = "periodic"
    modes, mesh = refined_model(m, "modes", 1.5, 2), refined_model(m, "mesh", 1.5, 2)
    samples, bays = m["solver"].get("periodic_samples", 64), m["solver"].get("periodic_bays", 32)
    assert modes["solver"]["periodic_samples"] == 96 == 1.5 * samples and modes["track"] == m["track"]
    assert mesh["solver"]["periodic_bays"] == 2 * bays and mesh["track"] == m["track"]
    assert modes["solver"]["periodic_bays"] == bays and mesh["solver"]["periodic_samples"] == samples
    assert refined_model(m, "modes", 1.7, 2)["solver"]["periodic_samples"] == 110  # 108.8 rounded up to even
