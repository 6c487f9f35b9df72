"""The solver comparison of the findings page (railtrack.study.solver_comparison) on two small studies."""

from __future__ import annotations

import pandas as pd

from railtrack.study.findings_tables import read_study
from railtrack.study.solver_comparison import conclusions_table, solver_comparison, write_solver_comparison

RESPONSES = ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force"]


def _study(path, effects, decisions):
    """A results directory with the tables read_study reads: two factors, four runs and a centre run."""
    (path / "design").mkdir(parents=True)
    pd.DataFrame(
        {
            "run": ["r1", "r2", "r3", "r4", "c1"],
            "kind": ["factorial"] * 4 + ["centre"],
            "A": [-1, 1, -1, 1, 0],
            "B": [-1, -1, 1, 1, 0],
        }
    ).to_csv(path / "design" / "design.csv", index=False)
    pd.DataFrame({"run": ["r1", "r2", "r3", "r4", "c1"], **{r: [1e6, 2e6, 3e6, 4e6, 2.5e6] for r in RESPONSES}}).to_csv(
        path / "responses.csv", index=False
    )
    rows = [{"response": r, "term": "mean", "kind": "mean", "effect": None, "decision": None} for r in RESPONSES]
    for (r, term), e in effects.items():
        rows.append(
            {
                "response": r,
                "term": term,
                "kind": "main",
                "aliases": term,
                "effect": e,
                "lenth_pse": 1e3,
                "lenth_me": 3e3,
                "significant_me": decisions[(r, term)] == "significant",
                "decision": decisions[(r, term)],
            }
        )
    pd.DataFrame(rows).to_csv(path / "effects.csv", index=False)
    pd.DataFrame({"response": RESPONSES, "curvature_significant": False}).to_csv(path / "curvature.csv", index=False)
    return path


def test_the_comparison_finds_the_effects_whose_sign_or_decision_differs(tmp_path):
    effects = {(r, t): (1e5 if t == "A" else -2e4) for r in RESPONSES for t in "AB"}
    decisions = {k: "significant" if k[1] == "A" else "not significant" for k in effects}
    other = dict(effects)
    other[("sigma_sleeper_centre", "B")] = 1e4  # the sign flips
    other[("sigma_rail", "A")] = 1.1e5  # 10 % larger, same sign and decision
    other_decisions = dict(decisions)
    other_decisions[("contact_force", "B")] = "significant"
    default = _study(tmp_path / "default", effects, decisions)
    periodic = _study(tmp_path / "periodic", other, other_decisions)

    t = conclusions_table(read_study(default), read_study(periodic)).set_index(["response", "term"])
    assert len(t) == 8
    assert not t.loc[("sigma_sleeper_centre", "B"), "same_sign"]
    assert t["same_sign"].sum() == 7
    assert not t.loc[("contact_force", "B"), "same_decision"] and t["same_decision"].sum() == 7
    assert abs(t.loc[("sigma_rail", "A"), "relative_difference"] - 0.1) < 1e-12
    assert abs(t.loc[("sigma_sleeper_centre", "B"), "relative_difference"] - 1.5) < 1e-12  # (1e4 + 2e4) / 2e4

    text, _ = solver_comparison(default, periodic)
    assert "7 of 8 have the same sign" in text and "agrees on 7 of 8" in text
    assert "+150.0 %" in text  # the largest relative difference, named
    differ = text.split("Where the conclusions differ:")[1].split("###")[0]
    assert differ.count("\n| ") == 3  # the header and the two rows that differ, no other
    out = tmp_path / "comparison.md"
    csv = tmp_path / "comparison.csv"
    write_solver_comparison(default, periodic, out, csv)
    assert out.read_text().startswith("## The periodic steady state against the default solver")
    assert len(pd.read_csv(csv)) == 8


def test_identical_studies_agree_everywhere(tmp_path):
    effects = {(r, t): 1e5 for r in RESPONSES for t in "AB"}
    decisions = dict.fromkeys(effects, "significant")
    a = _study(tmp_path / "a", effects, decisions)
    b = _study(tmp_path / "b", effects, decisions)
    text, t = solver_comparison(a, b)
    assert t["same_sign"].all() and t["same_decision"].all() and (t["difference"] == 0).all()
    assert "Where the conclusions differ" not in text


def test_the_findings_page_carries_the_section_once_written(tmp_path):
    from railtrack.study.findings import study_findings

    effects = {(r, t): 1e5 for r in RESPONSES for t in "AB"}
    decisions = dict.fromkeys(effects, "significant")
    default = _study(tmp_path / "default", effects, decisions)
    periodic = _study(tmp_path / "periodic", effects, decisions)
    assert "against the default solver" not in study_findings(default)
    write_solver_comparison(default, periodic, default / "solver_comparison.md")
    assert "## The periodic steady state against the default solver" in study_findings(default)


def test_the_page_of_a_periodic_study_says_so(tmp_path):
    from railtrack.study.findings import study_findings

    effects = {(r, t): 1e5 for r in RESPONSES for t in "AB"}
    decisions = dict.fromkeys(effects, "significant")
    periodic = _study(tmp_path / "periodic", effects, decisions)
    default = _study(tmp_path / "default", effects, decisions)
    for path, method in ((periodic, "periodic"), (default, "modal")):
        table = pd.read_csv(path / "responses.csv")
        table["solver_method"] = method
        table.to_csv(path / "responses.csv", index=False)
    assert "Every run of this study is the periodic steady state" in study_findings(periodic)
    assert "periodic steady state" not in study_findings(default)
