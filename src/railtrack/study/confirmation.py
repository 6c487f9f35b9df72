"""Every best combination the study prints, checked by a run of its own.

The empirical functions are fitted on the fraction's corners; their best corner is usually a corner
*outside* the fraction, where the prediction rests on the alias assumption (the terms left out are 0)
and on linearity. :func:`confirmed_optimum` puts each criterion's prediction beside the simulated run
of its levels: the difference in per cent and in Lenth margins of error (``lenth_me`` of
``effects.csv``) and a verdict. A prediction below the physical range of its response (a negative
maximum of a tension) is not a stress: it is removed from the table and explained in ``note``.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from railtrack.model.responses import RESPONSES, STRESSES

#: the smallest value each response can take: the maxima of the bending tensions are >= 0
PHYSICAL_MINIMUM = {r: 0.0 for r in STRESSES}
#: criterion of the largest stress / centre value (railtrack.doe.best_levels)
COMBINED = "max_normalised"
#: |simulated - predicted| within this many Lenth margins of error: the prediction is confirmed
CONFIRM_WITHIN_ME = 1.0


def criteria(responses) -> list[str]:
    """The criteria of the optimum table for the study's ``analysis.responses``: each stress, then combined."""
    return [r for r in STRESSES if r in responses] + [COMBINED]


def corner_id(levels: Mapping[str, float], letters) -> str:
    """``levels`` at the corners ±1 as a file-safe name: ``p`` for +1, ``m`` for −1 in factor order."""
    out = []
    for k in letters:
        x = float(levels[k])
        if x not in (-1.0, 1.0):
            raise ValueError(f"factor {k} at {x}: not a corner (coded level ±1)")
        out.append("p" if x > 0 else "m")
    return "".join(out)


def corner_levels(corner: str, letters) -> dict:
    """Inverse of :func:`corner_id`."""
    if len(corner) != len(letters) or set(corner) - {"p", "m"}:
        raise ValueError(f"corner {corner!r}: expected {len(letters)} of p/m")
    return {k: (1.0 if c == "p" else -1.0) for k, c in zip(letters, corner)}


def levels_text(levels: Mapping[str, float], letters) -> str:
    """``A+ B− C0 …``; interior levels with their value."""

    def one(k):
        x = float(levels[k])
        return f"{k}{'+' if x == 1 else '−' if x == -1 else '0' if x == 0 else f'={x:+.2f}'}"

    return " ".join(one(k) for k in letters)


def design_run_at(levels: Mapping[str, float], design_coded: pd.DataFrame, letters) -> str:
    """The run id of the design at ``levels`` (``""`` if the point is not a run of the design)."""
    x = np.array([float(levels[k]) for k in letters])
    hit = np.all(np.isclose(design_coded[list(letters)].to_numpy(dtype=float), x), axis=1)
    return str(design_coded.index[np.argmax(hit)]) if hit.any() else ""


def centre_values(responses: pd.DataFrame, design_coded: pd.DataFrame, names) -> dict:
    """The normalisers of the combined criterion: the centre runs' mean (all runs' mean if none)."""
    letters = [c for c in design_coded.columns if len(c) == 1]
    centre = design_coded.index[(design_coded[letters] == 0).all(axis=1)]
    centre = [r for r in centre if r in responses.index]
    y = responses.loc[centre] if centre else responses.loc[[r for r in design_coded.index if r in responses.index]]
    return {r: float(y[r].mean()) for r in names}


def physical(response: str, value: float) -> bool:
    """``value`` inside the physical range of ``response``."""
    return not np.isfinite(value) or value >= PHYSICAL_MINIMUM.get(response, -np.inf)


def confirmed_optimum(
    predicted: pd.DataFrame,
    simulated: Mapping[str, Mapping[str, float]],
    effects: pd.DataFrame | None,
    design_coded: pd.DataFrame,
    letters,
    normalise_by: Mapping[str, float],
) -> pd.DataFrame:
    """The optimum table (``optimum.csv``): predictions beside the confirmation runs.

    Parameters
    ----------
    predicted : DataFrame
        :func:`railtrack.doe.best_levels` output with a ``criterion`` column.
    simulated : mapping criterion -> {response: simulated maximum}
        The confirmation run of each criterion's levels; a criterion left out has no run.
    effects : DataFrame or None
        ``effects.csv`` (its ``lenth_me`` per response); None: no margins.
    design_coded : DataFrame
        Coded levels of the design's runs (to say whether a row is a run of the fraction).
    normalise_by : mapping response -> float
        Normalisers of the combined criterion (centre values).

    Returns
    -------
    DataFrame
        One row per criterion: ``objective`` (the predicted value minimised, absent if unphysical), the
        levels, ``levels``, ``design_run`` (the fraction's run at these levels, ``""`` for a corner outside
        the fraction), ``extrapolated``, for every stress ``predicted_<r>`` (NaN when the fit is below the
        physical range), ``simulated_<r>``, ``difference_<r>`` [Pa], ``difference_percent_<r>``,
        ``difference_me_<r>``; ``simulated_objective``, ``objective_difference_percent``,
        ``objective_difference_me``, ``verdict`` and ``note``.
    """
    names = [r for r in STRESSES if f"predicted_{r}" in predicted]
    me = {}
    if effects is not None and "lenth_me" in effects:
        me = {
            r: float(g["lenth_me"].dropna().iloc[0])
            for r, g in effects.groupby("response")
            if g["lenth_me"].notna().any()
        }
    rows = []
    for _, p in predicted.iterrows():
        crit = p["criterion"]
        levels = {k: float(p[k]) for k in letters}
        run = design_run_at(levels, design_coded, letters)
        corner = all(x in (-1.0, 1.0) for x in levels.values())
        row = {"criterion": crit, "objective": float(p["objective"])}
        row.update(levels)
        row["levels"] = levels_text(levels, letters)
        row["design_run"] = run
        row["extrapolated"] = not run
        sim = simulated.get(crit)
        notes = []
        if not run:
            notes.append(
                "a corner outside the fraction: the prediction assumes the aliased interactions are 0 and the "
                "response linear"
                if corner
                else "inside the box, not a run of the design: interpolated by the fitted function"
            )
        for r in names:
            fit = float(p[f"predicted_{r}"])
            ok = physical(r, fit)
            row[f"predicted_{r}"] = fit if ok else np.nan
            if not ok:
                notes.append(
                    f"{RESPONSES[r].symbol}: the linear fit falls below {PHYSICAL_MINIMUM[r]:g} {RESPONSES[r].unit} here, "
                    f"which a maximum of a tension cannot: no prediction (the fit extrapolates past its validity)"
                )
            s = float(sim[r]) if sim is not None and r in sim else np.nan
            row[f"simulated_{r}"] = s
            d = s - fit if ok else np.nan
            row[f"difference_{r}"] = d
            row[f"difference_percent_{r}"] = 100 * d / fit if ok and fit != 0 else np.nan
            row[f"difference_me_{r}"] = d / me[r] if me.get(r, 0) > 0 else np.nan  # no margin: no verdict by it
        # the criterion itself: one stress, or the largest normalised stress
        if crit == COMBINED:
            norm = {r: float(normalise_by[r]) for r in names}
            s_obj = max(row[f"simulated_{r}"] / norm[r] for r in names) if sim is not None else np.nan
            binding = max(names, key=lambda r: row[f"simulated_{r}"] / norm[r]) if sim is not None else None
            margin = me.get(binding, np.nan) / norm[binding] if binding else np.nan
            fit_ok = row["objective"] > 0  # the largest normalised stress: a positive stress at least
        else:
            s_obj = row[f"simulated_{crit}"]
            margin = me.get(crit, np.nan) if me.get(crit, 0) > 0 else np.nan
            fit_ok = np.isfinite(row[f"predicted_{crit}"])
        if not fit_ok:
            row["objective"] = np.nan
        row["simulated_objective"] = s_obj
        d_obj = s_obj - row["objective"]
        row["objective_difference_percent"] = (
            100 * d_obj / row["objective"] if np.isfinite(row["objective"]) else np.nan
        )
        row["objective_difference_me"] = d_obj / margin if np.isfinite(margin) else np.nan
        if sim is None:
            row["verdict"] = "not simulated"
            notes.append("no confirmation run: the values are predictions only")
        elif not np.isfinite(row["objective"]):
            row["verdict"] = "no valid prediction"
        elif np.isfinite(row["objective_difference_me"]):
            n = row["objective_difference_me"]
            row["verdict"] = (
                "confirmed"
                if abs(n) <= CONFIRM_WITHIN_ME
                else f"not confirmed: simulated {abs(n):.1f} ME {'above' if n > 0 else 'below'} the prediction"
            )
        else:
            row["verdict"] = "simulated (no Lenth margin to judge by)"
        row["note"] = "; ".join(notes)
        rows.append(row)
    return pd.DataFrame(rows)


def curved_responses(curvature: pd.DataFrame | None) -> list[str]:
    """The stresses whose centre run shows curvature (``curvature.csv``: ``curvature_significant``)."""
    if curvature is None or "curvature_significant" not in curvature:
        return []
    flagged = set(curvature.loc[curvature["curvature_significant"].astype(bool), "response"])
    return [r for r in STRESSES if r in flagged]


def box_optimum(
    predicted: pd.DataFrame,
    corner_table: pd.DataFrame,
    simulated: Mapping[str, Mapping[str, float]],
    effects: pd.DataFrame | None,
    design_coded: pd.DataFrame,
    letters,
    normalise_by: Mapping[str, float],
    curvature: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """The best point inside the box ``[-1, 1]^k`` of the empirical functions, beside a run at it.

    ``predicted`` is :func:`railtrack.doe.best_levels` with ``region="box"``. A single stress's function
    is multilinear (main effects and products of distinct factors), so its minimum over the box is at a
    vertex: the same levels as that criterion's row of ``corner_table`` (``optimum.csv``), whose
    confirmation run is then the run at the point. The combined criterion (the largest normalised stress)
    may have its minimum inside the box: ``simulated`` holds the runs made at such points. A criterion with
    neither is ``not simulated``.

    Returns :func:`confirmed_optimum`'s table with ``point`` (``corner`` or ``interior``),
    ``interior_factors`` (the letters strictly inside (-1, 1)), ``simulated_by`` and, in ``note``, the
    curvature the two-level surface cannot place (``curvature``: ``curvature.csv``).
    """
    corners = corner_table.set_index("criterion") if len(corner_table) else pd.DataFrame()
    names = [r for r in STRESSES if f"predicted_{r}" in predicted]
    sims, source = {}, {}
    for _, p in predicted.iterrows():
        crit = p["criterion"]
        x = np.array([float(p[k]) for k in letters])
        if crit in simulated:
            sims[crit], source[crit] = simulated[crit], "its own run"
        elif crit in corners.index:
            c = corners.loc[crit]
            same = np.allclose(x, [float(c[k]) for k in letters])
            vals = {r: float(c.get(f"simulated_{r}", np.nan)) for r in names}
            if same and all(np.isfinite(v) for v in vals.values()):
                sims[crit], source[crit] = vals, "the confirmation run of its best corner (the same levels)"
    table = confirmed_optimum(predicted, sims, effects, design_coded, letters, normalise_by)
    inside = [[k for k in letters if abs(float(row[k])) < 1 - 1e-9] for _, row in table.iterrows()]
    table["point"] = ["interior" if i else "corner" for i in inside]
    table["interior_factors"] = ["".join(i) for i in inside]
    table["simulated_by"] = [source.get(c, "") for c in table["criterion"]]
    curved = curved_responses(curvature)
    notes = []
    for _, row in table.iterrows():
        hit = [r for r in curved if row["criterion"] in (r, COMBINED)]
        extra = (
            f"the centre run shows curvature in {', '.join(RESPONSES[r].symbol for r in hit)}, which the two-level "
            "surface cannot place (one curvature contrast for all factors together): between the levels it "
            "interpolates linearly, and the run is the answer"
            if hit
            else ""
        )
        notes.append("; ".join(n for n in (row["note"], extra) if n))
    table["note"] = notes
    return table
