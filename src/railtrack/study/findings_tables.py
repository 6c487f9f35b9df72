"""The study's tables as the findings page reads them: the study directory, the centre run, the effects,
Markdown tables and the formatting of a stress or a level (:mod:`railtrack.study.findings`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES


def read_study(directory) -> dict:
    """The study tables of ``directory`` (a ``results/`` folder) as DataFrames."""
    d = Path(directory)
    out = {
        "design": pd.read_csv(d / "design" / "design.csv", index_col="run"),
        "responses": pd.read_csv(d / "responses.csv", index_col="run"),
        "effects": pd.read_csv(d / "effects.csv"),
        "curvature": pd.read_csv(d / "curvature.csv"),
    }
    if (d / "optimum.csv").exists():
        out["optimum"] = pd.read_csv(d / "optimum.csv")
    tables = {
        "box": d / "box_optimum.csv",
        "corners": d / "corners" / "corner_search.csv",
        "followup": d / "followup" / "optimum.csv",
        "alias_check": d / "alias_check" / "alias_check.csv",
    }
    for key, path in tables.items():
        if path.exists():
            out[key] = pd.read_csv(path)
    if "alias_check" in out and (d / "full" / "responses.csv").exists():
        out["full"] = pd.read_csv(d / "full" / "responses.csv", index_col="run")
    if (d / "discretisation" / "uncertainty.csv").exists():
        out["uncertainty"] = pd.read_csv(d / "discretisation" / "uncertainty.csv")
    return out


def factor_letters(design: pd.DataFrame):
    return [c for c in design.columns if len(c) == 1 and c.isalpha() and c.isupper()]


def centre_runs(design: pd.DataFrame) -> list:
    """Run ids with every coded factor at 0."""
    coded = design[factor_letters(design)]
    return list(coded.index[(coded == 0).all(axis=1)])


def fmt_value(value, response):
    return f"{RESPONSES[response].display(value):.4g}" if np.isfinite(value) else "–"


def centre_maxima(study: dict) -> pd.DataFrame:
    """Maxima of the centre run(s), with the section that carried each."""
    resp = study["responses"]
    runs = centre_runs(study["design"])
    rows = []
    for r in MAIN_RESPONSES + ("wheel_displacement",):
        if r not in resp or not runs:
            continue
        sec = next((f"{r}_{k}" for k in ("sleeper", "bay") if f"{r}_{k}" in resp), None)
        rows.append(
            {
                "response": r,
                "value": float(resp.loc[runs, r].mean()),
                "section": (f"{sec.rsplit('_', 1)[1]} {int(resp.loc[runs[0], sec])}" if sec else ""),
            }
        )
    return pd.DataFrame(rows)


def main_effects(study: dict) -> pd.DataFrame:
    """Main effects (rows: factor letters, columns: responses) from ``effects.csv``."""
    e = study["effects"]
    e = e[e["kind"] == "main"]
    return e.pivot(index="term", columns="response", values="effect")


def largest_effects(study: dict, n: int = 5) -> pd.DataFrame:
    """The ``n`` largest |effects| per response with the alias chain, Lenth PSE, ME and significance."""
    e = study["effects"]
    e = e[e["kind"] != "mean"].copy()
    e["abs"] = e["effect"].abs()
    return e.sort_values("abs", ascending=False).groupby("response", sort=False).head(n).drop(columns="abs")


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def best_levels_of(optimum: pd.DataFrame, letters, criterion="max_normalised"):
    row = optimum.set_index("criterion").loc[criterion]
    return " ".join(f"{k}{'+' if row[k] > 0 else '−' if row[k] < 0 else '0'}" for k in letters if k in row)


def criterion_label(criterion):
    return RESPONSES[criterion].symbol if criterion in RESPONSES else "largest σ / centre σ"


def significant_terms(study: dict, response: str) -> str:
    """The significant terms (alias chains) of ``response``, largest |effect| first; undecided ones marked."""
    e = study["effects"]
    e = e[(e["response"] == response) & (e["kind"] != "mean")].copy()
    if "decision" in e:
        keep = e["decision"].isin(["significant", "undecided"])
    else:
        keep = e["significant_me"].astype(bool)
    e = e[keep].assign(size=lambda d: d["effect"].abs()).sort_values("size", ascending=False)
    undecided = e["decision"].eq("undecided") if "decision" in e else pd.Series(False, index=e.index)
    return ", ".join(f"{a} (undecided)" if u else str(a) for a, u in zip(e["aliases"], undecided)) or "none"
