"""solver.method: periodic through simulate: the same result as every other run, and against the time domain."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.errors import ModelError
from railtrack.model.parameters import set_value

CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"
COMPARED = ("sigma_rail_seat", "sigma_rail", "contact_force", "wheel_displacement")


def centre_point(**values):
    m = yaml.safe_load(CENTRE.read_text())
    for key, value in values.items():
        m = set_value(m, key.replace("__", "."), value)
    return m


@pytest.fixture(scope="module")
def periodic_run():
    return simulate(centre_point(solver__method="periodic"))


@pytest.mark.verifies(
    section="periodic",
    claim="through `simulate`: an ordinary result and NetCDF file, the zone maxima are the steady state's",
    reference="identity",
    tolerance="exact",
)
def test_periodic_run_is_an_ordinary_result(periodic_run, tmp_path):
    from railtrack.io.netcdf import write_run

    res = periodic_run
    assert res.info["periodic_steady_state"] and "periodic steady state" in res.info["solver"]
    assert res.info["steady"]  # every sleeper of the zone carries the same maximum by construction
    mx = maxima(res)
    # the zone maxima are the maxima of the one passage history / one period
    assert mx["contact_force"]["value"] == pytest.approx(res.contact_force.max())
    assert mx["sigma_rail_seat"]["normalised"] > 1.0  # dynamic over static
    import xarray as xr

    path = write_run(res, tmp_path / "run.nc")
    with xr.open_dataset(path) as ds:
        for name in (
            "max_sigma_rail_seat",
            "max_sigma_sleeper_centre",
            "max_sigma_rail",
            "max_contact_force",
            "max_pad_force",
        ):
            assert name in ds
        assert ds["sigma_rail_seat"].dims == ds["pad_force"].dims == ("time", "sleeper")
        assert ds.attrs["info_periodic_steady_state"] in (1, True, "true", "True")


@pytest.mark.verifies(
    section="periodic",
    claim="against the modal time domain (36 bays, 116 modes) at the centre point: σA, σC, contact force, wheel "
    "displacement; σB; the pad force",
    reference="second solver",
    tolerance="0.3 % (+0.14, +0.017, −0.036, +0.006 % measured); σB 1 % (−0.23 %); pad force 0.5 % (+0.35 %)",
)
def test_periodic_against_the_time_domain_at_the_centre_point(periodic_run):
    """sigma_A, sigma_C, the contact force and the wheel displacement within 0.3 % of the modal run's
    steady zone maxima (measured: +0.14, +0.017, -0.036, +0.006 %); the pad force within 0.5 % (+0.35 %)."""
    td = maxima(simulate(centre_point()))
    per = maxima(periodic_run)
    for name in COMPARED:
        assert per[name]["value"] == pytest.approx(td[name]["value"], rel=3e-3), name
    # the pad force (measured +0.35 %): the time domain's modal truncation at the pad
    assert per["pad_force"]["value"] == pytest.approx(td["pad_force"]["value"], rel=5e-3)
    # sigma_B: the time domain's 116 modes and 2 elements per sleeper segment against the exact sleeper
    assert per["sigma_sleeper_centre"]["value"] == pytest.approx(td["sigma_sleeper_centre"]["value"], rel=1e-2)


@pytest.mark.verifies(
    section="periodic",
    claim="the same with an Euler rail and linear contact",
    reference="second solver",
    tolerance="0.3 %",
)
def test_periodic_against_the_time_domain_euler_rail_linear_contact():
    values = {"track__rail__theory": "euler-bernoulli", "wheel__contact": "linear", "wheel__contact_stiffness": 1.5e9}
    td = maxima(simulate(centre_point(**values)))
    per = maxima(simulate(centre_point(solver__method="periodic", **values)))
    for name in COMPARED:
        assert per[name]["value"] == pytest.approx(td[name]["value"], rel=3e-3), name


@pytest.mark.verifies(
    section="periodic",
    claim="a wheel flat and a random profile are refused through `simulate` naming the key, why (not periodic in "
    "the sleeper spacing) and the time-domain alternative",
    reference="identity",
    tolerance="error",
)
@pytest.mark.parametrize(
    "values, key",
    [
        (
            {"wheel.flat_length": 0.05},
            "wheel.flat_length",
        ),  # several wheels run: tests/dynamics/test_periodic_vehicle.py
        ({"irregularity.kind": "random"}, "irregularity.kind"),
    ],
)
def test_simulate_refuses_with_the_key(values, key):
    m = centre_point(solver__method="periodic")
    for k, v in values.items():
        m = set_value(m, k, v)
    with pytest.raises(ModelError, match=key.replace(".", r"\.")) as refused:
        simulate(m)
    assert "not periodic in" in str(refused.value) and "solver.method = modal" in str(refused.value)


@pytest.mark.verifies(
    section="periodic",
    claim="rigid contact: the wheel follows the rail",
    reference="identity",
    tolerance="1e-9 of the deflection",
)
def test_rigid_contact_follows_the_rail():
    res = simulate(centre_point(solver__method="periodic", wheel__contact="rigid"))
    assert np.allclose(res.wheel_displacement, res.rail_displacement, rtol=0, atol=1e-9 * res.rail_displacement.max())


def test_railtrack_check_runs_the_periodic_solver_and_refuses_through_the_registry(tmp_path, capsys):
    """`railtrack check` asks the registry: a periodic model is run whole (no time steps to cut) and says so;
    a wheel flat, which the periodic solver does not support, is refused naming the key (exit code 2)."""
    from railtrack.cli import main

    model = tmp_path / "periodic.yaml"
    model.write_text(yaml.safe_dump(centre_point(solver__method="periodic")))
    assert main(["check", str(model)]) == 0
    assert "# checked: periodic steady state (Floquet-Bloch" in capsys.readouterr().out
    flat = tmp_path / "flat.yaml"
    flat.write_text(yaml.safe_dump(centre_point(solver__method="periodic", wheel__flat_length=0.05)))
    assert main(["check", str(flat)]) == 2
    assert "wheel.flat_length" in capsys.readouterr().err


def test_periodic_run_process_imports_no_scipy(tmp_path):
    """A periodic ``railtrack simulate`` needs neither scipy nor xarray/pandas (half a second of process start
    each): the time-domain modules bind scipy lazily (railtrack.runtime.lazy) and the run file is written
    through netCDF4. A module that imports scipy at its top on this path fails this test."""
    import subprocess
    import sys

    model = tmp_path / "m.yaml"
    model.write_text("solver:\n  method: periodic\n")
    code = (
        "import sys\n"
        "from railtrack.cli import main\n"
        f"rc = main(['simulate', {str(model)!r}, '-o', {str(tmp_path / 'run.nc')!r}, '-q'])\n"
        "heavy = sorted(m for m in ('scipy', 'xarray', 'pandas', 'matplotlib') if m in sys.modules)\n"
        "print(rc, heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], input="{}", capture_output=True, text=True)
    assert out.stdout.split("\n")[0] == "0 []", out.stdout + out.stderr
