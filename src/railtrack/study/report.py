"""Pages of the Snakemake report: the verification summary of a study and markdown tables as HTML.

:func:`verification_summary` collects, from a finished study's ``results/`` tables, the checks that say
how far its conclusions can be trusted: the design's resolution against the one required, how well the
empirical functions reproduce the simulated runs, the confirmation run against its prediction, the
curvature check, and that every run produced finite, positive maxima.
"""

from __future__ import annotations

import html
import re

import numpy as np
import pandas as pd

from railtrack.model.responses import STRESSES

ROMAN = {"III": 3, "IV": 4, "V": 5, "VI": 6, "VII": 7, "VIII": 8}


def verification_summary(
    responses: pd.DataFrame,
    aliases: pd.DataFrame,
    predicted: pd.DataFrame,
    curvature: pd.DataFrame,
    optimum: pd.DataFrame | None = None,
    required_resolution: int | None = None,
) -> pd.DataFrame:
    """One row per check: ``check``, ``response``, ``value``, ``limit``, ``status`` (ok / note / failed),
    ``meaning``. The inputs are the study's ``responses.csv``, ``design/aliases.csv``,
    ``predicted_vs_simulated.csv``, ``curvature.csv`` and (optional) ``optimum.csv``."""
    rows = []

    def add(check, response, value, limit, ok, meaning, note=False):
        status = "failed" if not ok else ("note" if note else "ok")
        rows.append(
            {"check": check, "response": response, "value": value, "limit": limit, "status": status, "meaning": meaning}
        )

    items = dict(zip(aliases["item"], aliases["value"]))
    res = ROMAN.get(str(items.get("resolution", "")), 0)
    add(
        "design resolution",
        "",
        items.get("resolution", "?"),
        required_resolution or "",
        required_resolution is None or res >= required_resolution,
        f"{items.get('design', '')}: main effects are clear of 2fis from resolution IV on",
    )
    stresses = [r for r in STRESSES if r in responses]
    values = responses[stresses].to_numpy(float)
    good = int((np.isfinite(values) & (values > 0)).all(axis=1).sum())
    add(
        "finite positive maxima",
        ", ".join(stresses),
        f"{good} of {len(responses)} runs",
        "all runs",
        good == len(responses),
        "every run's stress maxima are finite numbers above zero",
    )
    for r in stresses:
        sub = predicted[(predicted["response"] == r) & (predicted["point"] == "factorial")]
        if len(sub):
            span = float(responses[r].max() - responses[r].min())
            rms = float(np.sqrt(np.mean(sub["residual"] ** 2)))
            add(
                "empirical function at the design points",
                r,
                f"{rms / span:.3g}",
                "",
                True,
                "RMS residual / range of the simulated response (terms left out of the function)",
                note=True,
            )
        if r in set(curvature["response"]):
            c = curvature.set_index("response").loc[r]
            flagged = bool(c["curvature_significant"])
            add(
                "curvature (factorial mean vs centre run)",
                r,
                f"{float(c['relative_difference']):+.3g}",
                "",
                True,
                "significant: a linear function misses the centre" if flagged else "not significant",
                note=flagged,
            )
    if optimum is not None and "criterion" in optimum:
        row = (
            optimum.set_index("criterion").loc["max_normalised"]
            if "max_normalised" in set(optimum["criterion"])
            else None
        )
        for r in stresses:
            if row is None or f"simulated_{r}" not in row or pd.isna(row[f"simulated_{r}"]):
                continue
            pred, sim = float(row[f"predicted_{r}"]), float(row[f"simulated_{r}"])
            scale = float(responses[r].max() - responses[r].min())
            add(
                "confirmation run vs prediction",
                r,
                f"{(sim - pred) / scale:+.3g}",
                "",
                True,
                f"(simulated - predicted) / range at the best combination: {sim:.4g} Pa vs {pred:.4g} Pa",
                note=True,
            )
    return pd.DataFrame(rows, columns=["check", "response", "value", "limit", "status", "meaning"])


def markdown_to_html(text: str, title: str = "") -> str:
    """A small self-contained HTML page from markdown headings, paragraphs, bullet lists and pipe tables."""

    def inline(s):
        s = html.escape(s)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)

    def cells(line):
        return [c.strip() for c in line.strip().strip("|").split("|")]

    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("|") and i + 1 < len(lines) and re.fullmatch(r"\s*\|?[\s:|-]+\|?\s*", lines[i + 1]):
            out.append(
                "<table><thead><tr>" + "".join(f"<th>{inline(c)}</th>" for c in cells(line)) + "</tr></thead><tbody>"
            )
            i += 2
            while i < len(lines) and lines[i].lstrip().startswith("|"):
                out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in cells(lines[i])) + "</tr>")
                i += 1
            out.append("</tbody></table>")
            continue
        if m := re.match(r"(#{1,6})\s+(.*)", line):
            n = len(m.group(1))
            out.append(f"<h{n}>{inline(m.group(2))}</h{n}>")
        elif re.match(r"\s*[-*]\s+", line):
            out.append("<ul>")
            while i < len(lines) and re.match(r"\s*[-*]\s+", lines[i]):
                item = re.sub(r"^\s*[-*]\s+", "", lines[i])
                out.append(f"<li>{inline(item)}</li>")
                i += 1
            out.append("</ul>")
            continue
        elif line.strip():
            para = [line.strip()]
            while i + 1 < len(lines) and lines[i + 1].strip() and not re.match(r"\s*([#|*-])", lines[i + 1]):
                i += 1
                para.append(lines[i].strip())
            out.append(f"<p>{inline(' '.join(para))}</p>")
        i += 1
    style = (
        "body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}"
        "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}th{background:#eee}"
    )
    return (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{style}</style></head><body>\n" + "\n".join(out) + "\n</body></html>\n"
    )
