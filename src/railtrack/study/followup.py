"""Opt-in target ``followup``: a three-level design on the most important factors.

The follow-up design (face-centred CCD or 3^k) varies the chosen factors and keeps the others
at the study's best levels or the centre; a full quadratic model per response is fitted to its
runs and optimised in the box ``[-1, 1]^k``. Rules: ``workflow/rules/followup.smk``.
"""

from __future__ import annotations

import pandas as pd

from railtrack.model.responses import STRESSES
from railtrack.study.models import factor_letters, optimum_point


def followup_factors(config: dict, effects: pd.DataFrame | None = None) -> list[str]:
    """Factors of the follow-up: the configured list, or the ``n_factors`` largest
    ``max over the stresses of |main effect| / factorial mean`` (``auto``)."""
    fu = config["followup"]
    letters = factor_letters(config)
    if fu["factors"] != "auto":
        bad = [f for f in fu["factors"] if f not in letters]
        if bad or len(set(fu["factors"])) != len(fu["factors"]):
            raise ValueError(f"followup.factors {fu['factors']} must be distinct letters of {''.join(letters)}")
        return list(fu["factors"])
    if effects is None:
        raise ValueError("followup.factors: auto needs results/effects.csv")
    score = {}
    for r in STRESSES:
        t = effects[effects.response == r].set_index("term")
        if t.empty:
            continue
        mean = abs(float(t.loc["mean", "coefficient"]))
        for f in letters:
            score[f] = max(score.get(f, 0.0), abs(float(t.loc[f, "effect"])) / mean)
    ranked = sorted(letters, key=lambda f: -score.get(f, 0.0))
    return sorted(ranked[: fu["n_factors"]], key=letters.index)


def followup_table(config: dict, factors: list[str], optimum: pd.DataFrame | None = None) -> pd.DataFrame:
    """Follow-up design over all factors: the chosen ones on three levels, the others fixed.

    ``followup.others``: ``best`` (levels of the combined-criterion row of ``optimum.csv``)
    or ``centre`` (coded 0).
    """
    from railtrack.doe import central_composite, three_level

    fu = config["followup"]
    letters = factor_letters(config)
    if fu["kind"] == "ccd":
        d = central_composite(factors, alpha=1.0, center_points=fu["center_points"])
    else:
        d = three_level(factors)
    if fu["others"] == "best":
        if optimum is None:
            raise ValueError("followup.others: best needs results/optimum.csv")
        fixed = optimum_point(optimum, "max_normalised", letters)
    else:
        fixed = dict.fromkeys(letters, 0.0)
    for f in letters:
        if f not in factors:
            d[f] = float(fixed[f])
    out = d[["kind"] + letters].copy()
    out.insert(1, "factors", "".join(factors))
    return out


def fit_followup(config: dict, table: pd.DataFrame, responses: pd.DataFrame) -> dict:
    """Full quadratic model per response on the follow-up runs, and its optimum in the box.

    Returns ``coefficients`` (tidy table), ``functions`` (JSON-ready, with fit statistics,
    fixed levels and the canonical analysis), ``predicted_vs_simulated`` and ``optimum``
    (same layout as the study's optimum table, every factor included).
    """
    from railtrack.doe import canonical_analysis, fit_quadratic, optimise

    letters = factor_letters(config)
    factors = list(table["factors"].iloc[0])
    others = {f: float(table[f].iloc[0]) for f in letters if f not in factors}
    names = [r for r in config["analysis"]["responses"] if r in responses]
    y = responses.loc[table.index, names]
    note = (
        "coded units; full quadratic response surface in "
        + "".join(factors)
        + " (a term 'A^2' is b * x_A^2); valid with the other factors at "
        + ", ".join(f"{f}={v:g}" for f, v in others.items())
    )
    fits, coef_rows, functions, pvs = {}, [], {}, []
    for r in names:
        fit = fit_quadratic(table, y[r], factors, response=r, all_factors=letters, note=note)
        fits[r] = fit
        coef_rows.append(fit.to_frame().assign(response=r, **fit.summary()))
        functions[r] = {
            "function": fit.function.to_dict(),
            "fit": fit.summary(),
            "fixed": others,
            "factors": factors,
            "canonical": canonical_analysis(fit.function, factors),
        }
        for run in table.index:
            pvs.append(
                {
                    "run": run,
                    "kind": table.loc[run, "kind"],
                    "response": r,
                    "simulated": float(y.loc[run, r]),
                    "predicted": float(fit.fitted[run]),
                    "residual": float(fit.residuals[run]),
                }
            )
    stresses = [r for r in STRESSES if r in fits]
    centre = table.index[(table[factors] == 0).all(axis=1)]
    ref = y.loc[centre].mean() if len(centre) else y.mean()
    optimum = optimise(
        {r: fits[r].function for r in stresses},
        factors,
        criterion="max_normalised",
        normalise_by={r: float(ref[r]) for r in stresses},
        grid=config["followup"]["grid"],
        fixed=others,
    )
    optimum = optimum[["objective"] + letters + [c for c in optimum.columns if c not in letters and c != "objective"]]
    coefficients = pd.concat(coef_rows, ignore_index=True)
    coefficients = coefficients[["response"] + [c for c in coefficients.columns if c != "response"]]
    return {
        "coefficients": coefficients,
        "functions": functions,
        "fits": fits,
        "predicted_vs_simulated": pd.DataFrame(pvs),
        "optimum": optimum.reset_index(),
    }
