"""Rail irregularities and wheel flats through the contact constraint."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from railtrack.dynamics.irregularity import rail_profile, random_profile, spectrum, wheel_flat
from railtrack.dynamics.run import simulate
from railtrack.errors import ModelError
from railtrack.io.modelfile import read_model
from railtrack.model.parameters import validate_model
from railtrack.model.typed import parse_model

SHORT = {
    "track": {"n_bays": 12, "rail": {"section": "R65", "elements_per_bay": 2}, "sleeper": {"elements_per_segment": 1}},
    "wheel": {"entry_bay": 2.0, "exit_bay": 10.0},
    "solver": {"method": "direct", "time_step": 5e-5, "start": "rest"},  # short track: no room for the load ramp
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def with_(base, **sections):
    m = {k: dict(v) for k, v in base.items()}
    for k, v in sections.items():
        m.setdefault(k, {}).update(v)
    return m


@pytest.mark.verifies(
    section="irregularity",
    claim="the variance of a random profile is the band integral of its spectrum; the seed reproduces it",
    reference="analytical",
    tolerance="5 %",
)
def test_random_profile_variance_is_the_band_integral_of_the_spectrum():
    x = np.linspace(0, 2000.0, 200001)
    z = random_profile("german_high", x, 0.5, 20.0, seed=3)
    band, _ = quad(lambda om: spectrum("german_high", om), 2 * np.pi / 20.0, 2 * np.pi / 0.5)
    # 2 km holds 100 of the longest waves: the sample variance is within a few % of the expectation
    assert np.var(z) == pytest.approx(band, rel=0.05)
    # same seed, same profile; other seed, another one
    assert np.array_equal(z[:100], random_profile("german_high", x[:100], 0.5, 20.0, seed=3))
    assert not np.allclose(z[:100], random_profile("german_high", x[:100], 0.5, 20.0, seed=4))


@pytest.mark.verifies(
    section="irregularity",
    claim="rounded wheel flat: full depth l²/16R, once per revolution",
    reference="analytical",
    tolerance="pytest.approx default (1e-6)",
)
def test_wheel_flat_depth_and_period():
    m = parse_model({"wheel": {"radius": 0.5, "flat_length": 0.08, "flat_start": 1.0}})
    circumference = 2 * np.pi * 0.5
    s = np.array([1.0 + 0.04, 1.0 + 0.04 + circumference, 1.0 + 0.2])
    e = wheel_flat(m, s)
    assert e[0] == pytest.approx(0.08**2 / (16 * 0.5))  # rounded flat: full depth l^2/16R mid-flat
    assert e[1] == pytest.approx(e[0])  # once per revolution
    assert e[2] == 0.0


@pytest.mark.verifies(
    section="irregularity",
    claim="at walking speed the wheel rides a long dip: x_a(with) − x_a(without) = dip, force unchanged",
    reference="analytical",
    tolerance="1 % of the dip depth; 1 % of F₀",
)
def test_quasi_static_wheel_follows_a_long_dip():
    """At walking speed the wheel rides the dip: x_a(with) - x_a(without) = dip, force unchanged."""
    slow = {"speed": 0.5}
    dip = {"kind": "sinusoidal", "amplitude": 1.0e-3, "wavelength": 2.0, "start": 2.0}
    solver = {"method": "modal", "n_modes": 40, "time_step": 2e-3}
    flat = simulate(with_(SHORT, wheel=slow, solver=solver))
    dipped = simulate(with_(SHORT, wheel=slow, solver=solver, irregularity=dip))
    r = rail_profile(dipped.model, dipped.wheel_position)
    # tolerance 1 % of the dip depth: the residual dynamic response at 0.5 m/s
    assert np.max(np.abs(dipped.wheel_displacement - flat.wheel_displacement - r)) < 1e-2 * 1.0e-3
    assert np.max(np.abs(dipped.contact_force - flat.contact_force)) < 1e-2 * 99e3


@pytest.mark.verifies(
    section="irregularity",
    claim="a profile file reproduces the generated dip",
    reference="second implementation",
    tolerance="0.1 % of F₀",
)
def test_profile_file_reproduces_the_generated_dip(tmp_path):
    dip = {"kind": "sinusoidal", "amplitude": 0.5e-3, "wavelength": 1.0, "start": 2.5}
    m = parse_model(with_(SHORT, irregularity=dip))
    x = np.linspace(0, 6.0, 6001)
    f = tmp_path / "profile.csv"
    np.savetxt(f, np.column_stack([x, rail_profile(m, x)]), delimiter=",", header="x_m,dip_m")
    a = simulate(with_(SHORT, irregularity=dip))
    b = simulate(with_(SHORT, irregularity={"kind": "profile", "file": str(f)}))
    # linear interpolation of a 1 mm-spaced profile: the force differs by far less than 0.1 %
    assert np.max(np.abs(a.contact_force - b.contact_force)) < 1e-3 * 99e3


@pytest.mark.verifies(
    section="irregularity",
    claim="a wheel flat loses and regains contact once per revolution, only at the flat",
    reference="analytical (flat position)",
    tolerance="within 0.1 m of the flat; recovered within 5 cm",
)
def test_wheel_flat_loses_and_recovers_contact_once_per_revolution():
    model = with_(SHORT, wheel={"flat_length": 0.06, "flat_start": 0.3, "contact": "hertz"}, solver={"time_step": 2e-5})
    res = simulate(model)
    circumference = 2 * np.pi * 0.525
    hits = 1.0 + 0.3 + circumference * np.arange(2)  # x where the flat reaches the rail (entry at x = 1 m)
    x, F = res.wheel_position, res.contact_force
    for h in hits:
        near = (x > h) & (x < h + 0.1)
        # each revolution the flat unloads the wheel and the impact follows: force well above F0 = 99 kN
        assert F[near].min() < 0.5 * 99e3 and F[near].max() > 1.5 * 99e3
    lost = res.info["contact_loss_intervals"]
    assert len(lost) >= 1
    for a, b in lost:
        assert any(h <= a <= h + 0.1 for h in hits)  # lost only at a flat
        assert b - a < 0.05  # and recovered within 5 cm of travel
        assert F[x > b + 0.01][0] > 0
    round_wheel = simulate(with_(SHORT, solver={"time_step": 2e-5}))
    assert round_wheel.info["contact_loss_intervals"] == []


@pytest.mark.parametrize(
    "model, message",
    [
        (
            {"track": {"rail": {"theory": "euler-bernoulli"}}, "wheel": {"contact": "rigid", "flat_length": 0.05}},
            "wheel.contact = hertz or linear",
        ),
        ({"irregularity": {"kind": "profile"}}, "irregularity.file"),
        (
            {"irregularity": {"kind": "random", "min_wavelength": 5.0, "max_wavelength": 1.0}},
            "irregularity.min_wavelength",
        ),
        ({"irregularity": {"kind": "bumpy"}}, "irregularity.kind must be one of"),
        ({"wheel": {"flat_length": -0.01}}, "wheel.flat_length must be >= 0"),
    ],
)
def test_bad_irregularity_input(model, message):
    with pytest.raises(ModelError, match=message.replace(".", r"\.")):
        validate_model(model)


def test_missing_profile_file_is_a_clear_error(tmp_path):
    m = with_(SHORT, irregularity={"kind": "profile", "file": str(tmp_path / "nope.csv")})
    with pytest.raises(ModelError, match="does not exist"):
        simulate(m)


def test_profile_file_is_read_relative_to_the_model_file_when_parsed(tmp_path, monkeypatch):
    """irregularity.file resolves against the model file's directory, and the samples live in the model."""
    (tmp_path / "sub").mkdir()
    np.savetxt(tmp_path / "sub" / "p.csv", [[0.0, 0.0], [100.0, 1.0e-3]], delimiter=",")
    (tmp_path / "sub" / "m.yaml").write_text("irregularity: {kind: profile, file: p.csv}\n")
    monkeypatch.chdir(tmp_path)  # not the model file's directory
    m = read_model(tmp_path / "sub" / "m.yaml")
    assert m.irregularity.samples.shape == (2, 2)
    (tmp_path / "sub" / "p.csv").unlink()  # nothing below the parse reads the file again
    np.testing.assert_allclose(rail_profile(m, [50.0, 150.0]), [5.0e-4, 0.0], rtol=1e-12)
