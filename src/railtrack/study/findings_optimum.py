"""The findings page's sections on the answer: the best levels with their confirmation runs, the best point
inside the box, the corner search and the full factorial (:mod:`railtrack.study.findings`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from railtrack.model.responses import RESPONSES, STRESSES
from railtrack.study.findings_tables import criterion_label, fmt_value, md_table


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
            [criterion_label(row["criterion"]), levels_text(row, [k for k in letters if k in row]), where]
            + _prediction_cells(row, relative_uncertainty or {}, unphysical)
        )
    first = RESPONSES[STRESSES[0]]
    header = [f"{first.symbol} pred. / run [{first.display_unit}]"] + [RESPONSES[r].symbol for r in STRESSES[1:]]
    lines += [
        md_table(["criterion", "levels", "levels are"] + header + ["run − pred.", "in Lenth ME", "verdict"], rows),
        "",
        "Each row's levels went through the solver (the confirmation run). *run − pred.* compares the criterion "
        "itself (its stress, or the largest normalised stress); *in Lenth ME* divides that difference by the "
        "response's Lenth margin of error (`effects.csv`); *confirmed* means within one margin.",
        "",
    ]
    outside = [
        criterion_label(c)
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


def _prediction_cells(row, rel, unphysical) -> list[str]:
    """The cells *pred. / run* per stress, the criterion's difference in % and in Lenth ME and the verdict;
    an unphysical prediction (below 0) is not printed, its row goes to ``unphysical``."""

    def run_value(v, r):
        u = rel.get(r, 0.0)
        return f"{fmt_value(v, r)} ± {fmt_value(u * v, r)}" if u > 0.01 and np.isfinite(v) else fmt_value(v, r)

    vals = []
    for r in STRESSES:
        p, s_ = row.get(f"predicted_{r}", np.nan), row.get(f"simulated_{r}", np.nan)
        if not np.isfinite(p) and f"predicted_{r}" in row:
            unphysical.append(f"{criterion_label(row['criterion'])} row, {RESPONSES[r].symbol}")
            vals.append(f"no prediction¹ / {run_value(s_, r)}")
        else:
            vals.append(f"{fmt_value(p, r)} / {run_value(s_, r)}")
    diff = row.get("objective_difference_percent", np.nan)
    me = row.get("objective_difference_me", np.nan)
    return vals + [
        f"{diff:+.1f} %" if np.isfinite(diff) else "–",
        f"{me:+.1f}" if np.isfinite(me) else "–",
        row.get("verdict", ""),
    ]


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
                [criterion_label(row["criterion"]), surface, point, levels_text(row, [k for k in letters if k in row])]
                + _prediction_cells(row, relative_uncertainty or {}, unphysical)
            )
    first = RESPONSES[STRESSES[0]]
    header = [f"{first.symbol} pred. / run [{first.display_unit}]"] + [RESPONSES[r].symbol for r in STRESSES[1:]]
    lines += [
        md_table(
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
            criterion_label(crit),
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
        md_table(header, rows),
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
            criterion_label(crit),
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
        md_table(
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
            md_table(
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
