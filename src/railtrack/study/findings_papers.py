"""The findings page's comparison of two studies (the paper's method, the seed's hybrid, the bogie) with the
default: centre maxima, main effects, significant terms, best levels, x_a/x_stat of the centre runs
(:mod:`railtrack.study.findings`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.errors import ModelError
from railtrack.io.modelfile import read_model
from railtrack.io.netcdf import zone_limits
from railtrack.model.responses import MAIN_RESPONSES, RESPONSES, STRESSES
from railtrack.study.findings_tables import (
    best_levels_of,
    centre_maxima,
    centre_runs,
    fmt_value,
    main_effects,
    md_table,
    significant_terms,
)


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
            fmt_value(cd.loc[r, "value"], r),
            fmt_value(cp.loc[r, "value"], r),
            f"{100 * (cp.loc[r, 'value'] / cd.loc[r, 'value'] - 1):+.2f} %",
        ]
        for r in MAIN_RESPONSES
        if r in cd.index and r in cp.index
    ]
    lines += ["Centre run maxima:", "", md_table(["response", base_label, label, "difference"], rows), ""]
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
        md_table(["response", "factor", base_label, label, "unit"], rows),
        "",
    ]
    rows = []
    for r in MAIN_RESPONSES:
        if r in ed and r in ep:
            rows.append([RESPONSES[r].symbol, significant_terms(default, r), significant_terms(paper, r)])
    lines += [
        "Significant terms (alias chains; *undecided*: the significance flips within the discretisation uncertainty):",
        "",
        md_table(["response", base_label, label], rows),
        "",
    ]
    if "optimum" in default and "optimum" in paper:
        rows = []
        for name, st in ((base_label, default), (label, paper)):
            row = st["optimum"].set_index("criterion").loc["max_normalised"]
            rows.append(
                [name, best_levels_of(st["optimum"], letters)]
                + [fmt_value(row.get(f"simulated_{r}", np.nan), r) for r in STRESSES]
                + [row.get("verdict", "")]
            )
        first = RESPONSES[STRESSES[0]]
        lines += [
            "Best levels (largest stress / centre value) and their confirmation run:",
            "",
            md_table(
                ["study", "levels", f"{first.symbol} run [{first.display_unit}]"]
                + [RESPONSES[r].symbol for r in STRESSES[1:]]
                + ["verdict"],
                rows,
            ),
            "",
        ]
    return lines


def wheel_ratio_in_zone(run_file) -> dict:
    """x_a/x_stat of one run over its evaluated zone: ``min``, ``mean``, ``max``."""
    import xarray as xr  # only here: the page's other sections need no NetCDF reader

    with xr.open_dataset(run_file) as ds:
        lo, hi = zone_limits(ds)
        x = ds.wheel_position.values
        v = ds.wheel_displacement_normalised.values[(x >= lo) & (x <= hi)]
    return {"min": float(v.min()), "mean": float(v.mean()), "max": float(v.max())}


def rigid_hybrid_refusal(model_file) -> str:
    """The model check's refusal of the hybrid with rigid contact, for the model in ``model_file``."""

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
        md_table(["study", "min", "mean", "max"], rows),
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
