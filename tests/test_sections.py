"""Sections catalogue: rails, interpolated centre-level rail, five-segment sleeper and A_sleeper scaling."""

from dataclasses import fields

import pytest

from railtrack.errors import ModelError
from railtrack.sections import (
    DEFAULT_SLEEPER_SEGMENTS,
    RailSection,
    SleeperSegment,
    interpolate_rails,
    mean_area,
    rail_from_spec,
    rail_names,
    rail_section,
    scale_segments,
)
from railtrack.track import TrackModel

PRIMARY = [f.name for f in fields(RailSection) if f.name != "name"]


def test_catalogue_names_and_values_match_track_data():
    """track-data.md table: mass, A, I, height and the derived W_foot, W_head (to the table's
    3 significant figures: 0.5 %; R75's W_head 432 cm^3 is quoted as unverified -> 1 %)."""
    assert rail_names() == ["R65", "R75", "UIC60"]
    r65, r75 = rail_section("R65"), rail_section("R75")
    assert (r65.mass_per_length, r65.area, r65.second_moment, r65.height) == pytest.approx((64.72, 82.65e-4, 3540e-8, 0.180))
    assert (r75.mass_per_length, r75.area, r75.second_moment, r75.height) == pytest.approx((74.41, 95.04e-4, 4490e-8, 0.192))
    assert r65.section_modulus_foot == pytest.approx(435e-6, rel=5e-3)
    assert r65.section_modulus_head == pytest.approx(358e-6, rel=5e-3)
    assert r75.section_modulus_foot == pytest.approx(509e-6, rel=5e-3)
    assert r75.section_modulus_head == pytest.approx(432e-6, rel=1e-2)
    assert rail_section("UIC60").mass_per_length == pytest.approx(60.21)
    # steel density implied by m/A is that of rail steel (7830-7850 kg/m^3)
    for name in rail_names():
        assert 7780 < rail_section(name).density < 7880


@pytest.mark.parametrize("bad", ["R50", "r65", "", "UIC 60", None, 65])
def test_unknown_rail_name_is_a_clear_error(bad):
    with pytest.raises(ModelError, match=r"unknown rail .*allowed rails are R65, R75, UIC60"):
        rail_section(bad)
    with pytest.raises(ModelError):
        rail_from_spec(bad)


def test_unknown_rail_in_between_spec_is_an_error():
    with pytest.raises(ModelError, match="R99"):
        rail_from_spec({"between": ["R65", "R99"], "fraction": 0.5})
    with pytest.raises(ModelError, match="between"):
        rail_from_spec({"between": ["R65"], "fraction": 0.5})
    with pytest.raises(ModelError, match=r"\[0, 1\]"):
        rail_from_spec({"between": ["R65", "R75"], "fraction": 1.2})
    with pytest.raises(ModelError, match="fraction must be a number"):
        rail_from_spec({"between": ["R65", "R75"], "fraction": "half"})


def test_centre_level_rail_is_linear_interpolation_of_every_property():
    """The coded-0 A_rail level: each tabulated property is the mean of R65 and R75; the derived
    section modulus is I/c of the interpolated I and c (0.4 % above the mean of the two W's)."""
    r65, r75 = rail_section("R65"), rail_section("R75")
    mid = rail_from_spec({"between": ["R65", "R75"], "fraction": 0.5})
    for k in PRIMARY:
        assert getattr(mid, k) == pytest.approx(0.5 * (getattr(r65, k) + getattr(r75, k)), rel=1e-14), k
    assert mid.section_modulus_foot == pytest.approx(mid.second_moment / mid.neutral_axis_to_foot, rel=1e-14)
    assert min(r65.section_modulus_foot, r75.section_modulus_foot) < mid.section_modulus_foot < max(r65.section_modulus_foot, r75.section_modulus_foot)
    assert "R65" in mid.name and "R75" in mid.name
    # the ends of the interpolation are the catalogue rails; a general fraction is linear
    for k in PRIMARY:
        assert getattr(interpolate_rails(r65, r75, 0.0), k) == getattr(r65, k)
        assert getattr(interpolate_rails(r65, r75, 1.0), k) == pytest.approx(getattr(r75, k), rel=1e-15)
        assert getattr(interpolate_rails(r65, r75, 0.25), k) == pytest.approx(0.75 * getattr(r65, k) + 0.25 * getattr(r75, k), rel=1e-14)


def test_track_model_uses_interpolated_rail():
    tr = TrackModel({"track": {"rail": {"section": {"between": ["R65", "R75"], "fraction": 0.5}}}})
    r65, r75 = rail_section("R65"), rail_section("R75")
    assert tr.rail_EI == pytest.approx(2.1e11 * 0.5 * (r65.second_moment + r75.second_moment), rel=1e-14)
    assert tr.rail_kGA == pytest.approx(0.4 * 8.1e10 * 0.5 * (r65.area + r75.area), rel=1e-14)


def test_explicit_rail_properties_and_missing_ones():
    spec = {"name": "test", "mass_per_length": 60.0, "area": 7.6e-3, "second_moment": 3.0e-5, "height": 0.17, "neutral_axis_to_foot": 0.08}
    r = rail_from_spec(spec)
    assert r.second_moment == 3.0e-5 and r.name == "test"
    with pytest.raises(ModelError, match="missing second_moment"):
        rail_from_spec({k: v for k, v in spec.items() if k != "second_moment"})
    with pytest.raises(ModelError, match=r"area must be > 0"):
        rail_from_spec({**spec, "area": -1.0})


def test_default_sleeper_geometry():
    """Five segments, half length 1.35 m, mean area 0.0405 m^2 (270 kg at 2450 kg/m^3), 0.145 m
    at the centre and 0.195 m at the rail seat (track-data.md)."""
    segs = DEFAULT_SLEEPER_SEGMENTS
    assert len(segs) == 5
    assert sum(s.length for s in segs) == pytest.approx(1.35)
    assert mean_area(segs) == pytest.approx(0.0405, rel=2e-3)
    assert 2 * 1.35 * 2450 * mean_area(segs) == pytest.approx(270, rel=0.01)
    assert segs[0].height == 0.145 and segs[2].height == 0.195
    s = SleeperSegment(0.4, 0.25, 0.2)
    assert (s.area, s.second_moment, s.section_modulus) == pytest.approx((0.05, 0.25 * 0.2**3 / 12, 0.25 * 0.2**2 / 6))


@pytest.mark.parametrize("target", [0.035, 0.046])
def test_a_sleeper_scales_heights_at_fixed_width(target):
    """Factor A: segment heights scale by c = target/mean at fixed width and length,
    so A and the mean area scale by c, W by c^2 and I by c^3."""
    segs = DEFAULT_SLEEPER_SEGMENTS
    c = target / mean_area(segs)
    scaled = scale_segments(segs, target)
    assert mean_area(scaled) == pytest.approx(target, rel=1e-14)
    for s0, s1 in zip(segs, scaled):
        assert s1.width == s0.width and s1.length == s0.length
        assert s1.area == pytest.approx(c * s0.area, rel=1e-14)
        assert s1.section_modulus == pytest.approx(c**2 * s0.section_modulus, rel=1e-14)
        assert s1.second_moment == pytest.approx(c**3 * s0.second_moment, rel=1e-14)
    with pytest.raises(ModelError, match="mean_area"):
        scale_segments(segs, 0.0)


def test_a_sleeper_acts_in_the_track_model():
    """The TrackModel's half-sleeper mass is density * mean_area * half length for each level."""
    for area in (0.035, 0.0405, 0.046):
        tr = TrackModel({"track": {"sleeper": {"mean_area": area}}})
        assert tr.sleeper_mass == pytest.approx(2450 * area * 1.35, rel=1e-12)
        c = area / mean_area(DEFAULT_SLEEPER_SEGMENTS)
        heights = [s.height for s in tr.segments]
        assert heights == pytest.approx([c * s.height for s in DEFAULT_SLEEPER_SEGMENTS], rel=1e-14)
