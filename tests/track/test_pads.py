"""Rail pads distributed over a width along the rail (track.pad.model: distributed).

References: a rail on distributed pads that tile the whole rail (width = spacing) lies on a
continuous Winkler bed k = k_pad / S, whose static point-load solution is known in closed form
(Hetényi for Euler-Bernoulli, the exact Timoshenko-Winkler solution of test_track_statics); as
the width goes to 0 the distributed pad must become the point pad, statically and dynamically.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as sla
from test_track_statics import P, hetenyi, timoshenko_winkler

from railtrack.errors import ModelError
from railtrack.model.parameters import validate_model
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel, distributed_pad_blocks
from railtrack.track.exact import ExactTrack

K_PAD, S = 2.0e8, 0.5


def _static(tr, x):
    u = sla.spsolve(tr.K.tocsc(), tr.load_vector(x, P))
    dofs, N = tr.interpolation(x)
    return u, float(np.asarray(N) @ u[np.asarray(dofs)])


def _receptance(tr, x, f):
    w = 2 * np.pi * f
    u = sla.spsolve((tr.K - w**2 * tr.M + 1j * w * tr.C).tocsc(), tr.load_vector(x, 1.0).astype(complex))
    dofs, N = tr.interpolation(x)
    return complex(np.asarray(N) @ u[np.asarray(dofs)])


@pytest.mark.verifies(
    section="sections",
    claim="the blocks of a distributed pad add up to k_pad and tend to the point spring",
    reference="identity; convergence",
    tolerance="1e-13; 1e-5 at width 1e-6 m",
)
def test_pad_blocks_carry_the_whole_pad_and_tend_to_the_point_spring():
    """The blocks of one pad add up to k_pad on the seat (any width, also when clipped at the rail
    end), their rail-seat coupling to -N(x) averaged over the width, and a vanishing width puts
    the whole spring on the rail node (measured 2e-6 at width 1e-6 m)."""
    x = np.linspace(0.0, 2.0, 17)  # 0.125 m elements
    for centre, width in ((1.0, 0.3), (1.03, 0.11), (2.0, 0.2), (1.0, 1e-6)):
        blocks = distributed_pad_blocks(x, centre, width, phi=0.3)
        assert sum(b[4, 4] for _, _, b in blocks) == pytest.approx(1.0, rel=1e-13)
        for _, _, b in blocks:
            np.testing.assert_allclose(b, b.T, atol=1e-15)
            assert np.linalg.eigvalsh(b).min() > -1e-12  # positive semi-definite energy
    (e0, d0, b0), (e1, d1, b1) = distributed_pad_blocks(x, 1.0, 1e-6, phi=0.3)
    assert (e0, e1) == (7, 8)
    assert b0[2, 2] + b1[0, 0] == pytest.approx(1.0, rel=1e-5)
    assert b0[2, 4] + b1[0, 4] == pytest.approx(-1.0, rel=1e-5)


@pytest.mark.parametrize("theory, tol", [("euler-bernoulli", 1e-4), ("timoshenko", 2e-3)])
@pytest.mark.verifies(
    section="sections",
    claim="pads tiling the rail are a continuous Winkler bed (βS = 0.96)",
    reference="analytical (Zimmermann; Timoshenko–Winkler)",
    tolerance="1e-4 Euler, 2e-3 Timoshenko (1.2e-5 and 1.35e-3 measured)",
)
def test_pads_tiling_the_rail_are_a_continuous_winkler_bed(short_model, theory, tol):
    """R65 on 60 bays of 0.5 m, pads 0.5 m wide on rigid sleepers held by nearly rigid ballast:
    a continuous bed k = k_pad / S (beta S = 0.96, far from close supports). Deflection under the
    load over a sleeper and at midspan, and the midspan moment from sigma_C (the pad forces on
    the rail elements included), against the closed forms. FE error with 4 elements per bay:
    measured 1.2e-5 (Euler) and 1.35e-3 (Timoshenko, 3.3e-4 with 8 elements per bay). Point pads
    on the same track miss the continuous solution at midspan by 1.6 % (Euler) or more."""

    def track(pad):
        return TrackModel(
            parse_model(
                short_model(
                    60,
                    {
                        "rail": {"section": "R65", "theory": theory},
                        "pad": {"stiffness": K_PAD, **pad},
                        "sleeper": {"model": "rigid", "rigid_mass": 1e-3},
                        "ballast": {"rigid_stiffness": 1.0e14},
                    },
                )
            )
        )

    tr = track({"model": "distributed", "width": S})
    k = K_PAD / S
    w_ref, m_ref = (
        hetenyi(tr.rail_EI, k) if theory == "euler-bernoulli" else timoshenko_winkler(tr.rail_EI, tr.rail_kGA, k)
    )
    for x in (15.0, 15.25):
        u, w0 = _static(tr, x)
        assert w0 == pytest.approx(w_ref, rel=tol)
    m_mid = tr.rail_sigma(u, 15.25)[30] * tr.rail.section_modulus_foot
    assert m_mid == pytest.approx(m_ref, rel=tol)
    point = track({"model": "point"})
    u, w0 = _static(point, 15.25)
    assert abs(w0 / w_ref - 1) > 0.01


WIDTHS = (0.01, 0.005)


@pytest.fixture(scope="module")
def vanishing_pads():
    """8-bay default track (Timoshenko rail, beam sleepers): point pads and pads 1 cm and 5 mm wide."""

    def track(pad):
        return TrackModel(
            parse_model(
                {
                    "track": {"n_bays": 8, "pad": pad},
                    "wheel": {"entry_bay": 0, "exit_bay": 8},
                    "evaluation": {"first_sleeper": 1, "last_sleeper": 8},
                }
            )
        )

    return track({"model": "point"}), [track({"model": "distributed", "width": w}) for w in WIDTHS]


def _first_order(d, w):
    """|d| shrinks like the width (the Timoshenko rail's slope kink over a pad makes the limit
    first order): halving the width halves the difference (to 0.15), and the difference per
    metre of width stays below a bound."""
    d = np.abs(np.asarray(d))
    assert d[1] / d[0] == pytest.approx(0.5, abs=0.15)
    return d / np.asarray(w)


@pytest.mark.verifies(
    section="sections",
    claim="distributed pads tend to point pads statically (w, σC, σA)",
    reference="convergence in the pad width",
    tolerance="0.1 % per cm of width (0.02–0.03 % measured)",
)
def test_distributed_pads_tend_to_point_pads_statically(vanishing_pads):
    """Static rail deflection under the load at midspan and over a sleeper, sigma_C of the loaded
    bay and sigma_A of the nearest sleeper: the relative difference to point pads goes to 0 like
    the width (measured per cm of width: 0.03 % in w, 0.02 % in sigma_C, 0.03 % in sigma_A;
    bound 0.1 % per cm for each)."""
    point, pads = vanishing_pads
    x_mid, x_seat = 1.75, 2.0
    for x, j_rail, j_seat in ((x_mid, 3, 3), (x_seat, None, 3)):
        up, wp = _static(point, x)
        res = [_static(tr, x) for tr in pads]
        per_m = _first_order([w / wp - 1 for _, w in res], WIDTHS)
        assert per_m.max() < 0.1  # relative difference per metre of width = % per cm
        sa = _first_order(
            [
                tr.section_operators["sigma_rail_seat"](u)[j_seat]
                / point.section_operators["sigma_rail_seat"](up)[j_seat]
                - 1
                for tr, (u, _) in zip(pads, res)
            ],
            WIDTHS,
        )
        assert sa.max() < 0.1
        if j_rail is not None:
            sc = _first_order(
                [tr.rail_sigma(u, x)[j_rail] / point.rail_sigma(up, x)[j_rail] - 1 for tr, (u, _) in zip(pads, res)],
                WIDTHS,
            )
            assert sc.max() < 0.1


@pytest.mark.parametrize("f", [200.0, 1000.0])
@pytest.mark.verifies(
    section="sections",
    claim="distributed pads tend to point pads dynamically (receptance at 200 Hz and 1000 Hz)",
    reference="convergence in the pad width",
    tolerance="1 % per cm (0.13 % and 0.48 % measured)",
)
def test_distributed_pads_tend_to_point_pads_dynamically(vanishing_pads, f):
    """Rail point receptance at midspan at 200 Hz and near the pinned-pinned frequency (1000 Hz):
    the relative difference goes to 0 like the width (measured 0.13 % and 0.48 % per cm; bound 1 %)."""
    point, pads = vanishing_pads
    hp = _receptance(point, 1.75, f)
    per_m = _first_order([abs(_receptance(tr, 1.75, f) / hp - 1) for tr in pads], WIDTHS)
    assert per_m.max() < 1.0


def test_distributed_pad_keys_are_checked(short_model):
    with pytest.raises(ModelError, match=r"track.pad.width = 0.6 m must not exceed track.sleeper_spacing"):
        validate_model(short_model(4, {"pad": {"model": "distributed", "width": 0.6}}))
    with pytest.raises(ModelError, match="track.pad.model must be one of point, distributed"):
        validate_model(short_model(4, {"pad": {"model": "smeared"}}))
    with pytest.raises(ModelError, match="track.pad.width must be > 0"):
        validate_model(short_model(4, {"pad": {"model": "distributed", "width": 0.0}}))
    with pytest.raises(ModelError, match="exact dynamic-stiffness track supports track.pad.model = point only"):
        ExactTrack(parse_model(short_model(4, {"pad": {"model": "distributed"}})))
