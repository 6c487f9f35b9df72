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

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES
from railtrack.study.findings_optimum import (
    best_levels_section,
    box_optimum_section,
    corner_search_section,
    full_factorial_section,
)
from railtrack.study.findings_papers import hybrid_section, paper_comparison
from railtrack.study.findings_tables import (
    centre_maxima,
    centre_runs,
    factor_letters,
    fmt_value,
    largest_effects,
    md_table,
    read_study,
)


def study_findings(
    directory,
    paper_directory=None,
    title="What the default study finds",
    bogie_directory=None,
    paper_hybrid_directory=None,
) -> str:
    """Markdown findings of the study in ``directory`` (and, if given and present, the paper's method)."""
    st = read_study(directory)
    letters = factor_letters(st["design"])
    resp = st["responses"]
    lines = [f"# {title}", "", f"Generated from `{Path(directory).as_posix()}/` by `railtrack.study.findings`.", ""]
    if is_periodic(resp):
        lines += [
            "Every run of this study is the periodic steady state (`solver.method: periodic`, docs/periodic.md): "
            "the infinite periodic version of the track, no mode band, mesh or run-in.",
            "",
        ]

    lines += ["## Centre run", ""]
    cm = centre_maxima(st)
    lines.append(
        md_table(
            ["response", "maximum", "unit", "section"],
            [
                [RESPONSES[r].symbol, fmt_value(v, r), RESPONSES[r].display_unit, s]
                for r, v, s in cm[["response", "value", "section"]].itertuples(index=False)
            ],
        )
    )
    factorial = [r for r in resp.index if r not in centre_runs(st["design"]) and r in st["design"].index]
    rel = st["uncertainty"].set_index("response")["relative_uncertainty"] if "uncertainty" in st else {}
    spans = [
        f"{RESPONSES[r].symbol} {fmt_value(resp.loc[factorial, r].min(), r)}–{fmt_value(resp.loc[factorial, r].max(), r)} "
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
    lines += [md_table(["response", "term (alias chain)", "effect", "Lenth PSE", "ME", "significant"], rows), ""]
    if "uncertainty" in st:
        lines += discretisation_section(st)

    lines += ["## Curvature check (factorial mean against the centre run)", ""]
    cu = st["curvature"]
    cols = ["factorial_mean", "centre_mean", "relative_difference", "ratio_to_pse", "curvature_significant"]
    cols = [c for c in cols if c in cu.columns]
    lines += [
        md_table(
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
    lines += accuracy_section(resp)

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
    periodic = is_periodic(st["responses"])
    band_label, mesh_label = ("samples", "Bloch phases") if periodic else ("mode band", "mesh")
    lines = [
        "## Discretisation uncertainty ("
        + ("more samples per period, more Bloch phases" if periodic else "wider mode band, finer mesh")
        + ")",
        "",
    ]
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
        md_table(
            [
                "response",
                "each run",
                band_label,
                mesh_label,
                "each effect",
                "undecided terms (significance flips within it)",
            ],
            rows,
        ),
        "",
        "*each run*: the largest change of a run's maximum (the two refinements in quadrature) over the refined "
        f"design runs (largest at {runs}); *{band_label}* and *{mesh_label}*: the largest change from each refinement alone; "
        "*each effect*: the uncertainty of an effect (a contrast of the factorial runs, the runs' uncertainties "
        "taken as independent). `effects.csv` columns `discretisation_uncertainty` and `decision`.",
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


def accuracy_section(resp) -> list[str]:
    """The runs whose a-posteriori checks (step, mode band, periodic discretisation) warned, with the warnings."""
    lines = ["## Accuracy checks of the runs (time step, mode band, discretisation)", ""]
    if "accuracy_warnings" not in resp:
        return lines + ["The run files carry no record of their accuracy warnings (written by an older railtrack).", ""]
    bad = resp[resp["accuracy_warnings"] > 0]
    lines.append(
        f"{len(bad)} of {len(resp)} runs warned (each check's limit: docs/guards.md); their maxima are in the tables "
        "above as simulated, with these warnings:"
        if len(bad)
        else f"None of the {len(resp)} runs warned."
    )
    lines += [f"- {run}: {texts}" for run, texts in bad["accuracy_warning_texts"].items()]
    return lines + [""]


def is_periodic(resp) -> bool:
    """Whether every run of the table is a periodic steady state (the page says so, and names its refinements)."""
    return "solver_method" in resp and len(resp) > 0 and set(resp["solver_method"]) == {"periodic"}
