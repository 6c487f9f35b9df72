"""Sections catalogue: rails, interpolated centre-level rail, five-segment trapezoidal sleeper, A_sleeper scaling rules."""

from dataclasses import fields

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from railtrack.errors import ModelError
from railtrack.model.sections import (
    DEFAULT_SLEEPER_SEGMENTS,
    RECTANGULAR_SLEEPER_SEGMENTS,
    RailSection,
    SleeperSegment,
    interpolate_rails,
    mean_area,
    rail_from_spec,
    rail_names,
    rail_section,
    rectangle,
    scale_segments,
)
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

PRIMARY = [f.name for f in fields(RailSection) if f.name != "name"]


@pytest.mark.verifies(
    section="sections",
    claim="rail catalogue: mass, area, I, height of R65, R75; section moduli W_foot, W_head",
    reference="publication (GOST 8161-75, GOST 16210-77; [data-sources.md](data-sources.md))",
    tolerance="tabulated values 1e-6; derived W 0.5 % (1 % for R75's unverified W_head)",
)
def test_catalogue_names_and_values_match_track_data():
    """docs/data-sources.md table: mass, A, I, height and the derived W_foot, W_head (to the table's
    3 significant figures: 0.5 %; R75's W_head 432 cm^3 is quoted as unverified -> 1 %)."""
    assert rail_names() == ["R65", "R75", "UIC60"]
    r65, r75 = rail_section("R65"), rail_section("R75")
    assert (r65.mass_per_length, r65.area, r65.second_moment, r65.height) == pytest.approx(
        (64.72, 82.65e-4, 3540e-8, 0.180)
    )
    assert (r75.mass_per_length, r75.area, r75.second_moment, r75.height) == pytest.approx(
        (74.41, 95.04e-4, 4490e-8, 0.192)
    )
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


@pytest.mark.verifies(
    section="sections",
    claim="centre level of A_rail: every property the mean of R65 and R75, W = I / c of the interpolated values",
    reference="analytical",
    tolerance="1e-14",
)
def test_centre_level_rail_is_linear_interpolation_of_every_property():
    """The coded-0 A_rail level: each tabulated property is the mean of R65 and R75; the derived
    section modulus is I/c of the interpolated I and c (0.4 % above the mean of the two W's)."""
    r65, r75 = rail_section("R65"), rail_section("R75")
    mid = rail_from_spec({"between": ["R65", "R75"], "fraction": 0.5})
    for k in PRIMARY:
        assert getattr(mid, k) == pytest.approx(0.5 * (getattr(r65, k) + getattr(r75, k)), rel=1e-14), k
    assert mid.section_modulus_foot == pytest.approx(mid.second_moment / mid.neutral_axis_to_foot, rel=1e-14)
    assert (
        min(r65.section_modulus_foot, r75.section_modulus_foot)
        < mid.section_modulus_foot
        < max(r65.section_modulus_foot, r75.section_modulus_foot)
    )
    assert "R65" in mid.name and "R75" in mid.name
    # the ends of the interpolation are the catalogue rails; a general fraction is linear
    for k in PRIMARY:
        assert getattr(interpolate_rails(r65, r75, 0.0), k) == getattr(r65, k)
        assert getattr(interpolate_rails(r65, r75, 1.0), k) == pytest.approx(getattr(r75, k), rel=1e-15)
        assert getattr(interpolate_rails(r65, r75, 0.25), k) == pytest.approx(
            0.75 * getattr(r65, k) + 0.25 * getattr(r75, k), rel=1e-14
        )


@pytest.mark.verifies(
    section="sections",
    claim="the track uses the interpolated rail's EI and κGA",
    reference="analytical",
    tolerance="1e-14",
)
def test_track_model_uses_interpolated_rail():
    tr = TrackModel(parse_model({"track": {"rail": {"section": {"between": ["R65", "R75"], "fraction": 0.5}}}}))
    r65, r75 = rail_section("R65"), rail_section("R75")
    assert tr.rail_EI == pytest.approx(2.1e11 * 0.5 * (r65.second_moment + r75.second_moment), rel=1e-14)
    assert tr.rail_kGA == pytest.approx(0.4 * 8.1e10 * 0.5 * (r65.area + r75.area), rel=1e-14)


def test_explicit_rail_properties_and_missing_ones():
    spec = {
        "name": "test",
        "mass_per_length": 60.0,
        "area": 7.6e-3,
        "second_moment": 3.0e-5,
        "height": 0.17,
        "neutral_axis_to_foot": 0.08,
    }
    r = rail_from_spec(spec)
    assert r.second_moment == 3.0e-5 and r.name == "test"
    with pytest.raises(ModelError, match="missing second_moment"):
        rail_from_spec({k: v for k, v in spec.items() if k != "second_moment"})
    with pytest.raises(ModelError, match=r"area must be > 0"):
        rail_from_spec({**spec, "area": -1.0})


@pytest.mark.verifies(
    section="sections",
    claim="default Sh1 sleeper: half length 1.35 m, mean area 0.0405 m² (about 270 kg), wider base than top",
    reference="publication (GOST 10629 outline, [sleeper-and-pads.md](sleeper-and-pads.md))",
    tolerance="0.2 % (area), 1 % (mass)",
)
def test_default_sleeper_geometry():
    """Five Sh1 segments, half length 1.35 m, mean area 0.0405 m^2 (about 270 kg at 2450 kg/m^3),
    0.145 m high at the centre and 0.193 m at the rail seat, base 0.30 m under the rail seat and
    wider than the top everywhere, so the bottom section modulus exceeds the top one."""
    segs = DEFAULT_SLEEPER_SEGMENTS
    assert len(segs) == 5
    assert sum(s.length for s in segs) == pytest.approx(1.35)
    assert mean_area(segs) == pytest.approx(0.0405, rel=2e-3)
    assert 2 * 1.35 * 2450 * mean_area(segs) == pytest.approx(270, rel=0.01)
    assert segs[0].height == 0.145 and segs[2].height == 0.193 and segs[2].bottom_width == 0.30
    for g in segs:
        assert g.bottom_width > g.top_width
        assert g.section_modulus_bottom > g.section_modulus_top
    assert mean_area(RECTANGULAR_SLEEPER_SEGMENTS) == pytest.approx(0.0405, rel=2e-3)


@pytest.mark.verifies(
    section="sections",
    claim="trapezoid area, centroid, I and section moduli",
    reference="analytical (rectangle + triangles, parallel-axis theorem)",
    tolerance="1e-5 against the hand values; 1e-13 against the formula",
)
def test_trapezoid_section_against_hand_calculation():
    """b_top = 0.16 m, b_bottom = 0.28 m, h = 0.20 m, split by hand into a 0.16 x 0.20 rectangle
    and two side triangles (together 0.12 m wide) with the parallel-axis theorem:
    A = 0.044 m^2, centroid 0.090909 m above the bottom, I = 1.43030e-4 m^4,
    W_bottom = 1.57333e-3 m^3, W_top = 1.31111e-3 m^3."""
    bt, bb, h = 0.16, 0.28, 0.20
    g = SleeperSegment(0.3, bt, bb, h)
    a_r, y_r, i_r = bt * h, h / 2, bt * h**3 / 12
    a_t, y_t, i_t = 0.5 * (bb - bt) * h, h / 3, (bb - bt) * h**3 / 36
    area = a_r + a_t
    yb = (a_r * y_r + a_t * y_t) / area
    second = i_r + a_r * (y_r - yb) ** 2 + i_t + a_t * (y_t - yb) ** 2
    assert (area, yb, second) == pytest.approx((0.044, 0.0909091, 1.43030e-4), rel=1e-5)
    assert g.area == pytest.approx(area, rel=1e-14)
    assert g.centroid_to_bottom == pytest.approx(yb, rel=1e-14)
    assert g.centroid_to_top == pytest.approx(h - yb, rel=1e-14)
    assert g.second_moment == pytest.approx(second, rel=1e-13)
    assert g.section_modulus_bottom == pytest.approx(1.57333e-3, rel=1e-5)
    assert g.section_modulus_top == pytest.approx(1.31111e-3, rel=1e-5)
    # turned upside down, top and bottom swap
    flipped = SleeperSegment(0.3, bb, bt, h)
    assert flipped.section_modulus_top == pytest.approx(g.section_modulus_bottom, rel=1e-14)
    assert flipped.second_moment == pytest.approx(g.second_moment, rel=1e-14)


@pytest.mark.verifies(
    section="sections",
    claim="a trapezoid with equal widths is the rectangle",
    reference="analytical",
    tolerance="pytest.approx default (1e-6)",
)
def test_trapezoid_with_equal_widths_is_the_rectangle():
    b, h = 0.25, 0.2
    for g in (
        SleeperSegment(0.4, b, b, h),
        rectangle(0.4, b, h),
        SleeperSegment.from_spec({"length": 0.4, "width": b, "height": h}),
    ):
        assert (g.area, g.second_moment, g.centroid_to_bottom) == pytest.approx(
            (b * h, b * h**3 / 12, h / 2), rel=1e-14
        )
        assert (g.section_modulus_top, g.section_modulus_bottom) == pytest.approx(
            (b * h**2 / 6, b * h**2 / 6), rel=1e-14
        )
    g = SleeperSegment.from_spec({"length": 0.4, "top_width": 0.2, "bottom_width": 0.3, "height": h})
    assert (g.top_width, g.bottom_width) == (0.2, 0.3)


@pytest.mark.parametrize("target", [0.035, 0.046])
@pytest.mark.parametrize("rule, powers", [("height", (2, 3, 1.0)), ("width", (1, 1, 1)), ("both", (1.5, 2, 0.5))])
@pytest.mark.verifies(
    section="sections",
    claim="A_sleeper scaling rules height / width / both: mean area exact; W, I and widths scale as c², c³ / c / c^1.5, c²",
    reference="analytical",
    tolerance="1e-14",
)
def test_a_sleeper_scaling_rules(target, rule, powers):
    """Factor A, c = target/mean: every rule gives the mean area c * mean at fixed lengths;
    height: W ~ c^2, I ~ c^3, widths fixed; width: W, I ~ c, widths ~ c; both: W ~ c^1.5,
    I ~ c^2, widths ~ c^0.5 (both fibres alike, the centroid moves with the height)."""
    pw, pi, pb = powers
    pb = 0.0 if rule == "height" else pb
    segs = DEFAULT_SLEEPER_SEGMENTS
    c = target / mean_area(segs)
    scaled, width_ratio = scale_segments(segs, target, rule)
    assert mean_area(scaled) == pytest.approx(target, rel=1e-14)
    assert width_ratio == pytest.approx(c**pb, rel=1e-14)
    for s0, s1 in zip(segs, scaled):
        assert s1.length == s0.length
        assert s1.bottom_width == pytest.approx(c**pb * s0.bottom_width, rel=1e-14)
        assert s1.top_width == pytest.approx(c**pb * s0.top_width, rel=1e-14)
        assert s1.area == pytest.approx(c * s0.area, rel=1e-14)
        assert s1.section_modulus_top == pytest.approx(c**pw * s0.section_modulus_top, rel=1e-13)
        assert s1.section_modulus_bottom == pytest.approx(c**pw * s0.section_modulus_bottom, rel=1e-13)
        assert s1.second_moment == pytest.approx(c**pi * s0.second_moment, rel=1e-13)
    with pytest.raises(ModelError, match="mean_area"):
        scale_segments(segs, 0.0)
    with pytest.raises(ModelError, match="area_scaling"):
        scale_segments(segs, target, "length")


@pytest.mark.verifies(
    section="sections",
    claim="the track's half-sleeper mass is ρ × mean area × 1.35 m for each level and rule",
    reference="analytical",
    tolerance="1e-12",
)
def test_a_sleeper_acts_in_the_track_model():
    """The TrackModel's half-sleeper mass is density * mean_area * half length for each level and
    rule; the default rule scales the heights."""
    for area in (0.035, 0.0405, 0.046):
        for rule in ("height", "width", "both"):
            tr = TrackModel(parse_model({"track": {"sleeper": {"mean_area": area, "area_scaling": rule}}}))
            assert tr.sleeper_mass == pytest.approx(2450 * area * 1.35, rel=1e-12)
        tr = TrackModel(parse_model({"track": {"sleeper": {"mean_area": area}}}))
        c = area / mean_area(DEFAULT_SLEEPER_SEGMENTS)
        heights = [s.height for s in tr.segments]
        assert heights == pytest.approx([c * s.height for s in DEFAULT_SLEEPER_SEGMENTS], rel=1e-14)


@pytest.mark.parametrize("rule, ratio", [("height", 1.0), ("width", 2.0), ("both", 2.0**0.5)])
@pytest.mark.parametrize("follows", [True, False])
@pytest.mark.verifies(
    section="sections",
    claim="the ballast bed's stiffness and damping follow the bearing width (or stay put when told)",
    reference="analytical",
    tolerance="1e-12 (1e-9 assembled)",
)
def test_ballast_bed_follows_the_sleeper_width(short_model, rule, ratio, follows):
    """Doubling the mean area: the bed stiffness and damping per metre (integrated over the rigid
    half sleeper, and assembled in the beam sleeper's K and C) scale with the bearing width when
    track.ballast.follows_sleeper_width, and stay put otherwise."""
    area = 2 * mean_area(DEFAULT_SLEEPER_SEGMENTS)
    k_c, k_e, c_b = 2.5e7, 6.0e7, 6.25e4
    f = ratio if follows else 1.0
    extra = {
        "sleeper": {"mean_area": area, "area_scaling": rule, "model": "rigid"},
        "ballast": {"follows_sleeper_width": follows},
    }
    tr = TrackModel(parse_model(short_model(2, extra)))
    d = tr.seat_dofs[0]
    assert tr.K[d, d] - 2e8 == pytest.approx(f * (k_c * 0.35 + k_e * 1.0), rel=1e-12)
    assert tr.C[d, d] - 4e4 == pytest.approx(f * c_b * 1.35, rel=1e-12)
    # beam sleeper: a uniform unit deflection of sleeper 1 meets the bed forces only
    extra["sleeper"]["model"] = "beam"
    tr = TrackModel(parse_model(short_model(2, extra)))
    n_sn = len(tr.sleeper_y)
    w = tr.free_index[2 * (len(tr.rail_x)) + 2 * np.arange(n_sn)]
    one = np.zeros(tr.n_dof)
    one[w] = 1.0
    assert one @ (tr.K @ one) - 2e8 == pytest.approx(f * (k_c * 0.35 + k_e * 1.0), rel=1e-9)
    assert one @ (tr.C @ one) - 4e4 == pytest.approx(f * c_b * 1.35, rel=1e-9)


@pytest.mark.verifies(
    section="sections",
    claim="σA uses the bottom fibre, σB the top fibre: ratios W_rect/W_bottom and W_rect/W_top",
    reference="analytical",
    tolerance="1e-9",
)
def test_sigma_a_and_sigma_b_use_the_bottom_and_top_fibre(short_model):
    """A trapezoidal sleeper and the rectangle with the same A and I have the same K, M, C, so the
    same deflection; sigma_A must then differ by W_rect / W_bottom at the rail seat and sigma_B by
    W_rect / W_top at the centre (a load over every sleeper bends both sections)."""
    trap = list(DEFAULT_SLEEPER_SEGMENTS)
    rect = []
    for g in trap:
        h = (12 * g.second_moment / g.area) ** 0.5
        rect.append(rectangle(g.length, g.area / h, h))

    def spec(segs):
        return [
            {"length": g.length, "top_width": g.top_width, "bottom_width": g.bottom_width, "height": g.height}
            for g in segs
        ]

    models = [
        TrackModel(
            parse_model(
                short_model(
                    4,
                    {
                        "sleeper": {"segments": spec(s), "mean_area": mean_area(s)},
                        "ballast": {"follows_sleeper_width": False},
                    },
                )
            )
        )
        for s in (trap, rect)
    ]
    a, b = models
    assert abs(a.K - b.K).max() < 1e-9 * abs(a.K).max() and abs(a.M - b.M).max() < 1e-9 * abs(a.M).max()
    f = sum(a.load_vector(x, 1e5) for x in a.sleeper_positions)
    u = sla.spsolve(a.K.tocsc(), f)
    sa, sb = a.section_operators["sigma_rail_seat"](u), b.section_operators["sigma_rail_seat"](u)
    ca, cb = a.section_operators["sigma_sleeper_centre"](u), b.section_operators["sigma_sleeper_centre"](u)
    assert np.all(sb > 0) and np.all(abs(cb) > 1e-3 * sb)
    seat, centre = trap[2], trap[0]
    np.testing.assert_allclose(sa / sb, rect[2].section_modulus_bottom / seat.section_modulus_bottom, rtol=1e-9)
    np.testing.assert_allclose(ca / cb, rect[0].section_modulus_top / centre.section_modulus_top, rtol=1e-9)
    assert seat.section_modulus_bottom / rect[2].section_modulus_bottom > 1.05  # the wide base lowers sigma_A
    assert centre.section_modulus_top / rect[0].section_modulus_top < 0.95  # the narrow top raises sigma_B


@pytest.mark.parametrize(
    "bad, where",
    [
        (
            {"length": 0.27, "width": 0.23, "top_width": 0.2, "height": 0.18},
            "length, top_width, bottom_width, height (trapezoid) or length, width, height",
        ),
        ({"length": 0.27, "top_width": 0.2, "height": 0.18}, "track.sleeper.segments[4] must have exactly the keys"),
        (
            {"length": 0.27, "top_width": 0.2, "bottom_width": -0.3, "height": 0.18},
            "track.sleeper.segments[4].bottom_width must be > 0",
        ),
    ],
)
def test_bad_trapezoidal_segments_name_the_key(bad, where):
    good = {"length": 0.27, "top_width": 0.2, "bottom_width": 0.3, "height": 0.18}
    with pytest.raises(ModelError) as exc:
        TrackModel(parse_model({"track": {"sleeper": {"segments": [good] * 4 + [bad]}}}))
    assert where in str(exc.value)
    with pytest.raises(ModelError, match="track.sleeper.area_scaling must be one of height, width, both"):
        TrackModel(parse_model({"track": {"sleeper": {"area_scaling": "depth"}}}))


@pytest.mark.parametrize(
    "sleeper", [{"area_scaling": "width", "mean_area": 0.046}, {"area_scaling": "both", "mean_area": 0.035}]
)
@pytest.mark.verifies(
    section="sections",
    claim="the exact track follows the same scaling rule and bed",
    reference="second solver (FE against exact dynamic stiffness)",
    tolerance="2e-3 (7e-4 measured)",
)
def test_exact_track_follows_the_scaling_rule_and_the_bed(sleeper):
    """The exact dynamic-stiffness track builds its sleepers and beds from the same rule: its
    receptance at 100 and 400 Hz matches the FE model of the same scaled track (8 elements per
    bay, 4 per sleeper interval; measured 1e-5 and 7e-4, tolerance 2e-3), and the exact track with
    the bed held fixed at the reference width differs by more (measured 4-9 % at 100 Hz)."""
    from short_tracks import track_only

    from railtrack.dynamics.exact import fe_receptance
    from railtrack.track.exact import ExactTrack

    model = track_only({"track": {"n_bays": 4, "sleeper": sleeper}})
    ex = ExactTrack(model)
    w = 2 * np.pi * np.array([100.0, 400.0])
    x = 1.5 * ex.spacing
    He = ex.receptance(w, x)
    fe = fe_receptance(model, w, x, elements_per_bay=8, elements_per_segment=4)
    assert np.max(np.abs(fe - He) / np.abs(He)) < 2e-3
    fixed = ExactTrack(
        track_only({"track": {"n_bays": 4, "sleeper": sleeper, "ballast": {"follows_sleeper_width": False}}})
    )
    assert np.max(np.abs(fixed.receptance(w, x) - He) / np.abs(He)) > 0.03
