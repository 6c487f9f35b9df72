"""The study's findings as a Markdown page, generated from the tables under ``results/``.

:func:`study_findings` reads ``design/design.csv``, ``responses.csv``, ``effects.csv``,
``curvature.csv`` and ``optimum.csv`` of one study directory and writes the centre run's
maxima, the largest effects per response with their Lenth limits, the curvature check,
the best levels with predicted and confirmation values, and the runs flagged by the
steadiness check (:func:`railtrack.dynamics.stresses.steadiness`). Given a second study (the
paper's method, ``config/paper.yaml``) it adds a table of both: centre maxima, main
effects and best levels. Nothing here is typed by hand, so the page cannot go stale.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES, STRESSES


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


def _letters(design: pd.DataFrame):
    return [c for c in design.columns if len(c) == 1 and c.isalpha() and c.isupper()]


def centre_runs(design: pd.DataFrame) -> list:
    """Run ids with every coded factor at 0."""
    coded = design[_letters(design)]
    return list(coded.index[(coded == 0).all(axis=1)])


def _fmt(value, response):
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


def _md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def _best_levels(optimum: pd.DataFrame, letters, criterion="max_normalised"):
    row = optimum.set_index("criterion").loc[criterion]
    return " ".join(f"{k}{'+' if row[k] > 0 else '−' if row[k] < 0 else '0'}" for k in letters if k in row)


def study_findings(
    directory,
    paper_directory=None,
    title="What the default study finds",
    bogie_directory=None,
    paper_hybrid_directory=None,
) -> str:
    """Markdown findings of the study in ``directory`` (and, if given and present, the paper's method)."""
    st = read_study(directory)
    letters = _letters(st["design"])
    resp = st["responses"]
    lines = [f"# {title}", "", f"Generated from `{Path(directory).as_posix()}/` by `railtrack.study.findings`.", ""]

    lines += ["## Centre run", ""]
    cm = centre_maxima(st)
    lines.append(
        _md_table(
            ["response", "maximum", "unit", "section"],
            [
                [RESPONSES[r].symbol, _fmt(v, r), RESPONSES[r].display_unit, s]
                for r, v, s in cm[["response", "value", "section"]].itertuples(index=False)
            ],
        )
    )
    factorial = [r for r in resp.index if r not in centre_runs(st["design"]) and r in st["design"].index]
    rel = st["uncertainty"].set_index("response")["relative_uncertainty"] if "uncertainty" in st else {}
    spans = [
        f"{RESPONSES[r].symbol} {_fmt(resp.loc[factorial, r].min(), r)}–{_fmt(resp.loc[factorial, r].max(), r)} "
        f"{RESPONSES[r].display_unit}" + (f" (each ± {100 * rel[r]:.2g} %)" if r in rel else "")
        for r in MAIN_RESPONSES
        if r in resp
    ]
    lines += ["", f"Across the {len(factorial)} factorial runs: " + ", ".join(spans) + ".", ""]

    lines += ["## Largest effects (low → high level)", ""]
    rows = []
    for r, g in largest_effects(st).groupby("response", sort=False):
        if r not in RESPONSES:
            continue
        lab, scale, unit = RESPONSES[r].symbol, RESPONSES[r].scale, RESPONSES[r].display_unit
        for t in g.itertuples(index=False):
            rows.append(
                [
                    lab,
                    t.aliases,
                    f"{t.effect * scale:+.4g} {unit}",
                    f"{t.lenth_pse * scale:.3g}",
                    f"{t.lenth_me * scale:.3g}",
                    ("yes" if t.significant_me else "no")
                    if not isinstance(getattr(t, "decision", None), str)
                    else {"significant": "yes", "not significant": "no"}.get(t.decision, t.decision),
                ]
            )
    lines += [_md_table(["response", "term (alias chain)", "effect", "Lenth PSE", "ME", "significant"], rows), ""]
    if "uncertainty" in st:
        lines += discretisation_section(st)

    lines += ["## Curvature check (factorial mean against the centre run)", ""]
    cu = st["curvature"]
    cols = ["factorial_mean", "centre_mean", "relative_difference", "ratio_to_pse", "curvature_significant"]
    cols = [c for c in cols if c in cu.columns]
    lines += [
        _md_table(
            ["response"] + cols,
            [
                [RESPONSES[row["response"]].symbol if row["response"] in RESPONSES else row["response"]]
                + [f"{row[c]:.4g}" if isinstance(row[c], float) else row[c] for c in cols]
                for _, row in cu.iterrows()
            ],
        ),
        "",
    ]

    if "optimum" in st:
        lines += best_levels_section(st["optimum"], letters, dict(rel))

    if "box" in st or "followup" in st:
        lines += box_optimum_section(st, letters, dict(rel))
    if "full" in st:
        lines += full_factorial_section(st, letters)
    if "corners" in st:
        lines += corner_search_section(st["corners"], st, letters)
    comparison = Path(directory) / "solver_comparison.md"  # `snakemake -c2 solver_comparison` (solver_comparison.py)
    if comparison.exists():
        lines += [comparison.read_text().rstrip(), ""]

    lines += ["## Steadiness of the zone maxima (start-up transient, end effects)", ""]
    if "steady" in resp:
        bad = resp[~resp["steady"].astype(bool)]
        lines.append(
            f"{len(bad)} of {len(resp)} runs flagged (criterion: `evaluation.steady_tolerance`)."
            + ("" if bad.empty else " " + "; ".join(f"{i}: {f}" for i, f in bad["steady_flags"].items()))
        )
    else:
        lines.append("The runs carry no steadiness check.")
    lines.append("")

    if paper_directory is not None and (Path(paper_directory) / "responses.csv").exists():
        lines += paper_comparison(st, read_study(paper_directory), letters)
    if (
        paper_directory is not None
        and paper_hybrid_directory is not None
        and (Path(paper_directory) / "responses.csv").exists()
        and (Path(paper_hybrid_directory) / "responses.csv").exists()
    ):
        lines += paper_comparison(
            read_study(paper_directory),
            read_study(paper_hybrid_directory),
            letters,
            label="seed's hybrid (paper_hybrid.yaml)",
            title="## The seed's hybrid (residual terms in the stresses only, Hertz contact) against the paper's method",
            base_label="paper's method",
        )
        lines += hybrid_section(paper_directory, paper_hybrid_directory, directory)
    if bogie_directory is not None and (Path(bogie_directory) / "responses.csv").exists():
        lines += paper_comparison(
            st,
            read_study(bogie_directory),
            letters,
            label="M62 bogie",
            title="## The M62 bogie against the single wheel",
        )
    return "\n".join(lines) + "\n"


def discretisation_section(st: dict) -> list[str]:
    """Markdown lines: each response's discretisation uncertainty and the terms it leaves undecided."""
    u = st["uncertainty"]
    e = st["effects"]
    lines = ["## Discretisation uncertainty (wider mode band, finer mesh)", ""]
    rows = []
    for t in u.itertuples(index=False):
        if t.response not in RESPONSES:
            continue
        g = e[(e["response"] == t.response) & (e["kind"] != "mean")] if "decision" in e else e.iloc[:0]
        band = g["discretisation_uncertainty"].dropna()
        undecided = list(g.loc[g["decision"] == "undecided", "aliases"]) if "decision" in g else []
        r = RESPONSES[t.response]
        rows.append(
            [
                r.symbol,
                f"± {100 * t.relative_uncertainty:.2g} %",
                f"{100 * t.largest_modes_change:.2g} %",
                f"{100 * t.largest_mesh_change:.2g} %",
                f"± {band.iloc[0] * r.scale:.3g} {r.display_unit}" if len(band) else "–",
                ", ".join(undecided) or "none",
            ]
        )
    runs = ", ".join(sorted(set(u["run"]))) if "run" in u else ""
    lines += [
        _md_table(
            [
                "response",
                "each run",
                "mode band",
                "mesh",
                "each effect",
                "undecided terms (significance flips within it)",
            ],
            rows,
        ),
        "",
        "*each run*: the largest change of a run's maximum (the two refinements in quadrature) over the refined "
        f"design runs (largest at {runs}); *mode band* and *mesh*: the largest change from each refinement alone; "
        "*each effect*: the uncertainty of an effect (a contrast of the factorial runs, the runs' uncertainties "
        "taken as independent). `effects.csv` columns `discretisation_uncertainty` and `decision`.",
        "",
    ]
    return lines


def corner_search_section(cs: pd.DataFrame, st: dict, letters) -> list[str]:
    """Markdown lines: the corner search's best corner per criterion, its runs, and the full 2^k if run."""
    from railtrack.study.confirmation import corner_levels, levels_text

    n_design = int((st["design"]["kind"] == "factorial").sum()) if "kind" in st["design"] else 0
    n_confirm = len(st.get("optimum", []))
    runs = int(cs["search_runs"].iloc[0])
    n_corners = 2 ** len(letters)
    rel = dict(st["uncertainty"].set_index("response")["relative_uncertainty"]) if "uncertainty" in st else {}
    lines = ["## Best corner found with the solver (`snakemake -c2 corner_search`)", ""]
    has_full = "full_best" in cs
    rows = []
    for _, row in cs.iterrows():
        crit = row["criterion"]
        scale = RESPONSES[crit].scale if crit in RESPONSES else 1.0
        unit = RESPONSES[crit].display_unit if crit in RESPONSES else ""
        cells = [
            _criterion_label(crit),
            levels_text(corner_levels(row["start"], letters), letters),
            levels_text(corner_levels(row["best"], letters), letters),
            f"{row['start_objective'] * scale:.4g} → {row['objective'] * scale:.4g} {unit}".strip(),
            str(int(row["moves"])),
        ]
        u = rel.get(crit, np.nan) if crit in RESPONSES else max(rel.values(), default=np.nan)
        gain = 1 - row["objective"] / row["start_objective"]
        cells.append(
            "–"
            if not np.isfinite(u) or gain == 0
            else f"{100 * gain:.2g} % {'<' if gain < u else '>'} ± {100 * u:.2g} %"
        )
        if has_full:
            cells += [
                levels_text(corner_levels(row["full_best"], letters), letters),
                f"{row['full_objective'] * scale:.4g} {unit}".strip(),
                "yes" if bool(row["found_true_best"]) else f"no (rank {int(row['rank_in_full'])})",
            ]
        rows.append(cells)
    header = ["criterion", "start (predicted best)", "best found", "simulated", "moves", "gain vs discretisation"]
    if has_full:
        header += [f"best of all {n_corners} (full factorial)", "its value", "same"]
    lines += [
        _md_table(header, rows),
        "",
        f"The search took {runs} runs beyond the {n_design} design runs and the {n_confirm} confirmation runs "
        f"({int(cs['corners_known'].iloc[0])} corners simulated, {int(cs['rounds'].iloc[0])} rounds of parallel runs) "
        f"against {n_corners} for the full factorial. The best corner found is a local best: no single factor "
        "flip improves it. *gain vs discretisation*: the search's gain over the predicted corner's run against "
        "the response's discretisation uncertainty (for the combined criterion the largest of the stresses'; a gain "
        "below it is not resolved by the model).",
        "",
    ]
    if has_full:
        found = int(cs["found_true_best"].astype(bool).sum())
        lines += [f"Against the full factorial: {found} of {len(cs)} criteria found the true best corner.", ""]
    return lines


def box_optimum_section(st: dict, letters, relative_uncertainty=None) -> list[str]:
    """Markdown lines: the best point inside the box [-1, 1]^k per criterion, corner or interior, beside
    the run at it: the study's two-level surface (``box_optimum.csv``) and, once `followup` has run, its
    quadratic surface (``followup/optimum.csv``)."""
    from railtrack.study.confirmation import levels_text

    lines = ["## Best point inside the box [−1, 1]^8: predicted and simulated", ""]
    rows, unphysical = [], []
    surfaces = [("box", "two-level (the study's empirical functions)"), ("followup", "quadratic (`followup`)")]
    for key, surface in surfaces:
        if key not in st:
            continue
        table = st[key]
        if key == "followup":  # one run, the combined criterion's: the other rows are predictions only
            table = table[table["verdict"] != "not simulated"]
        for _, row in table.iterrows():
            inside = [k for k in letters if k in row and abs(float(row[k])) < 1 - 1e-9]
            point = f"interior in {''.join(inside)}" if inside else "corner"
            rows.append(
                [_criterion_label(row["criterion"]), surface, point, levels_text(row, [k for k in letters if k in row])]
                + _prediction_cells(row, relative_uncertainty or {}, unphysical)
            )
    first = RESPONSES[STRESSES[0]]
    header = [f"{first.symbol} pred. / run [{first.display_unit}]"] + [RESPONSES[r].symbol for r in STRESSES[1:]]
    lines += [
        _md_table(
            ["criterion", "surface", "point", "levels"] + header + ["run − pred.", "in Lenth ME", "verdict"], rows
        ),
        "",
        "Each row is a run at its point. A single stress's two-level function is multilinear (main effects and "
        "products of distinct factors), so its minimum over the box is at a corner: the best corner of the table "
        "above, simulated by its confirmation run. The largest normalised stress is the largest of several such "
        "functions and can have its minimum inside the box, where two of them cross: *interior in …* names the "
        "factors set between their levels (coded value in *levels*; a rail section between R65 and R75 "
        "interpolates its section properties). An interior point is an interpolation of the fitted surface, not "
        "a run of the design.",
        "",
    ]
    if "box" in st and "optimum" in st:  # the interior point's run against the best corner's
        from railtrack.study.confirmation import COMBINED, centre_values

        box, corner = st["box"].set_index("criterion"), st["optimum"].set_index("criterion")
        if COMBINED in box.index and COMBINED in corner.index and box.loc[COMBINED, "point"] == "interior":
            b, c = float(box.loc[COMBINED, "simulated_objective"]), float(corner.loc[COMBINED, "simulated_objective"])
            text = (
                f"Largest σ / centre σ simulated at the interior point {b:.4g}, at the best corner {c:.4g} "
                f"(confirmation run): the interior point is {abs(100 * (b / c - 1)):.2g} % "
                f"{'lower' if b < c else 'higher'}"
            )
            rel = relative_uncertainty or {}
            norm = centre_values(st["responses"], st["design"], [r for r in STRESSES if f"simulated_{r}" in box])
            if "full" in st:  # every corner simulated: the interior point against the true best corner
                from railtrack.study.corner_search import objective

                f = float(st["full"].apply(lambda v: objective(COMBINED, v, norm), axis=1).min())
                text += (
                    f", and {abs(100 * (b / f - 1)):.2g} % {'lower' if b < f else 'higher'} than the best of all "
                    f"{len(st['full'])} corners ({f:.4g}, full factorial)"
                )
            binding = max(norm, key=lambda r: float(box.loc[COMBINED, f"simulated_{r}"]) / norm[r])
            if binding in rel:
                text += (
                    f"; its binding stress there, {RESPONSES[binding].symbol}, carries a discretisation uncertainty "
                    f"of ± {100 * rel[binding]:.2g} %"
                )
            lines += [text + ".", ""]
    from railtrack.study.confirmation import curved_responses

    curved = [RESPONSES[r].symbol for r in curved_responses(st["curvature"])]
    if curved:
        lines += [
            f"The centre run shows curvature in {', '.join(curved)} (curvature check above): a two-level design "
            "estimates one curvature contrast for all factors together and cannot place it on a factor, so the "
            "two-level surface interpolates linearly between the levels; the run at the point is the answer"
            + (
                " (the follow-up's quadratic surface places it on its factors)."
                if "followup" in st
                else ", and `snakemake -c2 followup` fits a quadratic surface on the leading factors."
            ),
            "",
        ]
    if unphysical:
        lines += [f"¹ {'; '.join(unphysical)}: the fit falls below zero there: no prediction printed.", ""]
    return lines


def _prediction_cells(row, rel, unphysical) -> list[str]:
    """The cells *pred. / run* per stress, the criterion's difference in % and in Lenth ME and the verdict;
    an unphysical prediction (below 0) is not printed, its row goes to ``unphysical``."""

    def run_value(v, r):
        u = rel.get(r, 0.0)
        return f"{_fmt(v, r)} ± {_fmt(u * v, r)}" if u > 0.01 and np.isfinite(v) else _fmt(v, r)

    vals = []
    for r in STRESSES:
        p, s_ = row.get(f"predicted_{r}", np.nan), row.get(f"simulated_{r}", np.nan)
        if not np.isfinite(p) and f"predicted_{r}" in row:
            unphysical.append(f"{_criterion_label(row['criterion'])} row, {RESPONSES[r].symbol}")
            vals.append(f"no prediction¹ / {run_value(s_, r)}")
        else:
            vals.append(f"{_fmt(p, r)} / {run_value(s_, r)}")
    diff = row.get("objective_difference_percent", np.nan)
    me = row.get("objective_difference_me", np.nan)
    return vals + [
        f"{diff:+.1f} %" if np.isfinite(diff) else "–",
        f"{me:+.1f}" if np.isfinite(me) else "–",
        row.get("verdict", ""),
    ]


def full_factorial_section(st: dict, letters) -> list[str]:
    """Markdown lines: the full 2^k (``alias_check``): the best of all simulated corners per criterion beside
    the fraction's predicted best corner, and the fraction's significant estimates against the full effects."""
    from railtrack.doe import FactorialDesign
    from railtrack.study.confirmation import COMBINED, centre_values, corner_id, corner_levels, levels_text
    from railtrack.study.corner_search import objective

    full = st["full"]
    coded = FactorialDesign.full(letters).coded
    corner_of = {run: corner_id(coded.loc[run].to_dict(), letters) for run in full.index}
    names = [r for r in STRESSES if r in full]
    norm = centre_values(st["responses"], st["design"], names)
    n = len(full)
    lines = [f"## The full 2^{len(letters)} factorial (`snakemake -c2 alias_check`: all {n} corners simulated)", ""]
    rows = []
    op = st["optimum"].set_index("criterion") if "optimum" in st else pd.DataFrame()
    for crit in [*names, COMBINED]:
        values = full.apply(lambda v: objective(crit, v, norm), axis=1)
        best = values.idxmin()
        scale = RESPONSES[crit].scale if crit in RESPONSES else 1.0
        unit = RESPONSES[crit].display_unit if crit in RESPONSES else ""
        cells = [
            _criterion_label(crit),
            levels_text(corner_levels(corner_of[best], letters), letters),
            f"{values[best] * scale:.4g} {unit}".strip(),
        ]
        if crit in op.index and all(abs(float(op.loc[crit, k])) == 1 for k in letters):
            predicted = corner_id({k: op.loc[crit, k] for k in letters}, letters)
            run = next(r for r, c in corner_of.items() if c == predicted)
            cells += [
                levels_text(corner_levels(predicted, letters), letters),
                f"{values[run] * scale:.4g} {unit}".strip(),
                str(int((values < values[run]).sum()) + 1),
            ]
        else:
            cells += ["–", "–", "–"]
        rows.append(cells)
    lines += [
        _md_table(
            [
                "criterion",
                f"best of all {n} corners",
                "simulated",
                "fraction's predicted best",
                "simulated",
                "its rank",
            ],
            rows,
        ),
        "",
        f"With the full factorial present, the best corners are simulated, not predicted: *best of all {n} corners* "
        "is the answer among the corners; *its rank* places the fraction's predicted best corner (the best-levels "
        f"table) among all {n} (1 = the true best).",
        "",
    ]
    if "alias_check" in st:
        ac = st["alias_check"]
        sig = ac[ac["significant_in_fraction"].astype(bool) & (ac["term"] != "mean")]
        rows = []
        for t in sig.itertuples(index=False):
            if t.response not in STRESSES:
                continue
            r = RESPONSES[t.response]
            rows.append(
                [
                    r.symbol,
                    t.term,
                    f"{t.estimate * r.scale:+.4g}",
                    f"{t.leader_effect * r.scale:+.4g}",
                    f"{(t.aliased_sum - t.leader_effect) * r.scale:+.3g}",
                    f"{t.largest_member} ({t.largest_effect * r.scale:+.3g})",
                    r.display_unit,
                ]
            )
        lines += [
            "The fraction's significant estimates against the full factorial's effects (`alias_check.csv`):",
            "",
            _md_table(
                [
                    "response",
                    "term",
                    "fraction's estimate",
                    "full effect of the term",
                    "its aliases' sum",
                    "largest member",
                    "unit",
                ],
                rows,
            ),
            "",
            "*its aliases' sum*: what the words aliased with the term add to the fraction's estimate (the full "
            "factorial's effects of those words).",
            "",
        ]
    return lines


def _criterion_label(criterion):
    return RESPONSES[criterion].symbol if criterion in RESPONSES else "largest σ / centre σ"


def best_levels_section(op: pd.DataFrame, letters, relative_uncertainty=None) -> list[str]:
    """Markdown lines: each criterion's best levels, prediction beside its confirmation run (± its
    discretisation uncertainty where it exceeds 1 %), the verdict and which rows rest on extrapolation to
    corners outside the fraction."""
    from railtrack.study.confirmation import levels_text

    lines = ["## Best levels: predicted and simulated", ""]
    rows, unphysical = [], []
    for _, row in op.iterrows():
        where = row.get("design_run", "")
        where = f"run {where}" if isinstance(where, str) and where else "outside the fraction"
        rows.append(
            [_criterion_label(row["criterion"]), levels_text(row, [k for k in letters if k in row]), where]
            + _prediction_cells(row, relative_uncertainty or {}, unphysical)
        )
    first = RESPONSES[STRESSES[0]]
    header = [f"{first.symbol} pred. / run [{first.display_unit}]"] + [RESPONSES[r].symbol for r in STRESSES[1:]]
    lines += [
        _md_table(["criterion", "levels", "levels are"] + header + ["run − pred.", "in Lenth ME", "verdict"], rows),
        "",
        "Each row's levels went through the solver (the confirmation run). *run − pred.* compares the criterion "
        "itself (its stress, or the largest normalised stress); *in Lenth ME* divides that difference by the "
        "response's Lenth margin of error (`effects.csv`); *confirmed* means within one margin.",
        "",
    ]
    outside = [
        _criterion_label(c)
        for c, w in zip(op["criterion"], op.get("design_run", [""] * len(op)))
        if not (isinstance(w, str) and w)
    ]
    if outside:
        lines += [
            f"Rows resting on extrapolation to corners outside the fraction: {', '.join(outside)}. Their predictions "
            "assume that every interaction aliased away is zero and that the response is linear between the levels; "
            "the simulated values are the answer.",
            "",
        ]
    if unphysical:
        lines += [
            f"¹ {'; '.join(unphysical)}: the linear fit falls below zero there, which the maximum of a tension "
            "cannot; it has left its range of validity, so no prediction is printed.",
            "",
        ]
    return lines


def paper_comparison(
    default: dict,
    paper: dict,
    letters,
    label="paper's method",
    title="## The paper's method against the default",
    base_label="default",
) -> list[str]:
    """Markdown lines: another study (the paper's method, the bogie) against the default: maxima, main
    effects, best levels; ``label`` names the other study's column."""
    lines = [title, ""]
    cd, cp = centre_maxima(default).set_index("response"), centre_maxima(paper).set_index("response")
    rows = [
        [
            f"{RESPONSES[r].symbol} [{RESPONSES[r].display_unit}]",
            _fmt(cd.loc[r, "value"], r),
            _fmt(cp.loc[r, "value"], r),
            f"{100 * (cp.loc[r, 'value'] / cd.loc[r, 'value'] - 1):+.2f} %",
        ]
        for r in MAIN_RESPONSES
        if r in cd.index and r in cp.index
    ]
    lines += ["Centre run maxima:", "", _md_table(["response", base_label, label, "difference"], rows), ""]
    ed, ep = main_effects(default), main_effects(paper)
    rows = []
    for r in MAIN_RESPONSES:
        if r not in ed or r not in ep:
            continue
        lab, scale, unit = RESPONSES[r].symbol, RESPONSES[r].scale, RESPONSES[r].display_unit
        for k in ed.index:
            rows.append([lab, k, f"{ed.loc[k, r] * scale:+.4g}", f"{ep.loc[k, r] * scale:+.4g}", unit])
    lines += [
        "Main effects (low → high level):",
        "",
        _md_table(["response", "factor", base_label, label, "unit"], rows),
        "",
    ]
    rows = []
    for r in MAIN_RESPONSES:
        if r in ed and r in ep:
            rows.append([RESPONSES[r].symbol, significant_terms(default, r), significant_terms(paper, r)])
    lines += [
        "Significant terms (alias chains; *undecided*: the significance flips within the discretisation uncertainty):",
        "",
        _md_table(["response", base_label, label], rows),
        "",
    ]
    if "optimum" in default and "optimum" in paper:
        rows = []
        for name, st in ((base_label, default), (label, paper)):
            row = st["optimum"].set_index("criterion").loc["max_normalised"]
            rows.append(
                [name, _best_levels(st["optimum"], letters)]
                + [_fmt(row.get(f"simulated_{r}", np.nan), r) for r in STRESSES]
                + [row.get("verdict", "")]
            )
        first = RESPONSES[STRESSES[0]]
        lines += [
            "Best levels (largest stress / centre value) and their confirmation run:",
            "",
            _md_table(
                ["study", "levels", f"{first.symbol} run [{first.display_unit}]"]
                + [RESPONSES[r].symbol for r in STRESSES[1:]]
                + ["verdict"],
                rows,
            ),
            "",
        ]
    return lines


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


def wheel_ratio_in_zone(run_file) -> dict:
    """x_a/x_stat of one run over its evaluated zone: ``min``, ``mean``, ``max``."""
    import xarray as xr

    from railtrack.plotting.hybrid import zone_limits

    with xr.open_dataset(run_file) as ds:
        lo, hi = zone_limits(ds)
        x = ds.wheel_position.values
        v = ds.wheel_displacement_normalised.values[(x >= lo) & (x <= hi)]
    return {"min": float(v.min()), "mean": float(v.mean()), "max": float(v.max())}


def rigid_hybrid_refusal(model_file) -> str:
    """The model check's refusal of the hybrid with rigid contact, for the model in ``model_file``."""
    from railtrack.errors import ModelError
    from railtrack.io.modelfile import read_model

    try:
        read_model(model_file, [("wheel.contact", "rigid")])
    except ModelError as error:
        return str(error).split(": ", 1)[1] if str(error).startswith(str(model_file)) else str(error)
    return ""


def hybrid_section(paper_directory, hybrid_directory, directory) -> list[str]:
    """Markdown lines: x_a/x_stat of the two centre runs (the seed's section 6) and why the hybrid has Hertz
    contact (the model check's own refusal of the rigid one)."""
    paper, hybrid = Path(paper_directory), Path(hybrid_directory)
    centre = centre_runs(pd.read_csv(hybrid / "design" / "design.csv", index_col="run"))
    if not centre or not (paper / "runs" / f"{centre[0]}.nc").exists():
        return []
    run = centre[0]
    rows = []
    for label, d in (("paper's method (residual terms in the interaction)", paper), ("seed's hybrid", hybrid)):
        q = wheel_ratio_in_zone(d / "runs" / f"{run}.nc")
        rows.append([label, f"{q['min']:.3f}", f"{q['mean']:.3f}", f"{q['max']:.3f}"])
    figure = Path(directory) / "figures" / "paper_hybrid_wheel.png"
    lines = [
        f"x_a/x_stat of the centre run ({run}) over the evaluated zone:",
        "",
        _md_table(["study", "min", "mean", "max"], rows),
        "",
        "With the kept modes only in the interaction the wheel displacement oscillates about a level below the "
        "static one, as the seed's section 6 describes (the quasi-static part of the truncated modes is left out "
        "of the interaction); with the residual terms it oscillates about 1"
        + (f" (figure `{figure.as_posix()}`)." if figure.exists() else "."),
        "",
    ]
    refusal = rigid_hybrid_refusal(hybrid / "runs" / f"{run}.yaml")
    if refusal:
        lines += [
            "The hybrid runs with Hertz contact because the hybrid with the paper's rigid contact is refused by the "
            f"model check: “{refusal}”. The comparison therefore changes the contact too (rigid → Hertz).",
            "",
        ]
    return lines


def write_findings(directory, out_path, paper_directory=None, bogie_directory=None, paper_hybrid_directory=None) -> str:
    """Write :func:`study_findings` to ``out_path`` atomically; returns the text."""
    from railtrack.io.atomic import write_text

    text = study_findings(
        directory, paper_directory, bogie_directory=bogie_directory, paper_hybrid_directory=paper_hybrid_directory
    )
    write_text(text, out_path)
    return text


FINDINGS_BEGIN = (
    "<!-- findings:begin: generated from results/findings.md"
    " by `python -m railtrack.study.findings docs/findings.md` -->"
)
FINDINGS_END = "<!-- findings:end -->"


def page_with_findings(page: str, findings_text: str, demote: int = 1) -> str:
    """``page`` with the block between :data:`FINDINGS_BEGIN` and :data:`FINDINGS_END` replaced by the findings.

    The findings' headings are demoted by ``demote`` levels to sit under the page's own section.

    Raises
    ------
    ValueError
        If the page does not hold each marker exactly once, in order.
    """
    if (
        page.count(FINDINGS_BEGIN) != 1
        or page.count(FINDINGS_END) != 1
        or page.index(FINDINGS_BEGIN) > page.index(FINDINGS_END)
    ):
        raise ValueError(f"the page must hold {FINDINGS_BEGIN!r} and then {FINDINGS_END!r}, once each")
    lines = [("#" * demote + line) if line.startswith("#") else line for line in findings_text.strip().splitlines()]
    head, rest = page.split(FINDINGS_BEGIN)
    _, tail = rest.split(FINDINGS_END)
    return head + FINDINGS_BEGIN + "\n" + "\n".join(lines) + "\n" + FINDINGS_END + tail


def main(argv=None) -> int:
    """``python -m railtrack.study.findings docs/findings.md [results/findings.md]``: copy the findings page into a
    page that holds the findings markers (the committed docs/findings.md)."""
    import argparse

    from railtrack.io.atomic import write_text

    p = argparse.ArgumentParser(prog="python -m railtrack.study.findings", description=main.__doc__)
    p.add_argument("page", help="markdown page holding the findings markers (docs/findings.md)")
    p.add_argument("findings", nargs="?", default="results/findings.md")
    p.add_argument("--demote", type=int, default=1, help="heading levels added to the findings page (default 1)")
    args = p.parse_args(argv)
    text = page_with_findings(Path(args.page).read_text(), Path(args.findings).read_text(), demote=args.demote)
    write_text(text, args.page)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
