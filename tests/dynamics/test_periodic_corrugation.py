"""A corrugation periodic in the sleeper spacing: the periodic steady state against the time domain.

The wheel leaves the rail in steady state here (a 1 mm (1 - cos) corrugation of wavelength L at
100 km/h, 55.6 Hz, near the wheel-on-track resonance; the centre-point track), so this checks the
harmonic balance's loss-of-contact branch on the railway track itself against railtrack's own modal
time domain on a long track (60 bays, 194 mode pairs with residual terms, the zone 30-37 after the
16-bay ramp; steady to evaluation.steady_tolerance).
"""

import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model

CORRUGATION = {
    "wheel.speed": 100 / 3.6,
    "irregularity.kind": "sinusoidal",
    "irregularity.wavelength": 0.5,  # = L: periodic in the sleeper spacing
    "irregularity.amplitude": 1.0e-3,
    "irregularity.start": 0.0,
    "irregularity.n_wavelengths": 60,  # the whole 60-bay track
}
LONG = {
    "track.n_bays": 60,
    "wheel.exit_bay": 45.0,
    "evaluation.first_sleeper": 30,
    "evaluation.last_sleeper": 37,
    "solver.n_modes": 194,  # the default's band (~590 Hz) on 60 bays
}


CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"


def centre(**values):
    m = yaml.safe_load(CENTRE.read_text())
    for k, v in {**CORRUGATION, **values}.items():
        m = set_value(m, k, v)
    return parse_model(m)


def loss(res):
    """Share of the zone's samples without contact, and the mean phase of the loss within the bay (0..1)."""
    S = res.model.track.sleeper_spacing
    z = res.model.evaluation
    zone = (res.wheel_position >= z.first_sleeper * S) & (res.wheel_position <= z.last_sleeper * S)
    off = zone & (res.contact_force <= 0.0)
    angle = 2 * np.pi * res.wheel_position[off] / S
    phase = np.angle(np.exp(1j * angle).mean()) / (2 * np.pi) % 1.0
    return off.sum() / zone.sum(), phase


@pytest.fixture(scope="module")
def runs():
    time_domain = simulate(centre(**LONG))
    periodic = simulate(centre(**{"solver.method": "periodic", "solver.periodic_samples": 256}))
    return time_domain, periodic


@pytest.mark.verifies(
    section="periodic",
    claim="a corrugation of wavelength L that lifts the wheel off the rail (1 mm at 100 km/h, centre point): the "
    "periodic steady state against the modal time domain on a 60-bay track: contact force, sigma_A and sigma_C "
    "maxima within 0.5 %, sigma_B within 1.5 %, the share of each period without contact within 0.005 and its phase "
    "within 1 % of the bay",
    reference="second solver (modal time domain, long track)",
    tolerance="0.5 % / 1.5 % / 0.005 / 0.01",
)
def test_steady_loss_of_contact_against_the_time_domain(runs):
    time_domain, periodic = runs
    assert time_domain.info["steady"]
    share_td, phase_td = loss(time_domain)
    share_p, phase_p = loss(periodic)
    assert share_p > 0.05  # the wheel does leave the rail: measured 7.4 % of the period (time domain 7.6 %)
    assert share_p == pytest.approx(share_td, abs=0.005)
    assert (phase_p - phase_td + 0.5) % 1.0 - 0.5 == pytest.approx(0.0, abs=0.01)
    mt, mp = maxima(time_domain), maxima(periodic)
    # measured, periodic relative to the time domain: force -0.17 %, sigma_C 0.0 %, sigma_A +0.13 %; sigma_B -0.6 %
    # (its slow band convergence, docs/periodic.md)
    for name, tol in (("contact_force", 5e-3), ("sigma_rail", 5e-3), ("sigma_rail_seat", 5e-3)):
        assert mp[name]["value"] == pytest.approx(mt[name]["value"], rel=tol), name
    assert mp["sigma_sleeper_centre"]["value"] == pytest.approx(mt["sigma_sleeper_centre"]["value"], rel=1.5e-2)
    assert periodic.info["contact_loss_steps"] > 0


MAXIMA = ("contact_force", "sigma_rail", "sigma_rail_seat", "sigma_sleeper_centre", "pad_force")


def endless(model):
    """The 512-phase ring the shorter ones are held to (its own round-off guard may fire: a reference only)."""
    from railtrack.dynamics.periodic import steady_state

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RailtrackAccuracyWarning)
        return steady_state(model, n_bays=512)


def ring_error(steady, reference):
    return max(abs(getattr(steady, n).max() / getattr(reference, n).max() - 1) for n in MAXIMA)


@pytest.mark.verifies(
    section="periodic",
    claim="the ring residue bounds the ring's error on the maxima: within half the residue of a 512-phase ring "
    "(measured at most 0.3 x), smooth track at 300 and 400 km/h and a corrugation at 100 km/h, 32 and 64 phases",
    reference="convergence (512 Bloch phases)",
    tolerance="0.5 x residue",
)
@pytest.mark.parametrize(
    "values",
    [
        {"wheel.speed": 300 / 3.6, "irregularity.kind": "none"},
        {"wheel.speed": 400 / 3.6, "irregularity.kind": "none"},
        {},  # the corrugation of test_steady_loss_of_contact_against_the_time_domain
    ],
)
def test_the_ring_residue_bounds_the_error_of_the_maxima(values):
    from railtrack.dynamics.periodic import steady_state

    model = centre(**{"solver.method": "periodic", **values})
    reference = endless(model)
    for n_bays in (32, 64):
        steady = steady_state(model, n_bays=n_bays)
        residue = steady.info["periodic_ring_residue"]
        assert 1e-5 < residue < 1e-2  # a ring short enough for the bound to be tested
        assert ring_error(steady, reference) <= 0.5 * residue, n_bays


@pytest.mark.verifies(
    section="periodic",
    claim="the ring of Bloch phases is doubled until the ring residue is within 3e-3 (a corrugation at 160 km/h "
    "sends waves far along the rail: 64 phases instead of 32); the maxima then agree with a 512-phase ring "
    "within half that residue",
    reference="convergence (512 Bloch phases)",
    tolerance="3e-3 residue / 0.5 x residue",
)
def test_the_bloch_ring_grows_until_the_waves_have_decayed():
    from railtrack.dynamics.periodic import MAX_RING_RESIDUE, steady_state

    model = centre(
        **{
            "solver.method": "periodic",
            "wheel.speed": 160 / 3.6,
            "irregularity.wavelength": 0.25,
            "irregularity.n_wavelengths": 240,
            "irregularity.amplitude": 7e-4,
        }
    )
    with pytest.warns(RailtrackAccuracyWarning, match="raise solver.periodic_bays"):
        fixed = steady_state(model, n_bays=32)  # as given: not adapted, so warned
    assert fixed.info["periodic_ring_residue"] > MAX_RING_RESIDUE  # measured 9.5e-3
    adapted = steady_state(model)
    assert adapted.info["periodic_bays"] == 64 and adapted.info["periodic_bays_requested"] == 32
    residue = adapted.info["periodic_ring_residue"]
    assert residue <= MAX_RING_RESIDUE  # measured 1.3e-3
    assert ring_error(adapted, endless(model)) <= 0.5 * residue  # measured 1.1e-4


@pytest.mark.verifies(
    section="periodic",
    claim="a corrugation the samples cannot resolve is refused naming solver.periodic_samples and the samples it "
    "needs (10 per wavelength): L/64 at 64 samples aliased onto the smooth track's answer and L/16 came out 1.4 % "
    "low, both silently (tester, 2026-12-20); odd or fewer than 16 samples are refused when the model is read",
    reference="identity",
    tolerance="error",
)
def test_a_corrugation_the_samples_cannot_resolve_is_refused():
    from railtrack.dynamics.periodic import steady_state
    from railtrack.errors import ModelError

    short = {"solver.method": "periodic", "irregularity.wavelength": 0.5 / 16, "irregularity.n_wavelengths": 1000}
    with pytest.raises(
        ModelError, match=r"solver\.periodic_samples = 64 is too few .* allowed: solver\.periodic_samples >= 160"
    ):
        steady_state(centre(**short, **{"irregularity.amplitude": 2e-5}))
    for n, why in ((63, "must be even"), (12, "12")):
        with pytest.raises(ModelError, match=rf"solver\.periodic_samples.*{why}"):
            centre(**{"solver.method": "periodic", "solver.periodic_samples": n})
