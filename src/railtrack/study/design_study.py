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
import logging
from pathlib import Path

import numpy as np
import pandas as pd

from railtrack.doe import FactorialDesign, analyse, best_levels
from railtrack.errors import ModelError
from railtrack.io.atomic import atomic_path, log_to, write_text  # noqa: F401  (log_to: for the workflow scripts)
from railtrack.model.parameters import set_value, spec_leaf, validate_model
from railtrack.model.sections import rail_section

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


def check_config_file(path) -> None:
    """Read a study config file strictly: a repeated key (e.g. a factor letter) is an error.

    Snakemake's own YAML loader silently keeps the last of repeated keys.
    """
    from railtrack.io.modelfile import read_yaml

    read_yaml(path, "config file")


def check_factors(factors: dict) -> None:
    """Each factor: a model key of its own, two distinct levels valid for that key."""
    keys = {}
    for letter, f in factors.items():
        key = f.get("key") if isinstance(f, dict) else None
        if key in keys:
            raise ModelError(
                f"factors.{letter}.key = {key!r} is also the key of factor {keys[key]}: the later factor would "
                f"overwrite the earlier one and its effect would come out exactly 0; give each factor its own key"
            )
        keys[key] = letter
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
    """The study design from ``config['design']`` (generators, centre points, resolution).

    ``design.fold_over`` (``"full"`` or factor letter(s)) runs the fold-over of that
    design instead: its runs r01.. first (the same models), then the mirror-image runs.
    """
    d = config["design"]
    letters = list(config["factors"])
    design = FactorialDesign.from_generators(
        letters, d["generators"], center_points=d["center_points"], resolution=d.get("resolution")
    )
    fold = d.get("fold_over")
    if fold:
        design = design.fold_over(None if fold == "full" else fold)
    return design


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
    m["wheel"].update(
        {
            "mass": lc["wheel_mass"],
            "static_load": lc["static_load"],
            "speed": lc["speed_kmh"] / 3.6,
            "contact": lc["contact"],
            "hertz_constant": lc["hertz_constant"],
            "contact_stiffness": lc["contact_stiffness"],
        }
    )
    if lc.get("vehicle") is not None:  # several wheels (and the bogie frame): the model's vehicle section
        m["vehicle"] = copy.deepcopy(lc["vehicle"])
    return m


def model_at(config: dict, coded: dict) -> dict:
    """Validated model at a coded point ``{letter: x}`` (factors not named stay at 0)."""
    m = base_model(config)
    for letter, f in config["factors"].items():
        m = set_value(m, f["key"], factor_value(f, float(coded.get(letter, 0.0))))
    from railtrack.dynamics.guards import check_load_ramp
    from railtrack.model.typed import parse_model

    model = parse_model(m)
    check_load_ramp(model)  # before any job runs: the wheel path of every run of the study
    return _plain(model.to_dict())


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
            row["solve_time"] = float(ds.attrs.get("info_solve_time", np.nan))
            row["total_time"] = float(ds.attrs.get("info_total_time", np.nan))
            # the run's steadiness check (railtrack.dynamics.stresses.steadiness): start-up transient / end effect
            row["steady"] = bool(ds.attrs.get("info_steady", True))
            row["steady_flags"] = str(ds.attrs.get("info_steady_flags", ""))
            rows.append(row)
    df = pd.DataFrame(rows).set_index("run").sort_index()
    for run, flags in df.loc[~df["steady"], "steady_flags"].items():
        logging.getLogger(__name__).warning("run %s: zone maxima not steady (%s)", run, flags)
    return df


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
    optimum = best_levels(
        {r: functions[r] for r in stresses},
        criterion="max_normalised",
        normalise_by={r: float(centre[r]) for r in stresses},
    )
    pvs = analysis.predicted_vs_simulated_for(a_cfg["empirical_terms"])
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


# ---------------------------------------------------------------------------------------------
# Beyond the paper: speed sweep, alias check on the full factorial, follow-up designs


def study_point(
    point: str, design: FactorialDesign, optimum: pd.DataFrame | None = None, responses: pd.DataFrame | None = None
) -> dict:
    """Coded levels of a named point of the study: ``centre``, ``best`` or ``worst``.

    ``best``: the combined-criterion row (``max_normalised``) of ``optimum.csv``.
    ``worst``: the factorial run with the largest ``max_i sigma_i / sigma_i(centre)`` over
    the three stresses (factorial mean as normaliser without a centre run).
    """
    letters = list(design.factors)
    if point == "centre":
        return dict.fromkeys(letters, 0.0)
    if point == "best":
        if optimum is None:
            raise ValueError("the best point needs results/optimum.csv")
        return optimum_point(optimum, "max_normalised", letters)
    if point == "worst":
        if responses is None:
            raise ValueError("the worst point needs results/responses.csv")
        names = [r for r in STRESS_RESPONSES if r in responses]
        fact = responses.loc[design.factorial_runs, names]
        centre = responses.loc[design.centre_runs, names].mean() if design.centre_runs else fact.mean()
        run = (fact / centre).max(axis=1).idxmax()
        return {k: float(v) for k, v in design.coded.loc[run, letters].items()}
    raise ValueError(f"unknown point {point!r}: centre, best or worst")


def speed_runs(config: dict) -> dict:
    """Run id ``{point}_{speed label}`` -> ``{"point", "speed_kmh"}`` of the speed sweep."""
    from railtrack.dynamics.resonance import speed_label

    sw = config["speed_sweep"]
    speeds = sorted(float(v) for v in sw["speeds_kmh"])
    for a, b in zip(speeds, speeds[1:]):
        if b - a <= SPEED_RESOLUTION_KMH or speed_label(a) == speed_label(b):
            raise ModelError(
                f"speed_sweep.speeds_kmh: {a:g} and {b:g} km/h are the same or nearly the same speed "
                f"(closer than {SPEED_RESOLUTION_KMH:g} km/h); list each speed once"
            )
    out = {}
    for point in sw["points"]:
        for kmh in sw["speeds_kmh"]:
            out[f"{point}_{speed_label(kmh)}"] = {"point": point, "speed_kmh": float(kmh)}
    return out


#: speeds of a sweep closer than this are one speed repeated [km/h]
SPEED_RESOLUTION_KMH = 0.01


def speed_point_model(config: dict, coded: dict, kmh: float) -> dict:
    """Plain validated model at a coded point and speed (time step rule of ``speed_sweep``)."""
    from railtrack.dynamics.resonance import speed_model

    sw = config["speed_sweep"]
    m = speed_model(
        model_at(config, coded),
        kmh,
        config["load_case"]["speed_kmh"],
        constant_step_length=sw["constant_step_length"],
        max_time_step=sw["max_time_step"],
    )
    return _plain(m)


def read_sweep_maxima(path) -> dict:
    """Maxima, their normalised values (max / static) and the minimum contact force of one run."""
    import xarray as xr

    row = {}
    with xr.open_dataset(path) as ds:
        for name, var in RESPONSES.items():
            if var in ds:
                row[name] = float(ds[var])
                row[f"{name}_normalised"] = float(ds[var].attrs.get("normalised", np.nan))
        row["min_contact_force"] = float(ds["min_contact_force"]) if "min_contact_force" in ds else np.nan
        row["time_step"] = float(ds.attrs.get("info_time_step", np.nan))
        row["solve_time"] = float(ds.attrs.get("info_solve_time", np.nan))
    return row


def speed_sweep_table(runs: dict, paths: dict, resonances: dict) -> pd.DataFrame:
    """``sweep.csv``: one row per point and speed with maxima, v/S and the resonance.

    ``runs``: run id -> {point, speed_kmh}; ``paths``: run id -> NetCDF path;
    ``resonances``: point -> :func:`railtrack.dynamics.resonance.wheel_track_resonance`.
    """
    rows = []
    for run, meta in runs.items():
        res = resonances[meta["point"]]
        v = meta["speed_kmh"] / 3.6
        row = {
            "run": run,
            "point": meta["point"],
            "speed_kmh": meta["speed_kmh"],
            "sleeper_passing_hz": v / res["sleeper_spacing"],
        }
        row.update(read_sweep_maxima(paths[run]))
        row.update(
            {
                k: res[k]
                for k in (
                    "sleeper_spacing",
                    "f_res_sleeper_hz",
                    "f_res_midspan_hz",
                    "critical_speed_sleeper_kmh",
                    "critical_speed_midspan_kmh",
                )
            }
        )
        row["passing_over_resonance"] = row["sleeper_passing_hz"] / res["f_res_sleeper_hz"]
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["point", "speed_kmh"]).reset_index(drop=True)


def full_design(config: dict) -> FactorialDesign:
    """The full two-level factorial over the study's factors (2^8 = 256 runs)."""
    return FactorialDesign.full(list(config["factors"]))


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


def followup_factors(config: dict, effects: pd.DataFrame | None = None) -> list[str]:
    """Factors of the follow-up: the configured list, or the ``n_factors`` largest
    ``max over the stresses of |main effect| / factorial mean`` (``auto``)."""
    fu = config["followup"]
    letters = list(config["factors"])
    if fu["factors"] != "auto":
        bad = [f for f in fu["factors"] if f not in letters]
        if bad or len(set(fu["factors"])) != len(fu["factors"]):
            raise ValueError(f"followup.factors {fu['factors']} must be distinct letters of {''.join(letters)}")
        return list(fu["factors"])
    if effects is None:
        raise ValueError("followup.factors: auto needs results/effects.csv")
    score = {}
    for r in STRESS_RESPONSES:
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
    letters = list(config["factors"])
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

    letters = list(config["factors"])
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
    stresses = [r for r in STRESS_RESPONSES if r in fits]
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
