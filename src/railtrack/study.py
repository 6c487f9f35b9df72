"""The paper's design study: factors, design, one model per run, responses, analysis.

A study configuration (``config/config.yaml``) names the eight factors with their model
key and physical levels, the design (generators and centre points), the load case and a
base model for everything else. This module turns it into one validated model per run
(the ``params`` of the Snakemake solver jobs), collects the responses from the runs'
NetCDF files and runs the factorial analysis of :mod:`railtrack.doe`.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd

from .atomic import atomic_path, log_to, write_text  # noqa: F401  (log_to: for the workflow scripts)
from .doe import FactorialDesign, analyse, best_levels
from .errors import ModelError
from .parameters import set_value, spec_leaf, validate_model
from .sections import rail_section

#: response columns of ``responses.csv`` and the NetCDF scalar each comes from
RESPONSES = {
    "sigma_rail_seat": "max_sigma_rail_seat",
    "sigma_sleeper_centre": "max_sigma_sleeper_centre",
    "sigma_rail": "max_sigma_rail",
    "contact_force": "max_contact_force",
    "wheel_displacement": "max_wheel_displacement",
}
STRESS_RESPONSES = ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"]
RAIL_KEY = "track.rail.section"


def _plain(obj):
    """Builtin types only, dict keys sorted: Snakemake compares params by repr()."""
    if isinstance(obj, dict):
        return {str(k): _plain(obj[k]) for k in sorted(obj)}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj)
    return obj


def check_factors(factors: dict) -> None:
    """Each factor: a model key, two distinct levels valid for that key."""
    for letter, f in factors.items():
        where = f"factors.{letter}"
        key = f.get("key")
        try:
            leaf = spec_leaf(key)
        except (KeyError, TypeError, AttributeError):
            raise ModelError(f"{where}.key = {key!r} is not a model key (see `railtrack describe`)") from None
        if key == RAIL_KEY:
            for lv in ("low", "high"):
                rail_section(f[lv])
        elif leaf.kind != "number":
            raise ModelError(f"{where}.key = {key!r} is not a numeric model key or {RAIL_KEY}")
        else:
            for lv in ("low", "high"):
                validate_model(set_value({}, key, f[lv]))  # reuses the key's own range check
        if f["low"] == f["high"]:
            raise ModelError(f"{where}: low and high level are both {f['low']!r}; a factor needs two levels")


def build_design(config: dict) -> FactorialDesign:
    """The study design from ``config['design']`` (generators, centre points, resolution)."""
    d = config["design"]
    letters = list(config["factors"])
    return FactorialDesign.from_generators(letters, d["generators"], center_points=d["center_points"],
                                           resolution=d.get("resolution"))


def factor_value(factor: dict, coded: float):
    """Model value of a factor at a coded level (linear between low and high; rails interpolated)."""
    low, high = factor["low"], factor["high"]
    if factor["key"] == RAIL_KEY:
        if coded == -1:
            return low
        if coded == 1:
            return high
        return {"between": [low, high], "fraction": float((coded + 1.0) / 2.0)}
    return float(low + (coded + 1.0) / 2.0 * (high - low))


def physical_value(factor: dict, coded: float) -> float:
    """A number for tables: the level itself, or the rail cross-section area [m^2]."""
    if factor["key"] == RAIL_KEY:
        a, b = rail_section(factor["low"]).area, rail_section(factor["high"]).area
        return float(a + (coded + 1.0) / 2.0 * (b - a))
    return factor_value(factor, coded)


def base_model(config: dict) -> dict:
    """The base model: ``config['base_model']`` with the load case applied."""
    m = copy.deepcopy(config.get("base_model") or {})
    lc = config["load_case"]
    m.setdefault("wheel", {})
    m["wheel"].update({"mass": lc["wheel_mass"], "static_load": lc["static_load"],
                       "speed": lc["speed_kmh"] / 3.6, "contact": lc["contact"],
                       "hertz_constant": lc["hertz_constant"], "contact_stiffness": lc["contact_stiffness"]})
    return m


def model_at(config: dict, coded: dict) -> dict:
    """Validated model at a coded point ``{letter: x}`` (factors not named stay at 0)."""
    m = base_model(config)
    for letter, f in config["factors"].items():
        m = set_value(m, f["key"], factor_value(f, float(coded.get(letter, 0.0))))
    return _plain(validate_model(m))


def run_models(config: dict, design: FactorialDesign | None = None) -> dict:
    """One plain (repr-stable) validated model per run id."""
    design = design or build_design(config)
    return {run: model_at(config, row.to_dict()) for run, row in design.coded.iterrows()}


def design_table(config: dict, design: FactorialDesign) -> pd.DataFrame:
    """Run id, coded A..H and physical values side by side (``design.csv``)."""
    coded = design.coded
    out = coded.copy()
    for letter, f in config["factors"].items():
        unit = "m^2" if f["key"] == RAIL_KEY else spec_leaf(f["key"]).unit
        col = f"{f['name']} [{unit}]"
        out[col] = [physical_value(f, x) for x in coded[letter]]
        if f["key"] == RAIL_KEY:
            out[f"{f['name']} rail"] = [str(factor_value(f, x)) if x in (-1, 1) else f"{f['low']}..{f['high']}@{(x + 1) / 2:.2f}" for x in coded[letter]]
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
    """Maxima and the sections that carried them from the runs' NetCDF files."""
    import xarray as xr

    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            row = {"run": Path(p).stem}
            for name, var in RESPONSES.items():
                if var not in ds:
                    continue
                row[name] = float(ds[var])
                attrs = ds[var].attrs
                for sec in ("sleeper", "bay"):
                    if sec in attrs:
                        row[f"{name}_{sec}"] = int(attrs[sec])
                row[f"{name}_position"] = float(attrs.get("wheel_position", np.nan))
            row["solve_time"] = float(ds.attrs.get("info.solve_time", np.nan))
            row["total_time"] = float(ds.attrs.get("info.total_time", np.nan))
            rows.append(row)
    return pd.DataFrame(rows).set_index("run").sort_index()


def analyse_study(config: dict, design: FactorialDesign, responses: pd.DataFrame) -> dict:
    """Effects, curvature, empirical functions, best levels for every response.

    Returns a dict of DataFrames (``effects``, ``curvature``, ``empirical``,
    ``predicted_vs_simulated``, ``optimum``) and ``functions`` (JSON-ready dicts).
    """
    a_cfg = config["analysis"]
    names = [r for r in a_cfg["responses"] if r in responses]
    y = responses.loc[list(design.coded.index), names]
    analysis = analyse(design, y, rule=a_cfg["significance"])
    functions = {r: analysis.empirical_function(r, terms=a_cfg["empirical_terms"]) for r in names}
    empirical = pd.concat([f.to_frame().assign(response=r) for r, f in functions.items()], ignore_index=True)
    stresses = [r for r in STRESS_RESPONSES if r in functions]
    centre = y.loc[design.centre_runs].mean() if design.centre_runs else y.mean()
    optimum = best_levels({r: functions[r] for r in stresses}, criterion="max_normalised",
                          normalise_by={r: float(centre[r]) for r in stresses})
    pvs = analysis.predicted_vs_simulated_for(a_cfg["empirical_terms"]) if hasattr(analysis, "predicted_vs_simulated_for") else analysis.predicted_vs_simulated
    return {
        "analysis": analysis,
        "effects": analysis.effects,
        "curvature": analysis.curvature.reset_index(),
        "empirical": empirical,
        "functions": {r: f.to_dict() for r, f in functions.items()},
        "predicted_vs_simulated": pvs,
        "optimum": optimum.reset_index(),
    }


def optimum_point(optimum: pd.DataFrame, criterion: str, letters) -> dict:
    """Coded levels of one row of the optimum table."""
    row = optimum.set_index("criterion").loc[criterion]
    return {k: float(row[k]) for k in letters}


def dump_json(obj, path):
    """Write JSON atomically."""
    write_text(json.dumps(obj, indent=2, sort_keys=True, default=float), path)



def write_csv(df: pd.DataFrame, path, **kwargs):
    """Write a CSV atomically."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, **kwargs)
