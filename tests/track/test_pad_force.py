"""The rail-pad force response (``pad_force``): statics against equilibrium, and its way into a run and the study.

References: under a static point load far from the rail ends, the pads carry the whole load (the
rail's only other support, the clamped end, is 15 m away: its share is 1e-9 of the load, 1.6e-6 on
a 36-bay track), so the pad forces of all sleepers add up to the load; each pad force equals the bed reaction of its
sleeper (a rigid sleeper: k_s w_seat), the force balance of the sleeper; point and distributed pads
of a vanishing width give the same forces.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.io.netcdf import write_run
from railtrack.model.typed import parse_model
from railtrack.study.design_study import read_responses
from railtrack.track.assembly import TrackModel, rigid_sleeper_properties

P = 100e3  # N


def _static_pad_forces(tr, x):
    u = sla.spsolve(tr.K.tocsc(), tr.load_vector(x, P))
    return tr.section_operators["pad_force"](u), u


@pytest.mark.parametrize("pad", [{"model": "point"}, {"model": "distributed", "width": 0.2}])
@pytest.mark.parametrize("sleeper", ["beam", "rigid"])
@pytest.mark.verifies(
    section="pad_force",
    claim="the pad forces of all sleepers carry a static point load far from the rail ends (point and distributed pads, beam and rigid sleepers)",
    reference="equilibrium",
    tolerance="1e-8 (clamp share 1e-9 on 60 bays)",
)
def test_pads_carry_the_static_load(short_model, pad, sleeper):
    """Sum of the pad forces = the load (to 1e-8), over a sleeper and at midspan; the pads next to the load carry
    the most (the linear pads further out are in slight tension where the rail lifts, as on a Winkler bed)."""
    tr = TrackModel(parse_model(short_model(60, {"pad": pad, "sleeper": {"model": sleeper}})))
    for x in (30 * tr.spacing, 30.5 * tr.spacing):
        f, _ = _static_pad_forces(tr, x)
        assert f.sum() == pytest.approx(P, rel=1e-8)
        assert 0.2 * P < f.max() < P and int(np.argmax(f)) + 1 in (30, 31)


@pytest.mark.verifies(
    section="pad_force",
    claim="a rigid sleeper's pad force is its bed reaction k_s w_seat",
    reference="equilibrium of the sleeper",
    tolerance="1e-9",
)
def test_rigid_sleeper_pad_force_is_its_bed_reaction(short_model):
    """Rigid sleepers: the pad force on sleeper j equals k_s w_seat_j (the sleeper's static balance)."""
    tr = TrackModel(parse_model(short_model(36, {"sleeper": {"model": "rigid"}})))
    f, u = _static_pad_forces(tr, 18 * tr.spacing)
    _, k_s, _ = rigid_sleeper_properties(tr.params, tr.segments)
    factor = np.ones(tr.n_bays)
    factor[-1] = tr.params.ballast.end_sleeper_stiffness_factor
    np.testing.assert_allclose(f, k_s * factor * u[tr.seat_dofs], rtol=1e-9, atol=1e-9 * P)


@pytest.mark.verifies(
    section="pad_force",
    claim="narrow distributed pads give the point pads' forces",
    reference="limit",
    tolerance="1e-4 of the load",
)
def test_narrow_distributed_pads_give_the_point_pad_forces(short_model):
    point = TrackModel(parse_model(short_model(36, {"pad": {"model": "point"}})))
    narrow = TrackModel(parse_model(short_model(36, {"pad": {"model": "distributed", "width": 1e-4}})))
    x = 18.25 * point.spacing
    np.testing.assert_allclose(_static_pad_forces(narrow, x)[0], _static_pad_forces(point, x)[0], rtol=0, atol=1e-4 * P)


@pytest.mark.verifies(
    section="pad_force",
    claim="the pad force reaches the run file and the study's responses table",
    reference="identity",
    tolerance="exact",
)
def test_pad_force_reaches_the_run_file_and_the_study_table(tmp_path):
    """A run carries the zone's pad-force histories, its maximum lands in the NetCDF file and in the
    study's responses table (read_responses), and the static reference is the largest static pad force."""
    model = {
        "track": {"n_bays": 12, "rail": {"elements_per_bay": 2}, "sleeper": {"elements_per_segment": 1}},
        "wheel": {"entry_bay": 2.0, "exit_bay": 9.0},
        "solver": {"n_modes": 40, "time_step": 1.0e-4, "start": "rest"},
        "evaluation": {"first_sleeper": 5, "last_sleeper": 8},
    }
    with pytest.warns(UserWarning):  # short track: not steady
        result = simulate(model)
    assert result.pad_force.shape == (len(result.time), 4)
    m = maxima(result)["pad_force"]
    F0 = result.model.wheel.static_load
    assert 0.2 * F0 < m["static"] < F0 and 0.2 * F0 < m["value"] < 2 * F0  # one pad carries a share of the load
    table = read_responses([write_run(result, tmp_path / "r01.nc")])
    assert table.loc["r01", "pad_force"] == m["value"]
    assert table.loc["r01", "pad_force_sleeper"] == m["section"]
