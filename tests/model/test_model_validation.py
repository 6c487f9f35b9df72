"""validate_model: defaults, and bad input rejected with a ModelError naming key, value and what is allowed."""

import re

import pytest

from railtrack.errors import ModelError
from railtrack.model.parameters import MODEL_SPEC, Param, flatten, set_value, spec_leaf, validate_model
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel


def _leaves(spec, prefix=""):
    for k, v in spec.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            yield from _leaves(v, key)
        else:
            yield key, v


def test_defaults_fill_every_key_and_validate():
    m = validate_model(None)
    assert m == validate_model({})
    flat = flatten(m)
    for key, p in _leaves(MODEL_SPEC):
        assert key in flat
        if p.kind == "number" and p.default is not None:
            assert flat[key] == pytest.approx(p.default)
    assert m["track"]["pad"]["stiffness"] == 2.0e8 and m["track"]["rail"]["section"] == "R65"
    # validation is idempotent and does not modify its input
    given = {"track": {"pad": {"stiffness": 1.5e8}}}
    assert validate_model(validate_model(given)) == validate_model(given)
    assert given == {"track": {"pad": {"stiffness": 1.5e8}}}


def test_every_leaf_documents_its_unit_and_meaning():
    for key, p in _leaves(MODEL_SPEC):
        assert isinstance(p, Param)
        assert p.doc, key
        assert spec_leaf(key) is p
        if p.kind in ("number", "integer"):
            assert p.unit, key


def _error(model) -> str:
    with pytest.raises(ModelError) as exc:
        validate_model(model)
    return str(exc.value)


@pytest.mark.parametrize(
    "key, value, allowed",
    [
        ("track.pad.stiffness", -1.0e8, "> 0"),
        ("track.pad.stiffness", 0.0, "> 0"),
        ("track.pad.damping", -10.0, ">= 0"),
        ("track.ballast.stiffness_centre", -5.0e6, ">= 0"),
        ("track.ballast.stiffness_end", -6.0e7, "> 0"),
        ("track.sleeper_spacing", 0, "> 0"),
        ("track.sleeper.mean_area", -0.04, "> 0"),
        ("track.rail.shear_coefficient", 1.5, "<= 1"),
        ("track.sleeper.poisson_ratio", 0.7, "<= 0.5"),
        ("track.n_bays", 1, ">= 2"),
        ("solver.n_modes", 0, ">= 1"),
        ("wheel.speed", -27.8, "> 0"),
    ],
)
def test_out_of_range_numbers(key, value, allowed):
    msg = _error(set_value({}, key, value))
    assert key in msg
    assert allowed in msg
    shown = repr(int(value)) if spec_leaf(key).kind == "integer" else repr(float(value))
    assert f"got {shown}" in msg


@pytest.mark.parametrize(
    "key, value, allowed",
    [
        ("track.pad.stiffness", "2.0e8", "number"),
        ("track.pad.stiffness", "stiff", "number"),
        ("track.pad.stiffness", True, "number"),
        ("track.pad.stiffness", [2e8], "number"),
        ("track.pad.stiffness", None, "empty: it takes a number > 0 [N/m]"),
        ("solver.eigensolver", None, 'empty: it takes one of krylov_schur, arpack, reduced (default "krylov_schur")'),
        ("solver.residual", None, "empty: it takes true or false (default true)"),
        ("track.sleeper_spacing", float("nan"), "finite"),
        ("track.n_bays", "25", "number"),
        ("track.rail.elements_per_bay", 4.5, "whole number"),
        ("solver.residual", "yes", "true or false"),
        ("track.rail.theory", "bernoulli", "timoshenko, euler-bernoulli"),
        ("track.rail.left_end", "fixed", "clamped, pinned, free"),
        ("solver.method", "newmark", "modal, direct"),
        ("wheel.contact", "hertzian", "rigid, linear, hertz"),
    ],
)
def test_wrong_types_and_choices(key, value, allowed):
    msg = _error(set_value({}, key, value))
    assert key in msg
    assert allowed in msg
    if value is not None:
        assert repr(value) in msg or str(value) in msg


def test_yaml_exponent_hint():
    """YAML 1.1 reads 4.0e6 (no exponent sign) as a string: the message says how to write it."""
    msg = _error({"track": {"pad": {"stiffness": "4.0e6"}}})
    assert "track.pad.stiffness" in msg and "'4.0e6'" in msg and "4.0e+6" in msg


def test_odd_elements_per_bay():
    msg = _error({"track": {"rail": {"elements_per_bay": 5}}})
    assert "track.rail.elements_per_bay" in msg and "even" in msg and "5" in msg
    validate_model({"track": {"rail": {"elements_per_bay": 6}}})


@pytest.mark.parametrize(
    "model, key",
    [
        ({"trak": {}}, "trak"),
        ({"track": {"pads": {}}}, "track.pads"),
        ({"track": {"pad": {"stifness": 2e8}}}, "track.pad.stifness"),
        ({"wheel": {"mass": 1925.0, "massa": 1}}, "wheel.massa"),
    ],
)
def test_unknown_key_names_key_and_allowed(model, key):
    msg = _error(model)
    assert f"unknown key {key}" in msg and "allowed keys are" in msg
    parent = key.rpartition(".")[0]
    allowed = MODEL_SPEC if not parent else spec_node(parent)
    for k in allowed:
        assert k in msg


def spec_node(dotted):
    node = MODEL_SPEC
    for part in dotted.split("."):
        node = node[part]
    return node


@pytest.mark.parametrize(
    "section, value",
    [
        ("R50", "R50"),
        ("r65", "r65"),
        ({"between": ["R65", "R99"], "fraction": 0.5}, "R99"),
        ({"between": ["R65", "R75"], "fraction": 1.5}, "1.5"),
        ({"between": ["R65", "R75"], "fraction": "0.5"}, "0.5"),
        ({"between": "R65", "fraction": 0.5}, "R65"),
        ({"area": 0.01}, "missing"),
        (65, "65"),
    ],
)
def test_bad_rail_names_the_key_the_value_and_the_rails(section, value):
    msg = _error({"track": {"rail": {"section": section}}})
    assert "track.rail.section" in msg
    assert value in msg
    if isinstance(section, str) or (isinstance(section, dict) and "R99" in str(section)):
        assert re.search(r"R65, R75, UIC60", msg)


@pytest.mark.parametrize(
    "segments, where",
    [
        ([{"length": 1.35, "width": 0.23, "height": 0.18}], "five segments"),
        (
            [{"length": 0.27, "width": 0.23, "height": 0.18}] * 4 + [{"length": 0.27, "width": 0.23}],
            "track.sleeper.segments[4]",
        ),
        (
            [{"length": 0.27, "width": 0.23, "height": 0.18}] * 4 + [{"length": 0.27, "width": 0.23, "height": -0.1}],
            "track.sleeper.segments[4].height",
        ),
    ],
)
def test_bad_sleeper_segments(segments, where):
    assert where in _error({"track": {"sleeper": {"segments": segments}}})


@pytest.mark.parametrize(
    "model, words",
    [
        ({"track": {"sleeper": {"rail_seat": 2.0}}}, ["track.sleeper.rail_seat", "2.0", "1.35"]),
        ({"track": {"sleeper": {"centre_portion": 1.4}}}, ["track.sleeper.centre_portion", "1.4", "1.35"]),
        ({"wheel": {"exit_bay": 40}}, ["wheel.exit_bay", "40", "track.n_bays (36)"]),
        ({"wheel": {"entry_bay": 30}}, ["wheel.entry_bay", "30"]),
        ({"evaluation": {"first_sleeper": 20, "last_sleeper": 10}}, ["evaluation.first_sleeper", "20", "10"]),
        ({"evaluation": {"first_sleeper": 1}}, ["evaluated zone", "wheel.entry_bay"]),
        ({"track": 5}, ["track", "mapping", "5"]),
        ([], ["model", "mapping"]),
    ],
)
def test_cross_key_consistency(model, words):
    msg = _error(model)
    for w in words:
        assert w in msg, (w, msg)


def test_trackmodel_validates_its_input():
    with pytest.raises(ModelError, match="track.pad.stiffness"):
        TrackModel(parse_model({"track": {"pad": {"stiffness": -2e8}}}))
    with pytest.raises(ModelError, match="unknown rail"):
        TrackModel(parse_model({"track": {"rail": {"section": "R50"}}}))


def test_nullable_keys_accept_none_and_valid_numbers():
    m = validate_model(
        {"track": {"sleeper": {"rigid_mass": None, "model": "rigid"}, "ballast": {"rigid_stiffness": 1.0e8}}}
    )
    assert m["track"]["sleeper"]["rigid_mass"] is None
    assert m["track"]["ballast"]["rigid_stiffness"] == 1.0e8
    assert "track.ballast.rigid_stiffness" in _error({"track": {"ballast": {"rigid_stiffness": -1.0}}})
