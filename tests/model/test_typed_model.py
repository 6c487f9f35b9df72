"""The typed model and what is generated from the one specification: describe, schema, docs table."""

import copy
import dataclasses
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml

from railtrack.errors import ModelError
from railtrack.io.modelfile import load_model
from railtrack.model import spec
from railtrack.model.keys import SECTION_CLASSES
from railtrack.model.parameters import validate_model
from railtrack.model.typed import parse_model

ROOT = Path(__file__).resolve().parents[2]
MODEL_FILES = sorted((ROOT / "config" / "models").glob("*.yaml"))


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: p.name)
@pytest.mark.verifies(
    section="model",
    claim="the typed model gives back the validated mapping of every example model file, key order included",
    reference="identity",
    tolerance="exact",
)
def test_typed_model_round_trips_to_the_validated_mapping(path):
    d = load_model(path)
    m = parse_model(d)
    assert m.to_dict() == d
    assert list(m.to_dict()) == list(d)  # same key order: the NetCDF attribute is json.dumps of it
    assert m.track.pad.stiffness == d["track"]["pad"]["stiffness"]
    assert m.wheel.speed == d["wheel"]["speed"]
    assert m.evaluation.last_sleeper == d["evaluation"]["last_sleeper"]
    assert parse_model(m) is m


def test_typed_model_is_immutable_and_to_dict_is_a_copy():
    m = parse_model({})
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.track.pad.stiffness = 1.0
    d = m.to_dict()
    d["track"]["pad"]["stiffness"] = 1.0
    assert m.to_dict()["track"]["pad"]["stiffness"] == 2.0e8


def test_typed_model_resolves_rail_segments_and_wheels():
    m = parse_model({"track": {"rail": {"section": "UIC60"}}})
    assert m.track.rail.section.name == "UIC60"
    assert len(m.track.sleeper.segments) == 5
    assert m.track.sleeper.segments[0].top_width == pytest.approx(0.170)
    assert sum(s.length for s in m.track.sleeper.segments) == pytest.approx(1.35)
    (w,) = m.wheels
    assert (w.offset, w.mass, w.static_load) == (0.0, 1925.0, 99.0e3)
    v = parse_model(load_model(ROOT / "config" / "models" / "m62_bogie.yaml"))
    listed = load_model(ROOT / "config" / "models" / "m62_bogie.yaml")["vehicle"]["wheels"]
    assert [wh.offset for wh in v.wheels] == [item["offset"] for item in listed]
    assert all(wh.mass == item.get("mass", v.wheel.mass) for wh, item in zip(v.wheels, listed))


def test_with_values_validates_the_new_value():
    m = parse_model({})
    assert m.with_values({"wheel.speed": 20.0}).wheel.speed == 20.0
    assert m.wheel.speed == pytest.approx(100 / 3.6)
    with pytest.raises(ModelError, match=r"wheel.speed must be > 0 \[m/s\], got -1.0"):
        m.with_values({"wheel.speed": -1.0})


@pytest.mark.verifies(
    section="model",
    claim="parsing raises the same messages as validation (key, value, what is allowed)",
    reference="identity",
    tolerance="exact message",
)
def test_parse_model_raises_the_validation_messages():
    with pytest.raises(ModelError, match=r"track.pad.stiffness must be > 0 \[N/m\], got -5.0"):
        parse_model({"track": {"pad": {"stiffness": -5.0}}})


@pytest.mark.parametrize("rel", list(spec.generated_files()), ids=str)
@pytest.mark.verifies(
    section="model",
    claim="the model schema, `railtrack describe` and docs/model-keys.md are generated from the specification and up to date",
    reference="identity (regenerated)",
    tolerance="byte-identical",
)
def test_generated_files_are_up_to_date(rel):
    text = (ROOT / rel).read_text(encoding="utf-8")
    assert text == spec.generated_files()[rel], f"{rel} is stale: run python -m railtrack.model.spec --write"


def test_spec_check_command_reports_a_stale_file(tmp_path):
    assert spec.main(["--root", str(ROOT), "--check"]) == 0
    (tmp_path / "docs").mkdir()
    (tmp_path / "workflow" / "schemas").mkdir(parents=True)
    assert spec.main(["--root", str(tmp_path), "--check"]) == 1
    assert spec.main(["--root", str(tmp_path), "--write"]) == 0
    assert spec.main(["--root", str(tmp_path), "--check"]) == 0


def test_docs_table_has_one_row_per_key():
    rows = [line for line in spec.keys_markdown().splitlines() if line.startswith("| `")]
    assert [r.split("`")[1] for r in rows] == [k for k, _ in spec.leaves()]
    pad = next(r for r in rows if r.startswith("| `track.pad.stiffness`"))
    assert "| N/m | `200000000` | > 0 |" in pad


def _schema():
    return yaml.safe_load((ROOT / spec.SCHEMA_FILE).read_text())


def test_schema_gives_type_description_and_default_of_every_key():
    schema = _schema()
    for key, p in spec.leaves():
        node = schema
        for part in key.split("."):
            node = node["properties"][part]
        assert "type" in node and node["description"].startswith(p.doc) and node["default"] == p.default, key
        if p.minimum is not None:
            assert node["exclusiveMinimum" if p.exclusive_minimum else "minimum"] == p.minimum, key
        if p.choices:
            assert node["enum"][: len(p.choices)] == list(p.choices), key


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: p.name)
def test_schema_accepts_the_model_files_and_their_completed_form(path):
    validator = jsonschema.Draft202012Validator(_schema())
    validator.validate(yaml.safe_load(path.read_text()))
    validator.validate(load_model(path))


@pytest.mark.parametrize(
    "bad",
    [
        {"track": {"pad": {"stiffness": -1.0}}},
        {"track": {"pad": {"stifness": 1.0}}},
        {"wheel": {"contact": "glue"}},
        {"wheel": {"speed": 500.0}},
        {"solver": {"n_modes": 0}},
        {"vehicle": {"wheels": [{"mass": 1.0}]}},
    ],
    ids=str,
)
@pytest.mark.verifies(
    section="model",
    claim="the model schema refuses what the validator refuses, and Snakemake resolves it",
    reference="second implementation (JSON schema)",
    tolerance="same verdict",
)
def test_schema_refuses_what_validate_model_refuses(bad):
    with pytest.raises(ModelError):
        validate_model(bad)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(_schema()).validate(bad)


def test_snakemake_validate_resolves_the_model_schema_and_leaves_base_model_alone():
    from snakemake.utils import validate

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    before = copy.deepcopy(config["base_model"])
    validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))
    assert config["base_model"] == before  # the study's models do not change
    config["base_model"].setdefault("track", {})["pad"] = {"stiffnes": 1.0}
    with pytest.raises(Exception, match="stiffnes"):
        validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))


def test_importing_the_model_package_stays_cheap():
    code = (
        "import sys, railtrack.model.typed, railtrack.model.spec, railtrack.model.parameters; "
        "print(sorted(m for m in ('scipy', 'xarray', 'pandas', 'numpy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.verifies(
    section="model",
    claim="the physics does not validate a parsed model again",
    reference="identity (validator spied)",
    tolerance="0 calls",
)
def test_the_physics_does_not_validate_a_parsed_model_again(monkeypatch):
    """simulate parses a mapping once; given a Model, nothing below validates."""
    from railtrack.dynamics.run import simulate
    from railtrack.model import typed
    from railtrack.track.assembly import TrackModel

    model = parse_model(
        {
            "track": {"n_bays": 8},
            "wheel": {"entry_bay": 0.5, "exit_bay": 7.5},
            "solver": {"start": "rest", "n_modes": 20, "time_step": 2e-4},
            "evaluation": {"first_sleeper": 3, "last_sleeper": 6},
        }
    )
    calls = []
    monkeypatch.setattr(typed, "validate_model", lambda d: calls.append(d) or validate_model(d))
    TrackModel(parse_model(model))
    result = simulate(model, steps=3)
    assert calls == []
    assert result.model is model
    simulate(model.to_dict(), steps=3)
    assert len(calls) == 1  # a mapping: parsed once, at the edge


def test_describe_schema_prints_the_generated_schema(capsys):
    from railtrack import cli

    assert cli.main(["describe", "--format", "schema"]) == 0
    out = capsys.readouterr().out
    assert out == (ROOT / spec.SCHEMA_FILE).read_text(encoding="utf-8")
    assert yaml.safe_load(out)["properties"]["wheel"]["properties"]["speed"]["maximum"] == 200.0


@pytest.mark.verifies(
    section="model",
    claim="each key is declared once, on its section dataclass: every key of the specification is the parsed model's field holding the validated value, every field a key or a section",
    reference="identity",
    tolerance="exact",
)
def test_each_declared_key_is_a_field_of_the_parsed_model():
    """The keys are declared once, on the section dataclasses: every key of MODEL_SPEC (collected from them)
    is the field of the same name of the parsed model, holding the validated value (the rail section and
    the segments resolved), and every dataclass field either declares a key or is a nested section."""
    model = parse_model({"track": {"pad": {"stiffness": 3.0e8}}})
    plain = model.to_dict()
    for key, p in spec.leaves():
        node, value = model, plain
        for part in key.split("."):
            node, value = getattr(node, part), value[part]
        if p.kind not in ("rail", "segments", "wheels"):
            assert node == value, key
    assert model.track.pad.stiffness == 3.0e8
    for name, cls in SECTION_CLASSES.items():
        declared = {f.name for f in dataclasses.fields(cls) if "param" in f.metadata or "section" in f.metadata}
        assert declared == {f.name for f in dataclasses.fields(cls) if f.name != "samples"}, name
