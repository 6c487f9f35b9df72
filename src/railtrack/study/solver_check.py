"""The modal solver against the direct one on every run of the design (opt-in target ``solver_check``).

The study's runs use the modal solver: complex modes up to a band (``solver.n_modes``) plus the
static residual of the others. That band is verified against the direct Newmark solver on the
centre-point track; away from the centre the sleeper modes move, and a response that is a small
difference of larger moments (σB with soft centre support) can lose more of its value to the
truncation than the centre run does. This check runs every design point again with the direct solver
on the same finite-element model and compares

* each run's maxima: the difference, relative to the run's own direct value and to the centre
  run's (the scale of the study's effects), against ``solver_check.tolerance``;
* the study's conclusions drawn from each set of runs: the effects, their significance, and the
  best combination of levels of every criterion.

Rules: ``workflow/rules/solver_check.smk``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from railtrack.doe import FactorialDesign
from railtrack.model.parameters import set_value
from railtrack.study.design_study import analyse_study
from railtrack.study.models import factor_letters


def direct_model(model: dict, time_step: float) -> dict:
    """A copy of ``model`` solved by the direct Newmark solver with step ``time_step`` [s]."""
    return set_value(set_value(model, "solver.method", "direct"), "solver.time_step", float(time_step))


def _steady(flags, response: str) -> bool:
    """Whether the steadiness flags of a run (``responses.csv``) leave ``response`` unflagged."""
    flags = "" if not isinstance(flags, str) else flags
    return not any(f.split(":")[0] == response for f in flags.split(",") if f)


def compare_maxima(
    modal: pd.DataFrame, direct: pd.DataFrame, responses, centre_run: str | None, tolerance: float
) -> pd.DataFrame:
    """Maxima of the modal runs against the direct ones, run by run.

    Parameters
    ----------
    modal, direct : pandas.DataFrame
        Response tables of the same runs (:func:`railtrack.study.design_study.read_responses`).
    responses : sequence of str
        Responses to compare.
    centre_run : str or None
        Run whose direct value scales ``centre_relative_difference`` (``None``: the mean over the runs).
    tolerance : float
        Largest accepted ``|relative_difference|``.

    Returns
    -------
    pandas.DataFrame
        One row per run and response: ``modal``, ``direct``, ``difference`` (modal - direct, SI units),
        ``relative_difference`` (of the run's direct value), ``centre_relative_difference`` (of the
        centre run's), ``modal_steady`` (the modal run's steadiness check left the response unflagged)
        and ``within_tolerance``.
    """
    missing = sorted(set(modal.index) ^ set(direct.index))
    if missing:
        raise ValueError(f"the modal and the direct runs differ: {', '.join(missing)}")
    rows = []
    for r in responses:
        scale = abs(direct.loc[centre_run, r]) if centre_run is not None else abs(direct[r]).mean()
        for run in direct.index:
            m, d = float(modal.loc[run, r]), float(direct.loc[run, r])
            rel = (m - d) / abs(d) if d != 0 else np.inf
            rows.append(
                {
                    "run": run,
                    "response": r,
                    "modal": m,
                    "direct": d,
                    "difference": m - d,
                    "relative_difference": rel,
                    "centre_relative_difference": (m - d) / scale,
                    "modal_steady": _steady(modal.loc[run].get("steady_flags", ""), r),
                    "within_tolerance": bool(abs(rel) <= tolerance),
                }
            )
    return pd.DataFrame(rows)


def _significant(effects: pd.DataFrame, response: str, rule: str) -> set:
    e = effects[(effects.response == response) & (effects.kind != "mean")]
    return set(e.loc[e[f"significant_{rule}"], "term"])


def compare_conclusions(
    config: dict, design: FactorialDesign, modal: pd.DataFrame, direct: pd.DataFrame, maxima: pd.DataFrame
) -> dict:
    """The study's conclusions from the modal runs against those from the direct runs.

    Both response tables go through the study's own analysis
    (:func:`railtrack.study.design_study.analyse_study`).

    Returns
    -------
    dict of pandas.DataFrame
        ``conclusions``: one row per response of ``maxima`` (:func:`compare_maxima`): the largest
        differences of the maxima, the runs beyond the tolerance (and how many of them the modal run's
        steadiness check flagged), the largest difference of an effect against the largest effect,
        the significant terms found with one solver only, whether the largest effect is the same term.
        ``best_levels``: the best combination of levels of every criterion from each solver's runs,
        and whether they agree.
    """
    rule = config["analysis"]["significance"]
    a_modal, a_direct = analyse_study(config, design, modal), analyse_study(config, design, direct)
    em, ed = a_modal["effects"], a_direct["effects"]
    rows = []
    for r in maxima.response.unique():
        mx = maxima[maxima.response == r]
        m_eff = em[(em.response == r) & (em.kind != "mean")].set_index("term")
        d_eff = ed[(ed.response == r) & (ed.kind != "mean")].set_index("term")
        sig_m, sig_d = _significant(em, r, rule), _significant(ed, r, rule)
        rows.append(
            {
                "response": r,
                "max_abs_relative_difference": float(mx.relative_difference.abs().max()),
                "worst_run": str(mx.loc[mx.relative_difference.abs().idxmax(), "run"]),
                "max_abs_centre_relative_difference": float(mx.centre_relative_difference.abs().max()),
                "runs_beyond_tolerance": int((~mx.within_tolerance).sum()),
                "runs_beyond_tolerance_flagged_unsteady": int((~mx.within_tolerance & ~mx.modal_steady).sum()),
                "max_abs_effect_difference": float((m_eff.effect - d_eff.effect).abs().max()),
                "largest_abs_effect": float(d_eff.effect.abs().max()),
                "significant_modal_only": "; ".join(sorted(sig_m - sig_d)),
                "significant_direct_only": "; ".join(sorted(sig_d - sig_m)),
                "same_significant_terms": sig_m == sig_d,
                "same_largest_effect": m_eff.effect.abs().idxmax() == d_eff.effect.abs().idxmax(),
            }
        )
    letters = factor_letters(config)
    om, od = a_modal["optimum"].set_index("criterion"), a_direct["optimum"].set_index("criterion")
    levels = []
    for criterion in od.index:
        same = bool((om.loc[criterion, letters] == od.loc[criterion, letters]).all())
        for solver, table in (("modal", om), ("direct", od)):
            levels.append({"criterion": criterion, "solver": solver, **table.loc[criterion, letters], "same": same})
    return {"conclusions": pd.DataFrame(rows), "best_levels": pd.DataFrame(levels)}
