"""The periodic study's conclusions against the default solver's (the findings page's solver comparison).

:func:`solver_comparison` reads two study directories (``results/`` of the default study and of the same
design run with ``solver.method: periodic``, ``config/periodic.yaml``) and sets their conclusions side by
side: for every response and factor the main effect of each, their difference, and whether the two agree on
its sign and on the study's decision about it (``effects.csv``: significant, not significant, uncertain);
then the centre maxima, the main effects and the best levels as the other comparisons of the findings page
(:func:`railtrack.study.findings.paper_comparison`). Nothing is typed by hand.

    python -m railtrack.study.solver_comparison results results/periodic -o results/solver_comparison.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES
from railtrack.study.findings_papers import paper_comparison
from railtrack.study.findings_tables import factor_letters, md_table, read_study

__all__ = ["conclusions_table", "solver_comparison", "write_solver_comparison"]

TITLE = "## The periodic steady state against the default solver"


def conclusions_table(default: dict, periodic: dict) -> pd.DataFrame:
    """One row per response and main effect: both effects, the difference, and whether sign and decision agree.

    ``relative_difference`` is (periodic - default) / |default|; ``decision`` is the study's column of
    ``effects.csv`` (absent in older tables: then only the signs are compared).
    """
    cols = ["response", "term", "effect"] + [c for c in ("decision", "rank") if c in default["effects"]]
    d = default["effects"].loc[lambda e: e["kind"] == "main", cols]
    p = periodic["effects"].loc[lambda e: e["kind"] == "main", [c for c in cols if c in periodic["effects"]]]
    t = d.merge(p, on=["response", "term"], suffixes=("_default", "_periodic"), how="outer")
    t = t[t["response"].isin(MAIN_RESPONSES)].reset_index(drop=True)
    t["difference"] = t["effect_periodic"] - t["effect_default"]
    with np.errstate(divide="ignore", invalid="ignore"):
        t["relative_difference"] = t["difference"] / t["effect_default"].abs()
    t["same_sign"] = np.sign(t["effect_default"]) == np.sign(t["effect_periodic"])
    if "decision_default" in t and "decision_periodic" in t:
        t["same_decision"] = t["decision_default"] == t["decision_periodic"]
    return t


def solver_comparison(default_dir, periodic_dir) -> tuple[str, pd.DataFrame]:
    """The Markdown section and the conclusions table (:func:`conclusions_table`) of the two studies."""
    default, periodic = read_study(default_dir), read_study(periodic_dir)
    t = conclusions_table(default, periodic)
    lines = [TITLE, ""]
    n = len(t)
    sign = int(t["same_sign"].sum())
    summary = f"Main effects: {sign} of {n} have the same sign with both solvers"
    if "same_decision" in t:
        summary += f", the study's decision agrees on {int(t['same_decision'].sum())} of {n}"
    k = t["relative_difference"].abs().idxmax() if n and t["relative_difference"].notna().any() else None
    if k is not None:
        row = t.loc[k]
        summary += (
            f"; the largest relative difference is {100 * row['relative_difference']:+.1f} % "
            f"({RESPONSES[row['response']].symbol}, factor {row['term']})"
        )
    lines += [summary + ".", ""]
    differ = t[~t["same_sign"] | (~t["same_decision"] if "same_decision" in t else False)]
    if len(differ):
        rows = []
        for _, r in differ.iterrows():
            res = RESPONSES[r["response"]]
            rows.append(
                [
                    res.symbol,
                    r["term"],
                    f"{r['effect_default'] * res.scale:+.4g}",
                    f"{r['effect_periodic'] * res.scale:+.4g}",
                    res.display_unit,
                    r.get("decision_default", ""),
                    r.get("decision_periodic", ""),
                ]
            )
        header = ["response", "factor", "default", "periodic", "unit", "decision default", "decision periodic"]
        lines += ["Where the conclusions differ:", "", md_table(header, rows), ""]
    lines += paper_comparison(
        default, periodic, factor_letters(default["design"]), label="periodic", title="### Maxima, effects, best levels"
    )
    return "\n".join(lines), t


def write_solver_comparison(default_dir, periodic_dir, markdown_path, csv_path=None) -> str:
    """Write the section (Markdown) and, if ``csv_path``, the conclusions table atomically; returns the text."""
    from railtrack.io.atomic import write_text
    from railtrack.io.tables import write_csv

    text, table = solver_comparison(default_dir, periodic_dir)
    write_text(text + "\n", markdown_path)
    if csv_path is not None:
        write_csv(table, csv_path, index=False)
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("default", type=Path, help="results directory of the default study")
    ap.add_argument("periodic", type=Path, help="results directory of the study with solver.method periodic")
    ap.add_argument("-o", "--output", type=Path, required=True, help="Markdown file to write")
    ap.add_argument("--csv", type=Path, help="conclusions table (CSV) to write")
    args = ap.parse_args(argv)
    print(write_solver_comparison(args.default, args.periodic, args.output, args.csv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
