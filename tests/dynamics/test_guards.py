"""Numerical guards: the stability limit of the modal step (swept), NaN/inf, accuracy warnings, outputs."""

from __future__ import annotations

import copy
import errno
import os
import stat
import warnings
from pathlib import Path

import numpy as np
import pytest
from bad_inputs import SMALL

from railtrack import cli
from railtrack.dynamics import guards
from railtrack.dynamics.run import simulate
from railtrack.errors import ModelError
from railtrack.model.parameters import set_value


def _with(model, **kv):
    for k, v in kv.items():
        model = set_value(model, k.replace("__", "."), v)
    return model


CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"


@pytest.fixture(scope="module")
def stiff_centre():
    """The centre-point track (config/models/centre_point.yaml: 36 bays, 116 mode pairs) with a stiff linear
    contact, 1e10 N/m."""
    from railtrack.io.modelfile import load_model

    return _with(load_model(CENTRE), wheel__contact="linear", wheel__contact_stiffness=1.0e10)


@pytest.fixture(scope="module")
def stiff_limit(stiff_centre):
    """The derived stability limit of the stiff linear contact (unguarded, 1e-3 s gave sigma_A ~ 5e38 Pa)."""
    with pytest.raises(guards.NumericalGuardError) as exc:
        simulate(_with(stiff_centre, solver__time_step=1.0e-3))
    msg = str(exc.value)
    assert "solver.time_step = 0.001 s" in msg and "stability limit" in msg and "1e+10 N/m" in msg
    return float(msg.split("stability limit ")[1].split(" s")[0])


def _unguarded(monkeypatch, model):
    """The run without the stability refusal (to see what it prevents)."""
    monkeypatch.setattr(guards, "STABILITY_TOLERANCE", np.inf)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", guards.RailtrackAccuracyWarning)
        return simulate(model)


@pytest.mark.parametrize("factor", [0.9, 0.97, 1.03, 1.1, 1.3])
@pytest.mark.verifies(
    section="guards",
    claim="the derived step-stability limit is real: inside it runs stay at about 1.03 F₀, 1.03, 1.1 and 1.3 times it diverge unguarded, the guard refuses beyond it",
    reference="convergence (sweep of the step)",
    tolerance="spectral radius ≤ 1 + 1e-9; guard at most 3 % conservative",
)
def test_stability_limit_sweep(factor, stiff_centre, stiff_limit, monkeypatch):
    """Inside the derived limit (8.0e-4 s) the guard passes and the run stays at ~1.03 F0; beyond it the guard
    refuses. Unguarded, 1.03, 1.1 and 1.3 times the limit all diverge (contact force > 1e6 F0): the limit is
    real and the guard at most 3 % conservative."""
    assert 5e-4 < stiff_limit < 1e-3
    model = _with(stiff_centre, solver__time_step=factor * stiff_limit)
    F0 = 99.0e3
    if factor < 1:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", guards.RailtrackAccuracyWarning)
            res = simulate(model)
        assert res.info["guard_step_amplification"] <= 1.0 + guards.STABILITY_TOLERANCE
        assert np.abs(res.contact_force).max() < 1.1 * F0
        return
    with pytest.raises(guards.NumericalGuardError, match="stability limit"):
        simulate(model)
    if factor > 1:
        F = np.abs(_unguarded(monkeypatch, model).contact_force)
        assert not (F.max() < 1e6 * F0), F.max()  # diverged (or NaN)


@pytest.mark.parametrize(
    "changes, words", [({"solver__residual": False}, "unstable at 100 %"), ({"wheel__mass": 1.0}, "unstable at 100 %")]
)
@pytest.mark.verifies(
    section="guards",
    claim="an unstable coupled model (no residual, or a 1 kg wheel) is refused; unguarded it overshoots the direct solver",
    reference="second solver",
    tolerance="> 3 × the direct maximum",
)
def test_unstable_coupled_model_is_refused(changes, words, monkeypatch):
    """The truncated modal track without residual terms, or under a 1 kg wheel, makes the coupled model unstable
    (unguarded: contact force 4.7 F0 and 43 F0 where the direct solver gives 1.04 F0 and 1.00 F0)."""
    model = _with(SMALL, **changes)
    with pytest.raises(guards.NumericalGuardError, match=words):
        simulate(model)
    monkeypatch.setattr(guards, "MAX_UNSTABLE_FRACTION", (2.0, 2.0))
    F = _unguarded(monkeypatch, model).contact_force
    F_direct = simulate(_with(model, solver__method="direct")).contact_force
    assert F_direct.max() < 1.1 * 99.0e3
    assert F.max() > 3.0 * F_direct.max()


@pytest.mark.verifies(
    section="guards",
    claim="a non-finite value in any history is refused, naming the history and the first bad step; with residual terms the modal static flexibility is exact",
    reference="identity (K⁻¹)",
    tolerance="static error < 1e-6",
)
def test_nan_in_any_history_is_refused():
    res = simulate(SMALL)
    for name in ("contact_force", "sigma_rail_seat", "sigma_rail"):
        bad = copy.copy(res)
        arr = getattr(res, name).copy()
        arr[7] = np.nan if name != "sigma_rail" else np.inf
        if name in res.histories:  # a section history
            bad.histories = {**res.histories, name: arr}
        else:
            setattr(bad, name, arr)
        with pytest.raises(guards.NumericalGuardError, match=f"{name} is not finite .* from step 7"):
            guards.check_finite(bad)
    assert res.info["guard_static_error"] < 1e-6  # residual terms: the modal static flexibility is exact


@pytest.mark.verifies(
    section="guards",
    claim="the default run records finite guard figures; contact stiffness 1.5 C_H^(2/3) F₀^(1/3)",
    reference="analytical",
    tolerance="pytest.approx default (1e-6)",
)
def test_default_run_records_its_guard_figures():
    with warnings.catch_warnings():
        warnings.simplefilter("error", guards.RailtrackAccuracyWarning)  # the small model is inside every bound
        warnings.filterwarnings("ignore", "zone maxima not steady")  # but too short for a steady zone
        info = simulate(SMALL).info
    for key in (
        "guard_contact_stiffness",
        "guard_step_amplification",
        "guard_coupled_resonance",
        "guard_steps_per_contact_period",
        "guard_travel_per_rail_element",
        "guard_mode_band_ratio",
        "guard_static_error",
        "guard_static_deflection",
    ):
        assert np.isfinite(info[key]), key
    assert info["guard_contact_stiffness"] == pytest.approx(1.5 * 9e10 ** (2 / 3) * 99e3 ** (1 / 3))
    assert 5e-4 < info["guard_static_deflection"] < 2e-3  # about 1 mm under 99 kN


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"solver__n_modes": 4}, "kept modes reach.*raise solver.n_modes"),  # band vs wheel-on-track resonance, v/S
        # a band set by max_frequency: the advice is about max_frequency, not the unused n_modes
        ({"solver__max_frequency": 120.0}, "kept modes reach.*raise solver.max_frequency \\(now 120 Hz"),
        ({"solver__time_step": 1.5e-3}, "steps per period of the wheel-on-contact"),
        ({"solver__time_step": 1.5e-3, "solver__method": "direct"}, "rail elements per step"),
        (
            {
                "irregularity": {"kind": "sinusoidal", "amplitude": 1e-4, "wavelength": 0.05, "start": 3.0},
                "solver__time_step": 2.5e-4,
            },
            "irregularity wavelength",
        ),
    ],
)
@pytest.mark.verifies(
    section="guards",
    claim="accuracy warnings fire where the step, mode band or static check leave the stated accuracy",
    reference="guard thresholds",
    tolerance="as in [guards.md](guards.md)",
)
def test_accuracy_warnings(changes, words):
    with pytest.warns(guards.RailtrackAccuracyWarning, match=words):
        simulate(_with(SMALL, **changes))


# ------------------------------------------------------------------------------------------ outputs
@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_output_files_honour_the_umask(umask, tmp_path):
    from bad_inputs import small

    model = tmp_path / "m.yaml"
    model.write_text(small())
    old = os.umask(umask)
    try:
        assert cli.main(["simulate", str(model), "-o", str(tmp_path / "out.nc"), "-q"]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "out.nc").stat().st_mode) == 0o666 & ~umask


def test_disk_full_is_a_message(tmp_path, monkeypatch, capsys):
    from bad_inputs import small

    from railtrack.io import netcdf

    model = tmp_path / "m.yaml"
    model.write_text(small())

    def full(result, path):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(netcdf, "write_run", full)
    assert cli.main(["simulate", str(model), "-o", str(tmp_path / "out.nc"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "No space left on device" in err and "out.nc" in err and "Traceback" not in err


def test_unwritable_directory_is_refused_before_the_solve(tmp_path, monkeypatch):
    from railtrack.io.atomic import check_output_path

    def denied(*a, **k):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr("tempfile.mkstemp", denied)
    with pytest.raises(ModelError, match="cannot be written .*Permission denied"):
        check_output_path(tmp_path / "out.nc")
