"""From a study configuration to one validated model per run.

A study configuration (``config/config.yaml``) names the factors with their model key and
physical levels, the design (generators and centre points) and a base model for every other
model key (the wheel and the vehicle included). This module checks the configuration,
builds the design and turns each run's coded levels into a validated, repr-stable model:
the ``params`` of the Snakemake solver jobs (``workflow/rules/common.smk``).
"""

from __future__ import annotations

import copy

import pandas as pd

from railtrack.doe import FactorialDesign
from railtrack.doe.coding import physical_level
from railtrack.errors import ModelError
from railtrack.io.tables import plain
from railtrack.model.parameters import set_value, spec_leaf, validate_model
from railtrack.model.sections import rail_section

#: the factor key whose levels are rail names (interpolated between two sections off the levels)
RAIL_KEY = "track.rail.section"

#: where the keys of the former ``load_case`` section of a study config live now
LOAD_CASE_KEYS = {
    "wheel_mass": "base_model.wheel.mass [kg]",
    "static_load": "base_model.wheel.static_load [N]",
    "speed_kmh": "base_model.wheel.speed [m/s] (100 km/h = 27.77777777777778 m/s)",
    "contact": "base_model.wheel.contact",
    "hertz_constant": "base_model.wheel.hertz_constant [N/m^1.5]",
    "contact_stiffness": "base_model.wheel.contact_stiffness [N/m]",
    "vehicle": "base_model.vehicle",
}


def check_config_file(path) -> None:
    """Read a study config file strictly: a repeated key (e.g. a factor letter) is an error.

    Snakemake's own YAML loader silently keeps the last of repeated keys.
    """
    from railtrack.io.modelfile import read_yaml

    read_yaml(path, "config file")


def check_config_sections(config: dict) -> None:
    """Check what the JSON schema would report less clearly, before it runs.

    Refuses the retired ``load_case`` section, saying where each of its keys went, and checks
    ``base_model`` with the model validator, so that a bad model key gets railtrack's message
    (the key, the value and what is allowed) instead of a dump of the schema.
    """
    if "load_case" in config:
        lc = config["load_case"] if isinstance(config["load_case"], dict) else {}
        moved = "; ".join(f"load_case.{k} -> {LOAD_CASE_KEYS.get(k, 'base_model.wheel.' + k)}" for k in lc) or (
            "; ".join(f"load_case.{k} -> {v}" for k, v in LOAD_CASE_KEYS.items())
        )
        raise ModelError(
            f"load_case = {config['load_case']!r}: the study config has no load_case section any more; "
            f"the wheel and the vehicle are part of base_model: {moved}"
        )
    base = config.get("base_model")
    if isinstance(base, dict):
        try:
            validate_model(base)
        except ModelError as e:
            raise ModelError(f"base_model: {e}") from None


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
        if key != RAIL_KEY and leaf.kind != "number":
            raise ModelError(f"{where}.key = {key!r} is not a numeric model key or {RAIL_KEY}")
        for lv in ("low", "high"):
            try:
                if key == RAIL_KEY:
                    rail_section(f[lv])
                else:
                    validate_model(set_value({}, key, f[lv]))  # reuses the key's own range check
            except ModelError as e:
                raise ModelError(f"{where}.{lv} = {f[lv]!r}: {e}") from None
        if f["low"] == f["high"]:
            raise ModelError(f"{where}: low and high level are both {f['low']!r}; a factor needs two levels")


def factor_letters(config: dict) -> list[str]:
    """The factors' letters in design order: alphabetical, whatever order the config lists them in.

    Snakemake's merge of a ``--configfile`` moves an overridden factor to the front of
    ``config['factors']``, and the rules hand the factors to their scripts with sorted keys: one
    fixed order keeps the run models, the design table and the analysis on the same columns.
    """
    return sorted(config["factors"])


def build_design(config: dict) -> FactorialDesign:
    """The study design from ``config['design']`` (generators, centre points, resolution).

    ``design.fold_over`` (``"full"`` or factor letter(s)) runs the fold-over of that
    design instead: its runs r01.. first (the same models), then the mirror-image runs.
    """
    d = config["design"]
    letters = factor_letters(config)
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
    return float(physical_level(coded, low, high))


def physical_value(factor: dict, coded: float) -> float:
    """A number for tables: the level itself, or the rail cross-section area [m^2]."""
    if factor["key"] == RAIL_KEY:
        return float(physical_level(coded, rail_section(factor["low"]).area, rail_section(factor["high"]).area))
    return factor_value(factor, coded)


def base_model(config: dict) -> dict:
    """The base model of the study: a copy of ``config['base_model']`` (wheel and vehicle included)."""
    check_config_sections(config)
    return copy.deepcopy(config.get("base_model") or {})


def model_at(config: dict, coded: dict) -> dict:
    """Validated model at a coded point ``{letter: x}`` (factors not named stay at 0)."""
    m = base_model(config)
    for letter, f in config["factors"].items():
        m = set_value(m, f["key"], factor_value(f, float(coded.get(letter, 0.0))))
    from railtrack.dynamics.guards import check_load_ramp
    from railtrack.model.typed import parse_model

    model = parse_model(m)
    check_load_ramp(model)  # before any job runs: the wheel path of every run of the study
    from railtrack.model.inert import check_factor_keys

    check_factor_keys(model, config["factors"])  # a factor on a key this model ignores would have effect 0
    return plain(model.to_dict())


def run_models(config: dict, design: FactorialDesign | None = None) -> dict:
    """One plain (repr-stable) validated model per run id."""
    design = design or build_design(config)
    return {run: model_at(config, row.to_dict()) for run, row in design.coded.iterrows()}


def optimum_point(optimum: pd.DataFrame, criterion: str, letters) -> dict:
    """Coded levels of one row (``criterion``) of an optimum table (``optimum.csv``)."""
    row = optimum.set_index("criterion").loc[criterion]
    return {k: float(row[k]) for k in letters}


def confirmation_model(config: dict, optimum_table, criterion: str) -> tuple[dict, dict]:
    """The model of ``criterion``'s best combination of levels in ``optimum_table`` (an optimum CSV such as
    ``results/analysis/optimum_predicted.csv``) and its coded point; ``config`` holds ``factors`` and
    ``base_model``. The rules ``confirm``, ``confirm_box`` and ``confirm_periodic`` run it."""
    point = optimum_point(pd.read_csv(optimum_table), criterion, factor_letters(config))
    return model_at(config, point), point
