"""The study configuration to one model per run: base model, factor levels, the speed sweep's models."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from railtrack.doe import to_physical
from railtrack.errors import ModelError
from railtrack.study import models
from railtrack.study.speed_sweep import speed_model

ROOT = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_the_base_model_carries_the_wheel_once_at_100_kmh():
    wheel = models.model_at(CONFIG, {})["wheel"]  # the model defaults: the config restates none of them
    assert wheel["speed"] == 100.0 / 3.6  # exactly the float of 100 km/h in m/s
    assert wheel["speed"] * 3.6 == 100.0
    assert (wheel["mass"], wheel["static_load"], wheel["contact"]) == (1925.0, 9.9e4, "hertz")


def test_a_config_with_load_case_says_where_its_keys_went():
    cfg = copy.deepcopy(CONFIG)
    cfg["load_case"] = {"wheel_mass": 1925.0, "speed_kmh": 100.0}
    with pytest.raises(ModelError) as err:
        models.run_models(cfg)
    msg = str(err.value)
    assert "load_case.wheel_mass -> base_model.wheel.mass [kg]" in msg
    assert "load_case.speed_kmh -> base_model.wheel.speed [m/s]" in msg


@pytest.mark.verifies(
    section="model",
    claim="the study's factor levels are the DOE coded-to-physical conversion",
    reference="second implementation",
    tolerance="exact",
)
def test_factor_levels_are_the_doe_coded_to_physical_conversion():
    design = models.build_design(CONFIG)
    numeric = {k: f for k, f in CONFIG["factors"].items() if f["key"] != models.RAIL_KEY}
    levels = {k: (f["low"], f["high"]) for k, f in numeric.items()}
    physical = to_physical(design.coded, levels)
    for run, row in design.coded.iterrows():
        for letter, f in numeric.items():
            assert models.factor_value(f, row[letter]) == physical.loc[run, letter]  # one formula: identical
    f = numeric["D"]
    assert models.factor_value(f, -1.0) == f["low"] and models.factor_value(f, 0.0) == 0.5 * (f["low"] + f["high"])
    assert models.factor_value(f, 1.0) == pytest.approx(f["high"], rel=1e-15)


def test_the_rail_factor_interpolates_between_the_two_rails():
    rail = CONFIG["factors"]["C"]
    assert models.factor_value(rail, -1.0) == "R65" and models.factor_value(rail, 1.0) == "R75"
    assert models.factor_value(rail, 0.0) == {"between": ["R65", "R75"], "fraction": 0.5}


def test_speed_model_keeps_the_distance_per_step_and_caps_the_step():
    base = models.model_at(CONFIG, {})
    v0, dt0, out0 = base["wheel"]["speed"], base["solver"]["time_step"], base["evaluation"]["output_time_step"]
    same = speed_model(base, 100.0)
    assert same["solver"]["time_step"] == dt0 and same["evaluation"]["output_time_step"] == out0
    for kmh in (50.0, 160.0):
        m = speed_model(base, kmh, max_time_step=1.0)
        v = m["wheel"]["speed"]
        assert v == kmh / 3.6
        assert m["solver"]["time_step"] * v == pytest.approx(dt0 * v0, rel=1e-14)
        assert m["evaluation"]["output_time_step"] * v == pytest.approx(out0 * v0, rel=1e-14)
    slow = speed_model(base, 5.0, max_time_step=2.0e-4)
    assert slow["solver"]["time_step"] == 2.0e-4  # 20 x the study's 5e-5 s capped
    kept = speed_model(base, 50.0, constant_step_length=False)
    assert kept["solver"]["time_step"] == dt0


def test_the_order_of_the_factors_in_the_config_does_not_change_the_runs():
    """A --configfile overriding one factor moves it to the front of config['factors'] (Snakemake's merge)."""
    moved = copy.deepcopy(CONFIG)
    moved["factors"] = {"D": moved["factors"]["D"], **{k: v for k, v in moved["factors"].items() if k != "D"}}
    assert list(moved["factors"])[0] == "D"
    assert models.build_design(moved).coded.equals(models.build_design(CONFIG).coded)
    assert models.run_models(moved) == models.run_models(CONFIG)
