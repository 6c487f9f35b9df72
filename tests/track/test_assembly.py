"""The assembled M, C, K against a dense element-by-element sum of the same element matrices."""

import numpy as np
import pytest
from bad_inputs import SMALL

from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel, sleeper_element_properties, sleeper_stations
from railtrack.track.beam import element_matrices


def _dense_reference(tr):
    """Full-DOF dense M, C, K added block by block (rail elements, beam half sleepers, point pads), then the
    constrained DOFs dropped."""
    t = tr.params
    n, epb = tr.n_bays, t.rail.elements_per_bay
    n_rail = n * epb + 1
    y = sleeper_stations(t, tr.segments, t.sleeper.elements_per_segment)
    props = sleeper_element_properties(t, tr.segments, y)
    N = 2 * n_rail + n * 2 * len(y)
    mats = {key: np.zeros((N, N)) for key in "MCK"}

    def add(key, dofs, block):
        mats[key][np.ix_(dofs, dofs)] += block

    rhoI = tr.rail.density * tr.rail.second_moment if t.rail.theory == "timoshenko" else 0.0
    Kr, Mr, _, _ = element_matrices(tr.rail_element_length, tr.rail_EI, tr.rail_kGA, tr.rail.mass_per_length, rhoI)
    for e in range(n_rail - 1):
        add("K", list(range(2 * e, 2 * e + 4)), Kr)
        add("M", list(range(2 * e, 2 * e + 4)), Mr)
    for j in range(n):
        base = 2 * n_rail + j * 2 * len(y)
        factor = t.ballast.end_sleeper_stiffness_factor if j == n - 1 else 1.0
        for e, (L, EI, kGA, rA, rI, kf, cf, _) in enumerate(props):
            Kb, Ms, Kf, Cf = element_matrices(L, EI, kGA, rA, rI, kf * factor, cf)
            d = list(range(base + 2 * e, base + 2 * e + 4))
            add("K", d, Kb + Kf)
            add("M", d, Ms)
            add("C", d, Cf)
        spring = np.array([[1.0, -1.0], [-1.0, 1.0]])
        d = [2 * tr.rail_seat_nodes[j], base + 2 * tr.seat_node]
        add("K", d, t.pad.stiffness * spring)
        add("C", d, t.pad.damping * spring)
    free = tr.free_index >= 0
    return {key: A[np.ix_(free, free)] for key, A in mats.items()}


@pytest.mark.parametrize("theory", ["timoshenko", "euler-bernoulli"])
@pytest.mark.verifies(
    section="sections",
    claim="the assembled M, C, K equal a dense block-by-block sum of the element matrices (rail, beam half sleepers with the end sleeper's bed, point pads), Timoshenko and Euler-Bernoulli rail",
    reference="second solver (dense assembly)",
    tolerance="1e-14 of the largest entry",
)
def test_assembly_equals_dense_block_sum(theory):
    """The small model (12 bays, beam sleepers on point pads); a 1e-14 tolerance allows the order of the sums."""
    tr = TrackModel(parse_model(set_value(SMALL, "track.rail.theory", theory)))
    assert tr.params.pad.model == "point" and tr.sleeper_model == "beam"
    ref = _dense_reference(tr)
    for key in "MCK":
        A = getattr(tr, key).toarray()
        scale = np.abs(ref[key]).max()
        assert scale > 0
        np.testing.assert_allclose(A, ref[key], rtol=0, atol=1e-14 * scale, err_msg=key)
