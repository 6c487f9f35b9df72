"""Several wheels in one run (railtrack.dynamics.vehicle): against single wheels, statics and the direct solver."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from railtrack.dynamics.contact import HertzContact
from railtrack.dynamics.path import PathFlexibility, WheelPath
from railtrack.dynamics.run import simulate, static_references
from railtrack.dynamics.stresses import zone_operators
from railtrack.dynamics.vehicle import RunningGear, VehiclePath
from railtrack.errors import ModelError
from railtrack.model.parameters import validate_model
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

BOGIE = [{"offset": 0.0}, {"offset": 2.1}, {"offset": 4.2}]  # M62: three axles 2.1 m apart


def _model(wheels=None, **solver):
    m = {
        "track": {"n_bays": 30},
        "wheel": {"entry_bay": 9.0, "exit_bay": 29.0},
        "solver": {"ramp_length": 6, "n_modes": 80, "time_step": 1e-4, **solver},
        "evaluation": {"first_sleeper": 17, "last_sleeper": 20},
    }
    if wheels is not None:
        m["vehicle"] = {"wheels": wheels}
    return m


def _run(model):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # coarse test settings: accuracy warnings are expected
        return simulate(model)


@pytest.fixture(scope="module")
def bogie_runs():
    return {method: _run(_model(BOGIE, method=method)) for method in ("modal", "direct")}


@pytest.mark.verifies(
    section="vehicle",
    claim="three-axle bogie: modal against direct for every wheel's force maximum and the zone's stresses",
    reference="second solver",
    tolerance="0.5 %",
)
def test_modal_matches_direct_for_a_three_axle_bogie(bogie_runs):
    """100 km/h, Hertz contact: every wheel's contact-force maximum and the zone's sigma maxima within 0.5 %."""
    modal, direct = bogie_runs["modal"], bogie_runs["direct"]
    fm, fd = modal.vehicle["contact_force"].max(axis=0), direct.vehicle["contact_force"].max(axis=0)
    assert fm.shape == (3,)
    np.testing.assert_allclose(fm, fd, rtol=5e-3)
    for name in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"):
        a, b = getattr(modal, name).max(), getattr(direct, name).max()
        assert abs(a / b - 1.0) < 5e-3, name
    # the wheels load the zone together: its rail-seat stress exceeds one wheel's static share
    assert modal.sigma_rail_seat.max() > 1.05 * modal.static["sigma_rail_seat"].max() / 3


@pytest.mark.verifies(
    section="vehicle",
    claim="a one-wheel vehicle is the single-wheel run",
    reference="second implementation",
    tolerance="1e-9",
)
def test_one_wheel_vehicle_is_the_single_wheel():
    """vehicle.wheels with one wheel at offset 0 runs the coupled code path and gives the wheel section's run."""
    m = _model(n_modes=40)
    single, vehicle = _run(m), _run({**m, "vehicle": {"wheels": [{"offset": 0.0}]}})
    np.testing.assert_allclose(vehicle.contact_force, single.contact_force, rtol=1e-9, atol=1e-6)
    for name in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"):
        np.testing.assert_allclose(getattr(vehicle, name), getattr(single, name), rtol=1e-9, atol=1e-3)


@pytest.mark.verifies(
    section="vehicle",
    claim="walking speed: maxima and rail deflections are the superposed static influence lines",
    reference="analytical (superposition)",
    tolerance="0.5 %",
)
def test_walking_speed_maxima_are_the_superposed_static_influence_lines():
    """v = 1 m/s: zone maxima and the wheels' rail deflections = superposition of single-wheel static lines (0.5 %)."""
    m = _model(BOGIE, time_step=1e-3, n_modes=40)
    m["wheel"]["speed"] = 1.0
    res = _run(m)
    # independent reference: single-wheel static influence lines (run.static_references), shifted and summed
    full = parse_model(m)
    track = TrackModel(parse_model(full))
    ops, sections = zone_operators(track, full)
    total = {}
    for wh in BOGIE:
        mw = full.to_dict()
        mw["vehicle"]["wheels"] = None
        mw["wheel"]["entry_bay"] -= wh["offset"] / 0.5
        mw["wheel"]["exit_bay"] -= wh["offset"] / 0.5
        path = WheelPath(track, parse_model(mw))
        ref = static_references(track, path, HertzContact(9e10), 99e3, PathFlexibility(track, path, ops, sections))
        for name in ("sigma_rail_seat", "sigma_sleeper_centre"):
            total[name] = total.get(name, 0.0) + ref[name]
    for name, line in total.items():
        assert abs(getattr(res, name).max() / line.max() - 1.0) < 5e-3, name
    assert res.vehicle["contact_force"].shape[1] == 3
    np.testing.assert_allclose(res.vehicle["contact_force"][-1], 99e3, rtol=5e-3)


@pytest.mark.verifies(
    section="vehicle",
    claim="wheels 10 m apart act as independent single wheels, stresses superposed",
    reference="second implementation",
    tolerance="2e-3 of F; 5e-3 of the stress scale",
)
def test_wheels_far_apart_are_independent_single_wheels():
    """Two wheels 10 m apart (far beyond the track's decay length): each as if alone, stresses superposed."""
    base = {
        "track": {"n_bays": 50},
        # 150 pairs: with 60 the kept modes alone couple the wheels by 0.2 % of F0 (truncation, not physics)
        "solver": {"ramp_length": 2, "n_modes": 150, "time_step": 1e-4},
        "evaluation": {"first_sleeper": 24, "last_sleeper": 28},
    }
    lead = {**base, "wheel": {"entry_bay": 21.0, "exit_bay": 49.0}}
    rear = {**base, "wheel": {"entry_bay": 1.0, "exit_bay": 29.0, "static_load": 80e3}}
    pair = {**lead, "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 10.0, "static_load": 80e3}]}}
    both, one, two = _run(pair), _run(lead), _run(rear)
    F = both.vehicle["contact_force"]
    np.testing.assert_allclose(F[:, 0], one.contact_force, atol=2e-3 * 99e3)
    np.testing.assert_allclose(F[:, 1], two.contact_force, atol=2e-3 * 80e3)
    for name in ("sigma_rail_seat", "sigma_sleeper_centre"):
        summed = getattr(one, name) + getattr(two, name)
        scale = np.abs(summed).max()
        np.testing.assert_allclose(getattr(both, name), summed, atol=5e-3 * scale)


def test_a_vehicle_that_does_not_fit_the_track_is_refused():
    m = _model([{"offset": 0.0}, {"offset": 6.0}])
    with pytest.raises(ModelError, match="does not fit the track.*wheel.entry_bay >= 12"):
        validate_model(m)
    with pytest.raises(ModelError, match="closer than one sleeper spacing"):
        validate_model(_model([{"offset": 0.0}, {"offset": 0.3}]))
    with pytest.raises(ModelError, match=r"vehicle.wheels\[1\].static_load must be > 0"):
        validate_model(_model([{"offset": 0.0}, {"offset": 2.1, "static_load": -1.0}]))
    with pytest.raises(ModelError, match=r"vehicle.wheels\[0\] must be a mapping with offset"):
        validate_model(_model([{"ofset": 0.0}]))


@pytest.mark.verifies(
    section="vehicle",
    claim="bogie bounce and pitch frequencies, damping ratios and the body's static share",
    reference="analytical",
    tolerance="1e-12",
)
def test_bogie_frequencies_match_the_hand_calculation():
    """Frame on n primary springs, axles held: f_bounce = sqrt(n k / m) / 2 pi, f_pitch = sqrt(k sum a^2 / J) / 2 pi,
    zeta_bounce = n c / (2 sqrt(n k m)); the body's static share = sum F_0 - g (sum M_a + m_frame)."""

    bogie = {"enabled": True, "frame_mass": 3000.0, "frame_pitch_inertia": 9000.0}
    bogie.update(primary_stiffness=1.5e6, primary_damping=15e3)
    m = parse_model({**_model(BOGIE), "vehicle": {"wheels": BOGIE, "bogie": bogie}})
    gear = RunningGear(m, VehiclePath(TrackModel(parse_model(m)), m), 1e-4)
    k, c, n = 1.5e6, 15e3, 3
    assert gear.info["bogie_bounce_frequency"] == pytest.approx(np.sqrt(n * k / 3000.0) / (2 * np.pi), rel=1e-12)
    assert gear.info["bogie_pitch_frequency"] == pytest.approx(
        np.sqrt(k * 2 * 2.1**2 / 9000.0) / (2 * np.pi), rel=1e-12
    )
    assert gear.info["bogie_bounce_damping_ratio"] == pytest.approx(n * c / (2 * np.sqrt(n * k * 3000.0)), rel=1e-12)
    assert gear.info["bogie_pitch_damping_ratio"] == pytest.approx(
        c * 2 * 2.1**2 / (2 * np.sqrt(k * 2 * 2.1**2 * 9000.0)), rel=1e-12
    )
    assert gear.info["bogie_body_share"] == pytest.approx(3 * 99e3 - 9.81 * (3 * 1925.0 + 3000.0))


@pytest.mark.verifies(
    section="vehicle",
    claim="bogie on primary suspension: modal against direct; frame loads the axles near statically",
    reference="second solver",
    tolerance="0.5 %; 1 % of F₀",
)
def test_bogie_modal_matches_direct_and_the_frame_loads_the_axles(bogie_runs):
    """With the primary suspension: modal vs direct within 0.5 % on every wheel; the frame stays near its
    static state, so the contact forces stay within 1 % of the wheels without it."""
    m = _model(BOGIE)
    m["vehicle"] = {"wheels": BOGIE, "bogie": {"enabled": True}}
    modal, direct = _run(m), _run({**m, "solver": {**m["solver"], "method": "direct"}})
    np.testing.assert_allclose(
        modal.vehicle["contact_force"].max(axis=0), direct.vehicle["contact_force"].max(axis=0), rtol=5e-3
    )
    assert 5.0 < modal.info["bogie_bounce_frequency"] < 7.0
    free = bogie_runs["modal"].vehicle["contact_force"]
    np.testing.assert_allclose(modal.vehicle["contact_force"], free, atol=1e-2 * 99e3)
    with pytest.raises(ModelError, match="at least two wheels"):
        validate_model(
            {**_model([{"offset": 0.0}]), "vehicle": {"wheels": [{"offset": 0.0}], "bogie": {"enabled": True}}}
        )


@pytest.mark.verifies(
    section="guards",
    claim="the modal step guard checks every wheel of a vehicle",
    reference="guard thresholds",
    tolerance="refusal",
)
def test_the_modal_step_guard_checks_every_wheel():
    from railtrack.dynamics.guards import NumericalGuardError

    m = _model([{"offset": 0.0}, {"offset": 2.1}], time_step=1e-3)
    with pytest.raises(NumericalGuardError, match="beyond the stability limit"):
        _run(m)
