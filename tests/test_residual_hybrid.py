"""The paper's hybrid (solver.residual_interaction = false): the interaction from the kept modes only, the
residual terms in the stresses only (the seed's sections 6 and 7)."""

import warnings

import numpy as np
import pytest

from railtrack.dynamics.methods import solver_for
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.errors import ModelError
from railtrack.model.parameters import validate_model
from railtrack.model.typed import parse_model

# the smoke study's short track with a narrow mode band: the truncated modes carry a visible static share
MODEL = {
    "track": {
        "n_bays": 12,
        "rail": {"theory": "timoshenko", "elements_per_bay": 2},
        "sleeper": {"model": "beam", "elements_per_segment": 1},
    },
    "wheel": {"entry_bay": 2.0, "exit_bay": 9.0},
    "solver": {"method": "modal", "n_modes": 25, "time_step": 1.0e-4, "start": "rest"},
    "evaluation": {"first_sleeper": 5, "last_sleeper": 8, "output_time_step": 5.0e-4},
}


def _run(residual, interaction):
    m = {**MODEL, "solver": {**MODEL["solver"], "residual": residual, "residual_interaction": interaction}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the truncation warnings are the point of the hybrid
        return simulate(m)


@pytest.fixture(scope="module")
def runs():
    return {k: _run(*k) for k in ((True, True), (True, False), (False, True))}


def test_the_hybrid_wheel_sits_above_its_static_position_and_oscillates_below_one(runs):
    ratio = {}
    for k, res in runs.items():
        x_stat = float(np.max(res.static["wheel_displacement"]))
        x_a = np.asarray(res.wheel_displacement)
        ratio[k] = x_a[len(x_a) // 4 :] / x_stat  # after the start
    full, hybrid, none = ratio[(True, True)], ratio[(True, False)], ratio[(False, True)]
    assert np.mean(full) == pytest.approx(1.0, abs=0.02)
    # the seed, section 6: x_a/x_stat oscillates about a level below 1 (the truncated modes' static part is
    # left out of the interaction); the same as without residual terms at all, since the contact is the same
    assert np.mean(hybrid) < 0.97 and np.max(hybrid) < 1.0
    assert np.std(hybrid) > 0
    np.testing.assert_allclose(hybrid, none, rtol=1e-9)


def test_the_hybrid_stresses_carry_the_residual_terms(runs):
    full, hybrid, none = (
        {n: v["value"] for n, v in maxima(runs[k]).items()} for k in ((True, True), (True, False), (False, True))
    )
    for s in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"):
        # with the residual terms in the stresses the hybrid is near the full method (the contact force differs
        # a little), and far nearer than the kept modes' stresses alone
        assert abs(hybrid[s] / full[s] - 1) < 0.1, s
        assert abs(hybrid[s] / full[s] - 1) < abs(none[s] / full[s] - 1), s


def test_the_hybrid_is_refused_where_it_is_not_defined():
    rigid = {**MODEL, "wheel": {**MODEL["wheel"], "contact": "rigid"}}
    for theory in ("timoshenko", "euler-bernoulli"):
        track = {**MODEL["track"], "rail": {**MODEL["track"]["rail"], "theory": theory}}
        with pytest.raises(ModelError, match="use wheel.contact = hertz for the hybrid"):
            validate_model({**rigid, "track": track, "solver": {**MODEL["solver"], "residual_interaction": False}})
    # the solver registry states which solvers honour it: the single-wheel modal solver only
    hybrid = {**MODEL["solver"], "residual_interaction": False}
    two = {
        **MODEL,
        "track": {**MODEL["track"], "n_bays": 24},  # room for both wheels over the zone
        "wheel": {"entry_bay": 5.0, "exit_bay": 19.0},
        "evaluation": {**MODEL["evaluation"], "first_sleeper": 9, "last_sleeper": 12},
        "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 2.4}]},
        "solver": hybrid,
    }
    direct = {**MODEL, "solver": {**hybrid, "method": "direct"}}
    for data, which in ((two, "'modal' with several wheels"), (direct, "'direct' with one wheel")):
        with pytest.raises(ModelError, match=f"not supported by solver.method = {which}"):
            solver_for(parse_model(data))
    assert solver_for(parse_model({**MODEL, "solver": hybrid})).hybrid_interaction
