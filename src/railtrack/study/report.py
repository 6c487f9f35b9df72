"""The verification summary of a study, a page of the Snakemake report.

:func:`verification_summary` collects, from a finished study's ``results/`` tables, the checks that say
how far its conclusions can be trusted: the design's resolution against the one required, how well the
empirical functions reproduce the simulated runs, the confirmation run against its prediction, the
curvature check, and that every run produced finite, positive maxima.
"""

from __future__ import annotations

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
            if pd.isna(row[f"predicted_{r}"]):  # below the physical range: no prediction (optimum.csv note)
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
