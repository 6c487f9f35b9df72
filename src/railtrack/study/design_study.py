"""The paper's design study: the design tables, the responses of the runs and their analysis.

The runs' models come from :mod:`railtrack.study.models`; this module writes the design and
its alias structure (``results/design/``), collects the maxima of the runs' NetCDF files
(``responses.csv``) and runs the factorial analysis of :mod:`railtrack.doe` (effects,
curvature, empirical functions and the best levels). Rules: ``workflow/rules/design.smk`` and
``analyse.smk`` (rule ``analyse`` collects the responses, then analyses them).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.doe import FactorialDesign, analyse, best_levels
from railtrack.model.parameters import spec_leaf
from railtrack.model.responses import RESPONSES, STRESSES
from railtrack.study.models import RAIL_KEY, factor_letters, factor_value, physical_value


def design_table(config: dict, design: FactorialDesign) -> pd.DataFrame:
    """Run id, coded A..H and physical values side by side (``design.csv``)."""
    coded = design.coded
    out = coded.copy()
    for letter in factor_letters(config):
        f = config["factors"][letter]
        unit = "m^2" if f["key"] == RAIL_KEY else spec_leaf(f["key"]).unit
        col = f"{f['name']} [{unit}]"
        out[col] = [physical_value(f, x) for x in coded[letter]]
        if f["key"] == RAIL_KEY:
            out[f"{f['name']} rail"] = [
                str(factor_value(f, x)) if x in (-1, 1) else f"{f['low']}..{f['high']}@{(x + 1) / 2:.2f}"
                for x in coded[letter]
            ]
    out.insert(0, "kind", ["centre" if r in design.centre_runs else "factorial" for r in coded.index])
    return out


def alias_table(design: FactorialDesign) -> pd.DataFrame:
    """Defining relation, word-length pattern, main-effect aliases and 2fi chains (``aliases.csv``)."""
    rows = [{"item": "design", "value": design.name}, {"item": "resolution", "value": design.resolution_roman}]
    rows += [{"item": "defining_relation", "value": "I=" + "=".join(design.defining_relation())}]
    rows += [{"item": f"word_length_{k}", "value": v} for k, v in design.word_length_pattern().items()]
    for letter, al in design.aliases(max_order=3).items():
        rows.append({"item": f"alias_{letter}", "value": "=".join([letter] + list(al))})
    for chain in design.two_factor_chains():
        rows.append({"item": "2fi_chain" if len(chain) > 1 else "clear_2fi", "value": "=".join(chain)})
    return pd.DataFrame(rows)


def read_responses(paths) -> pd.DataFrame:
    """Maxima and the sections that carried them from the runs' NetCDF files.

    Scalars and attributes as the file's check read them through netCDF4 (one open per file): xarray would
    cost its import and an index per file (0.5 s of the 33 runs' table, on the study's critical path)."""
    from railtrack.io.verify import read_verified

    rows = []
    for p in paths:
        run = read_verified(p)  # checksums, possible values, and the model of the rNN.yaml beside it
        row = {"run": Path(p).stem}
        glob = run.attrs
        for name, r in RESPONSES.items():
            if r.maximum not in run.values:
                continue
            row[name] = float(np.ma.filled(run.values[r.maximum], np.nan))
            attrs = run.var_attrs[r.maximum]
            for sec in ("sleeper", "bay"):  # railtrack.io.netcdf._where_attrs (files before 0.1: sleeper, bay)
                if (key := f"{sec}_of_maximum" if f"{sec}_of_maximum" in attrs else sec) in attrs:
                    row[f"{name}_{sec}"] = int(attrs[key])
            row[f"{name}_position"] = float(attrs.get("wheel_position_at_maximum", attrs.get("wheel_position", np.nan)))
        row["solve_time"] = float(glob.get("info_solve_time", np.nan))
        row["total_time"] = float(glob.get("info_total_time", np.nan))
        # the run's steadiness check (railtrack.dynamics.stresses.steadiness): start-up transient / end effect
        row["steady"] = bool(glob.get("info_steady", True))
        row["steady_flags"] = str(glob.get("info_steady_flags", ""))
        # the accuracy warnings the run raised (railtrack.dynamics.run.simulate; older files: none kept)
        row["accuracy_warnings"] = int(glob.get("info_n_accuracy_warnings", 0))
        row["accuracy_warning_texts"] = " | ".join(str(glob.get("info_accuracy_warnings", "")).splitlines())
        row["solver_method"] = str(run.model.get("solver", {}).get("method", ""))  # the model the check read
        rows.append(row)
    df = pd.DataFrame(rows).set_index("run").sort_index()
    log = logging.getLogger(__name__)
    for run, flags in df.loc[~df["steady"], "steady_flags"].items():
        log.warning("run %s: zone maxima not steady (%s)", run, flags)
    for run, texts in df.loc[df["accuracy_warnings"] > 0, "accuracy_warning_texts"].items():
        log.warning("run %s: accuracy warning: %s", run, texts)
    return df


def analyse_study(
    config: dict, design: FactorialDesign, responses: pd.DataFrame, relative_uncertainty: dict | None = None
) -> dict:
    """Effects, curvature, empirical functions, best levels for every response.

    ``relative_uncertainty`` (response -> fraction, :mod:`railtrack.study.discretisation`) adds the
    effects' ``discretisation_uncertainty`` and ``decision`` columns.

    Returns a dict of DataFrames (``effects``, ``curvature``, ``empirical``,
    ``predicted_vs_simulated``, ``optimum``, ``box_optimum``: the best levels over the vertices and inside the box) and ``functions`` (JSON-ready dicts).
    """
    a_cfg = config["analysis"]
    names = [r for r in a_cfg["responses"] if r in responses]
    y = responses.loc[list(design.coded.index), names]
    analysis = analyse(design, y, rule=a_cfg["significance"])
    functions = {r: analysis.empirical_function(r, terms=a_cfg["empirical_terms"]) for r in names}
    empirical = pd.concat([f.to_frame().assign(response=r) for r, f in functions.items()], ignore_index=True)
    stresses = [r for r in STRESSES if r in functions]
    centre = y.loc[design.centre_runs].mean() if design.centre_runs else y.mean()
    optimum = best_levels(
        {r: functions[r] for r in stresses},
        criterion="max_normalised",
        normalise_by={r: float(centre[r]) for r in stresses},
    )
    # the best point inside [-1, 1]^k: the vertices' for each stress, maybe interior for the combined criterion
    box = best_levels(
        {r: functions[r] for r in stresses},
        criterion="max_normalised",
        normalise_by={r: float(centre[r]) for r in stresses},
        region="box",
    )
    pvs = analysis.predicted_vs_simulated_for(a_cfg["empirical_terms"])
    effects = analysis.effects
    if relative_uncertainty:
        from railtrack.study.discretisation import decide

        rel = {r: u for r, u in relative_uncertainty.items() if r in names}
        effects = decide(effects, y, design.factorial_runs, rel, a_cfg["significance"])
    return {
        "analysis": analysis,
        "effects": effects,
        "curvature": analysis.curvature.reset_index(),
        "empirical": empirical,
        "functions": {r: f.to_dict() for r, f in functions.items()},
        "predicted_vs_simulated": pvs,
        "optimum": optimum.reset_index(),
        "box_optimum": box.reset_index(),
    }
