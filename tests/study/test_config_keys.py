"""The study config keys are declared once (railtrack.study.config_keys): the workflow's schema and
docs/config-keys.md are generated from them and up to date, the defaults Snakemake fills in from the
schema are the declared ones, and config/config.yaml states no default again."""

from __future__ import annotations

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml
from snakemake.utils import validate

from railtrack.errors import ModelError
from railtrack.io.studyconfig import check_keys, load_study_config
from railtrack.study import config_spec
from railtrack.study.config_keys import with_defaults

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / config_spec.SCHEMA_FILE
#: every configfile the project ships, each merged on top of config/config.yaml as the workflow merges it
SHIPPED = [
    [],
    *[[p] for p in sorted((ROOT / "config").rglob("*.yaml")) if p.name != "config.yaml" and "models" not in p.parts],
]


@pytest.mark.parametrize("rel", list(config_spec.generated_files()), ids=str)
def test_generated_files_are_up_to_date(rel):
    text = (ROOT / rel).read_text(encoding="utf-8")
    assert text == config_spec.generated_files()[rel], f"{rel} is stale: run {config_spec.COMMAND}"


def test_check_finds_a_stale_file_and_write_fixes_it(tmp_path):
    assert config_spec.main(["--root", str(ROOT), "--check"]) == 0
    (tmp_path / "workflow" / "schemas").mkdir(parents=True)
    (tmp_path / "docs").mkdir()
    assert config_spec.main(["--root", str(tmp_path), "--check"]) == 1
    assert config_spec.main(["--root", str(tmp_path), "--write"]) == 0
    assert config_spec.main(["--root", str(tmp_path), "--check"]) == 0


@pytest.mark.parametrize("extra", SHIPPED, ids=lambda e: e[0].name if e else "config.yaml")
@pytest.mark.verifies(
    section="model",
    claim="the defaults Snakemake fills in from the generated schema are the declared ones",
    reference="second implementation (JSON-schema defaults of snakemake.utils.validate)",
    tolerance="equal configs",
)
def test_snakemake_fills_the_declared_defaults(extra):
    config = load_study_config([ROOT / "config" / "config.yaml", *extra])
    filled = with_defaults(config)
    validate(config, str(SCHEMA))
    assert config == filled


def test_the_study_file_states_no_default():
    """config/config.yaml: only what the study chooses (a key equal to its declared default is a second copy)."""
    study = load_study_config([ROOT / "config" / "config.yaml"])
    defaults = with_defaults({"factors": {}})
    repeated = [
        f"{section}.{key}"
        for section, keys in study.items()
        if isinstance(keys, dict) and section not in ("factors", "base_model")
        for key, value in keys.items()
        if defaults[section].get(key) == value
    ]
    assert not repeated, f"config/config.yaml repeats the defaults of {repeated}"


def test_every_declared_key_is_in_the_docs_and_the_schema():
    doc = (ROOT / config_spec.KEYS_DOC_FILE).read_text()
    schema = config_spec.json_schema()
    for key, _ in config_spec.leaves():
        assert f"`{key}`" in doc, key
        node = schema
        for part in key.split("."):
            node = node["additionalProperties"] if part == "X" else node["properties"][part]
        assert "description" in node, key


@pytest.mark.parametrize(
    "patch",
    [
        {"solver_check": {"time_step": 2.0e-3}},
        {"solver_check": {"tolerance": 0.0}},
        {"followup": {"grid": 2}},
        {"followup": {"factors": ["a"]}},
        {"design": {"generators": ["F=abc"]}},
        {"design": {"fold_over": "half"}},
        {"speed_sweep": {"points": ["middle"]}},
        {"speed_sweep": {"speeds_kmh": []}},
        {"analysis": {"responses": ["sigma_D"]}},
        {"discretisation": {"mesh_factor": 5}},
        {"factors": {"a": {"name": "x", "key": "track.pad.stiffness", "low": 1, "high": 2}}},
        {"factors": {"A": {"name": "x", "key": "track.pad.stiffness", "low": 1}}},
    ],
    ids=str,
)
def test_the_generated_schema_keeps_every_constraint(patch):
    config = load_study_config([ROOT / "config" / "config.yaml"])
    for section, keys in patch.items():
        config.setdefault(section, {}).update(keys)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(config_spec.json_schema(), registry=_registry()).validate(config)


def _registry():
    from referencing import Registry, Resource

    model = yaml.safe_load((SCHEMA.parent / "model.schema.yaml").read_text())
    return Registry().with_resource("model.schema.yaml", Resource.from_contents(model))


def test_a_misspelt_key_is_named_with_the_closest_declared_one():
    schema = yaml.safe_load(SCHEMA.read_text())
    config = copy.deepcopy(load_study_config([ROOT / "config" / "config.yaml"]))
    config["solver_check"] = {"time_stepp": 1.0e-5}
    with pytest.raises(ModelError, match="did you mean solver_check.time_step"):
        check_keys(config, schema)
