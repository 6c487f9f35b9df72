"""Opt-in target ``alias_check``: the full two-level factorial against the design's estimates.

The design's factorial runs are points of the full factorial (the same models): with
``alias_check.reuse_study_runs`` their NetCDF files stand in for those full-factorial runs.
The tables set each estimate of the fraction beside the sum of the full-factorial effects
aliased with it. Rules: ``workflow/rules/alias_check.smk``.
"""

from __future__ import annotations

import pandas as pd

from railtrack.doe import FactorialDesign, analyse
from railtrack.study.models import factor_letters


def full_design(config: dict) -> FactorialDesign:
    """The full two-level factorial over the study's factors (2^8 = 256 runs)."""
    return FactorialDesign.full(factor_letters(config))


def full_run_sources(full: FactorialDesign, design: FactorialDesign, reuse: bool = True) -> dict:
    """Full-factorial run id -> study run id with the same coded point (or ``None``).

    The study's factorial runs are a subset of the full factorial: with ``reuse`` their
    NetCDF files stand in for the full runs (the models are identical).
    """
    study_runs = {}
    if reuse:
        for run, row in design.coded.loc[design.factorial_runs].iterrows():
            study_runs[tuple(int(v) for v in row)] = run
    return {
        run: study_runs.get(tuple(int(v) for v in row)) for run, row in full.coded.loc[full.factorial_runs].iterrows()
    }


def alias_check_tables(config: dict, design: FactorialDesign, full: FactorialDesign, responses: pd.DataFrame) -> dict:
    """Full-factorial effects and the fraction's estimates against them.

    Returns ``effects`` (255 contrasts + mean per response), ``comparison`` (one row per
    response and contrast of the fraction) and ``members`` (every aliased word).
    """
    from railtrack.doe import alias_comparison, chain_members, fraction_responses, full_effects

    names = [r for r in config["analysis"]["responses"] if r in responses]
    y = responses.loc[full.factorial_runs, names]
    eff = full_effects(full, y)
    frac_y = fraction_responses(design, full, y)  # the fraction's factorial runs, taken from the full set
    frac = analyse(design, frac_y, rule=config["analysis"]["significance"])
    comparison = alias_comparison(design, eff, frac.effects, names)
    sig = frac.effects.set_index(["response", "term"])
    comparison["significant_in_fraction"] = [
        bool(sig.loc[(r, t), f"significant_{config['analysis']['significance']}"]) if t != "mean" else False
        for r, t in zip(comparison.response, comparison.term)
    ]
    comparison.insert(2, "design", design.name)
    return {"effects": eff, "comparison": comparison, "members": chain_members(design, eff, names)}
