"""One YAML rule for numbers (YAML 1.2 core schema) in model files, study configs and overrides, against
the YAML 1.2.2 specification's core schema (section 10.3.2, tag resolution) and PyYAML's YAML 1.1 reading."""

from __future__ import annotations

import pytest
import yaml

from railtrack.errors import ModelError
from railtrack.io.modelfile import parse_yaml
from railtrack.io.studyconfig import check_keys, load_study_config
from railtrack.io.yaml12 import loads, resolve_strings

# text -> (YAML 1.2 core schema, what PyYAML's YAML 1.1 SafeLoader makes of it)
CASES = {
    "2.5e8": (2.5e8, "2.5e8"),
    "1e8": (1e8, "1e8"),
    "-4.0e6": (-4.0e6, "-4.0e6"),
    "1:30": ("1:30", 90),
    "010": (10, 8),
    "0o10": (8, "0o10"),
    "0x10": (16, 16),
    "yes": ("yes", True),
    "off": ("off", False),
    "true": (True, True),
    "2001-12-14": ("2001-12-14", None),  # 1.1: a date
    "~": (None, None),
    ".inf": (float("inf"), float("inf")),
    "1_000": ("1_000", 1000),
}


@pytest.mark.parametrize("text", CASES)
def test_scalars_follow_yaml_1_2(text):
    core, yaml11 = CASES[text]
    assert loads(f"v: {text}")["v"] == core
    assert parse_yaml(f"v: {text}", "test")["v"] == core  # the strict model-file reader: the same rule
    assert resolve_strings({"v": text})["v"] == core  # a --config value that arrived as text
    if yaml11 is not None:
        assert yaml.safe_load(f"v: {text}")["v"] == yaml11  # why the rule is needed


def test_quoted_strings_stay_strings():
    assert loads('v: "2.5e8"')["v"] == "2.5e8"


def test_a_study_config_merges_files_then_overrides(tmp_path):
    base, extra = tmp_path / "base.yaml", tmp_path / "extra.yaml"
    base.write_text("factors:\n  D: {name: k_pad, key: track.pad.stiffness, low: 1e8, high: 3e8}\n")
    extra.write_text("factors:\n  D: {high: 2.5e8}\n")
    cfg = load_study_config([base, extra], {"base_model": {"track": {"n_bays": "12"}}})
    assert cfg["factors"]["D"] == {"name": "k_pad", "key": "track.pad.stiffness", "low": 1e8, "high": 2.5e8}
    assert cfg["base_model"]["track"]["n_bays"] == 12


def test_a_repeated_key_in_a_config_file_is_refused(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("design: {}\ndesign: {}\n")
    with pytest.raises(ModelError, match="repeated"):
        load_study_config([path])


SCHEMA = {
    "additionalProperties": False,
    "properties": {
        "design": {"additionalProperties": False, "properties": {"generators": {}, "center_points": {}}},
        "factors": {"additionalProperties": {"additionalProperties": False, "properties": {"low": {}, "high": {}}}},
    },
}


@pytest.mark.parametrize(
    "config, message",
    [
        ({"desing": {}}, "config key desing is not known; did you mean design?"),
        (
            {"design": {"center_point": 1}},
            "config key design.center_point is not known; did you mean design.center_points?",
        ),
        ({"factors": {"A": {"hihg": 1}}}, "config key factors.A.hihg is not known; did you mean factors.A.high?"),
    ],
)
def test_a_misspelt_config_key_gets_did_you_mean(config, message):
    with pytest.raises(ModelError) as err:
        check_keys(config, SCHEMA)
    assert message in str(err.value)


def test_known_keys_pass():
    check_keys({"design": {"generators": []}, "factors": {"A": {"low": 1, "high": 2}}}, SCHEMA)
