"""Distributed pads in the periodic steady state (solver.method: periodic, track.pad.model: distributed).

- the exact pad member (5 x 5 on the rail's end DOFs and the seat, split at a pad edge) against a fine FE
  discretisation of the same member condensed onto its ends;
- width -> 0: the point pad, the difference proportional to the width (Timoshenko rail, its slope kink over a
  point support) or to its square (Euler rail);
- pads as wide as the spacing on fixed seats tile the rail: a continuous Winkler bed k_pad / S, against the
  closed form of a moving constant load (Euler) and the static Fourier integral (Timoshenko);
- v -> 0: the static solution of a long finite FE track with distributed pads (its own assembly, ends and
  pad matrices), converging to the periodic one as its mesh is refined;
- the modal time domain on a long track (the centre point, 8 rail elements per bay): the steady zone maxima.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml
from test_periodic import beam_on_foundation

from railtrack.dynamics.periodic import moving_frame, moving_receptance_pads, steady_state
from railtrack.dynamics.periodic_pads import PadBay, dense_cell, pad_member, pad_zone
from railtrack.dynamics.periodic_track import BlochKernel, RailBeam, support_on_grid
from railtrack.errors import ModelError
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.track.beam import element_matrices

CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"


def centre_point(**values):
    m = yaml.safe_load(CENTRE.read_text())
    for key, value in values.items():
        m = set_value(m, key.replace("__", "."), value)
    return m


def fe_pad_member(s, pieces, rail, k_f, c_f, n_el):
    """The same member by ``n_el`` consistent Timoshenko/Euler FE elements per piece (railtrack.track.beam), the
    pad as the consistent Winkler layer relative to the seat, condensed onto [w0, psi0, w1, psi1, w_s]."""
    nodes = n_el * len(pieces) + 1
    nd = 2 * nodes + 1
    A = np.zeros((nd, nd), complex)
    seat, e0 = nd - 1, 0
    k_t = k_f + s * c_f
    for length, on in pieces:
        le = length / n_el
        K, M, Kf, Cf = element_matrices(
            le, rail.EI, rail.kGA, rail.rhoA, rail.rhoI, k_f if on else 0.0, c_f if on else 0.0
        )
        coupling = Kf @ [1.0, 0.0, 1.0, 0.0] / k_f if on else np.zeros(4)  # integral of the shape functions
        for _ in range(n_el):
            d = 2 * e0 + np.arange(4)
            A[np.ix_(d, d)] += K + s * s * M + Kf + s * Cf
            if on:
                A[d, seat] -= k_t * coupling
                A[seat, d] -= k_t * coupling
                A[seat, seat] += k_t * le
            e0 += 1
    keep = np.array([0, 1, 2 * nodes - 2, 2 * nodes - 1, seat])
    inner = np.setdiff1d(np.arange(nd), keep)
    return A[np.ix_(keep, keep)] - A[np.ix_(keep, inner)] @ np.linalg.solve(
        A[np.ix_(inner, inner)], A[np.ix_(inner, keep)]
    )


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads: the exact rail member on its pad (5 × 5 on the end DOFs and the seat: the particular "
    "solution under a moving seat and the pad force from the member's equilibrium), whole or split at a pad edge, "
    "against a fine FE discretisation of the same member condensed onto its ends, Timoshenko and Euler, 0–2500 Hz",
    reference="second solver (FE, 40 consistent elements per piece)",
    tolerance="1e-7 of the largest entry (≤ 2.2e-8 measured: the FE's round-off over 40 elements)",
)
@pytest.mark.parametrize("kGA, rhoI", [(np.inf, 0.0), (1.0e9, 0.25)])
def test_pad_member_is_the_fine_fe_member(kGA, rhoI):
    rail = RailBeam(EI=6.4e6, kGA=kGA, rhoA=60.0, rhoI=rhoI)
    k_f, c_f = 2e8 / 0.15, 4e4 / 0.15
    for f in (0.0, 300.0, 900.0, 2500.0):
        s = 2j * np.pi * f
        for pieces in ([(0.05, True)], [(0.02, True), (0.03, False)], [(0.03, False), (0.02, True)]):
            D = pad_member(np.array([s]), pieces, rail, k_f, c_f)[0]
            ref = fe_pad_member(s, pieces, rail, k_f, c_f, 40)
            assert np.abs(D - ref).max() <= 1e-7 * np.abs(ref).max(), (f, pieces)
            assert np.allclose(D, D.T, rtol=1e-12, atol=0)  # reciprocal
    # static: a rigid translation of the rail with its seat costs nothing
    D0 = pad_member(np.array([0j]), [(0.05, True)], rail, k_f, c_f)[0]
    assert np.abs(D0 @ [1, 0, 1, 0, 1]).max() <= 1e-9 * np.abs(D0).max()


def _histories(p):
    return [p.contact_force, p.sigma_rail_seat, p.sigma_sleeper_centre, p.sigma_rail, p.pad_force]


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads, width → 0: the point pad; every history (contact force, σA, σB, σC, pad force) "
    "differs by an amount proportional to the width with a Timoshenko rail (its slope kink over a point support) "
    "and to its square with an Euler rail",
    reference="limit (the point pad, its own code path)",
    tolerance="halving the width divides the difference by 1.85–2.3 (Timoshenko) / 3.7–4.3 (Euler); measured "
    "1.98–2.21 / 3.98–4.00",
)
@pytest.mark.parametrize("theory, ratio", [("timoshenko", (1.85, 2.3)), ("euler-bernoulli", (3.7, 4.3))])
def test_narrow_distributed_pad_is_the_point_pad(theory, ratio):
    def run(**pad):
        m = parse_model(centre_point(solver__method="periodic", track__rail__theory=theory, **pad))
        return steady_state(m, n_samples=32, n_bays=32)

    point = _histories(run())
    diffs = []
    for width in (0.02, 0.01, 0.005):
        h = _histories(run(track__pad__model="distributed", track__pad__width=width))
        diffs.append(np.array([np.abs(a - b).max() / np.abs(b).max() for a, b in zip(h, point)]))
    for coarse, fine in zip(diffs, diffs[1:]):
        assert np.all((coarse / fine > ratio[0]) & (coarse / fine < ratio[1])), (coarse / fine, diffs)
    assert diffs[-1].max() < (1e-2 if theory == "timoshenko" else 1e-4)  # 5 mm: measured 3.4e-3 / 1.0e-5


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads as wide as the spacing on fixed seats tile the rail: an Euler rail on a continuous "
    "viscoelastic Winkler bed k_pad / S, c_pad / S under a moving constant load, 0.5–1.3 × the critical speed, "
    "against the closed form (the pad zone's Woodbury correction and the midspan member on the next pad)",
    reference="analytical (residues of the moving-frame equation)",
    tolerance="1e-5 (≤ 3.2e-7 measured, at 1.3 × the critical speed)",
)
@pytest.mark.parametrize("ratio", [0.5, 1.0, 1.3])
def test_tiled_pads_are_a_beam_on_a_foundation(ratio):
    EI, rhoA, L, n, nb = 6.4e6, 60.0, 0.6, 16, 256
    k_pad = 6.0e7 * L  # k_f = k_pad / S per metre
    c_pad = 0.1 * 2 * np.sqrt(6.0e7 * rhoA) * L  # 10 % of the bed's critical damping
    rail = RailBeam(EI=EI, kGA=np.inf, rhoA=rhoA, rhoI=0.0)
    v = ratio * (4 * 6.0e7 * EI / rhoA**2) ** 0.25
    T, N = L / v, n * nb
    r = np.arange(1, N // 2 + 1)
    weight = np.where(r < N // 2, 2.0, 1.0)
    omega, phi = r * 2 * np.pi / T / nb, -2 * np.pi * r / nb
    ker = BlochKernel(rail, L, n, omega, phi)
    zone = pad_zone(L, n, L, k_pad, c_pad)
    assert zone.width == L and len(zone.members) == n  # every member of the bay lies on the pad
    bay = PadBay(ker, zone, rail, omega, np.zeros(len(r)))  # fixed seats: alpha_s = 0
    tp = np.exp(1j * omega[:, None] * (np.arange(n) * T / n)[None, :])
    H, _ = moving_receptance_pads(ker, bay, tp, dense_cell(rail, zone, 0.0, 0.0), N, weight)
    w = H.sum(axis=1)  # constant unit load
    ref = beam_on_foundation(EI, rhoA, k_pad / L, c_pad / L, v)
    assert np.ptp(w) < 1e-8 * abs(ref)  # the bed is uniform: the same under the load at every sample
    assert w.mean() == pytest.approx(ref, rel=1e-5)


def _timoshenko_winkler_static(EI, kGA, k_f):
    """Deflection and sagging moment under a unit point load on an infinite Timoshenko beam on a Winkler bed:
    (1/pi) int_0^inf (1, EI k^2 / (1 + EI k^2 / kGA)) / D(k) dk, D = k_f + EI k^4 / (1 + EI k^2 / kGA)."""
    from scipy.integrate import quad

    def D(k):
        return k_f + EI * k**4 / (1 + EI * k * k / kGA)

    w = quad(lambda k: 1 / D(k), 0, np.inf, epsabs=0, epsrel=1e-12, limit=500)[0] / np.pi
    M = quad(lambda k: EI * k * k / (1 + EI * k * k / kGA) / D(k), 0, np.inf, epsabs=0, epsrel=1e-12, limit=500)[0]
    return w, M / np.pi


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads as wide as the spacing on (nearly) fixed rigid sleepers, Timoshenko rail: the static "
    "references (deflection under the load over a sleeper and at midspan, σC under the load) and a slow wheel's "
    "steady state against the static Timoshenko beam on a continuous Winkler bed k_pad / S (Fourier integral)",
    reference="analytical (Fourier integral, scipy quad)",
    tolerance="1e-5 (≤ 1.3e-6 measured: the sleepers' bed of 1e14 N/m adds 2e-6 of the pad's compliance)",
)
def test_tiled_pads_static_timoshenko():
    m = parse_model(
        centre_point(
            solver__method="periodic",
            track__pad__model="distributed",
            track__pad__width=0.5,
            track__sleeper__model="rigid",
            track__ballast__rigid_stiffness=1e14,
            wheel__speed=0.05,
        )
    )
    t, F0 = m.track, m.wheel.static_load
    from railtrack.dynamics.periodic_track import rail_beam

    rail = rail_beam(t)
    w_ref, M_ref = _timoshenko_winkler_static(rail.EI, rail.kGA, t.pad.stiffness / t.sleeper_spacing)
    p = steady_state(m, n_samples=32, n_bays=32)
    contact = (F0 / m.wheel.hertz_constant) ** (2 / 3)
    wd = p.static["wheel_displacement"] - contact
    assert np.ptp(wd) / F0 < 1e-6 * w_ref  # the bed is uniform
    assert wd[0] / F0 == pytest.approx(w_ref, rel=1e-5)
    c = len(p.passage_time) // 2
    assert p.static["sigma_rail"][c] * rail.foot_modulus / F0 == pytest.approx(M_ref, rel=1e-5)
    # the slow wheel's steady state (member n/2 on the next sleeper's pad at every frequency) is the static one
    assert p.sigma_rail[c] == pytest.approx(p.static["sigma_rail"][c], rel=1e-6)
    assert p.wheel_displacement[0] == pytest.approx(p.static["wheel_displacement"][0], rel=1e-6)


def _fe_static(theory, width, elements_per_bay, elements_per_segment, n_bays=60):
    """Static deflection and sigma_A, sigma_B, pad force under a load over sleeper 30 and deflection and sigma_C
    under a load at the midspan of bay 31, per unit load, on a finite FE track (railtrack.track.assembly)."""
    from railtrack.track.assembly import TrackModel

    m = parse_model(
        {
            "track": {
                "n_bays": n_bays,
                "rail": {"elements_per_bay": elements_per_bay, "theory": theory},
                "sleeper": {"elements_per_segment": elements_per_segment},
                "pad": {"model": "distributed", "width": width},
            },
            "wheel": {"entry_bay": 0.0, "exit_bay": float(n_bays)},
            "evaluation": {"first_sleeper": 1, "last_sleeper": n_bays},
        }
    )
    tm = TrackModel(m)
    S, ops = m.track.sleeper_spacing, tm.section_operators
    j = n_bays // 2
    out = []
    for x in (j * S, (j + 0.5) * S):
        u = tm.K_factor.solve(tm.load_vector(x))
        out.append(u[tm.rail_w_dofs[int(round(x / tm.rail_element_length))]])
        if x == j * S:  # sleeper j is row j - 1
            out += [ops[k](u)[j - 1] for k in ("sigma_rail_seat", "sigma_sleeper_centre", "pad_force")]
        else:  # bay j + 1 (row j): the moment is continuous at the midspan node, so either side
            out.append(0.5 * (ops["sigma_rail"].left(u)[j] + ops["sigma_rail"].right(u)[j]))
    return np.array(out)


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads, v → 0: the static references (deflection under the wheel over a sleeper and at "
    "midspan, σA, σB, the pad force, σC) against the static solution of a 60-bay FE track with distributed pads "
    "(its own assembly, ends and consistent pad matrices), converging to it as the FE mesh is refined; the slow "
    "wheel's steady state equals them",
    reference="second solver (FE, 16 and 32 rail elements per bay, 4 per sleeper segment)",
    tolerance="1.5e-4 at 16, 6e-5 at 32 rail elements per bay (measured ≤ 8.0e-5, 4.3e-5: the FE mesh), the "
    "rail and pad quantities at least halved by the refinement (measured 0.34–0.40; σB 0.72, its sleeper mesh); "
    "the slow wheel 1e-6 (7.8e-8)",
)
def test_slow_wheel_with_distributed_pads_is_the_static_fe_track():
    width = 0.15
    m = parse_model({"track": {"pad": {"model": "distributed", "width": width}}, "wheel": {"speed": 0.05}})
    F0, n = m.wheel.static_load, 64
    p = steady_state(m, n_samples=n)
    c = len(p.passage_time) // 2
    contact = (F0 / m.wheel.hertz_constant) ** (2 / 3)
    st = p.static
    per = (
        np.array(
            [
                st["wheel_displacement"][0] - contact,
                st["sigma_rail_seat"][c],
                st["sigma_sleeper_centre"][c],
                st["pad_force"][c],
                st["wheel_displacement"][n // 2] - contact,
                st["sigma_rail"][c],
            ]
        )
        / F0
    )
    slow = (
        np.array(
            [
                p.wheel_displacement[0] - contact,
                p.sigma_rail_seat[c],
                p.sigma_sleeper_centre[c],
                p.pad_force[c],
                p.wheel_displacement[n // 2] - contact,
                p.sigma_rail[c],
            ]
        )
        / F0
    )
    assert np.abs(slow / per - 1).max() < 1e-6  # measured 8e-8
    err16 = np.abs(_fe_static("timoshenko", width, 16, 4) / per - 1)
    err32 = np.abs(_fe_static("timoshenko", width, 32, 4) / per - 1)
    assert err16.max() < 1.5e-4, err16
    assert err32.max() < 6e-5, err32
    rail_and_pad = [0, 1, 3, 4, 5]  # sigma_B (2) converges with the FE sleeper's mesh, held at 4 per segment
    assert np.all(err32[rail_and_pad] < 0.5 * err16[rail_and_pad]), (err16, err32)
    assert err32.max() < 0.75 * err16.max(), (err16, err32)


@pytest.mark.verifies(
    section="periodic",
    claim="distributed pads (0.15 m) against the modal time domain (36 bays, 116 modes, 8 rail elements per bay) at "
    "the centre point: the steady zone maxima of the contact force, σA, σC, the wheel displacement; σB; the pad force",
    reference="second solver",
    tolerance="0.3 % (measured −0.011, −0.008, −0.010, +0.043 %; the time domain moves by up to 0.2 % with 16 "
    "elements per bay: its mesh and mode band); σB 1 % (−0.30 %); pad force 0.5 % (+0.13 %)",
)
def test_distributed_pads_against_the_time_domain():
    from railtrack.dynamics.run import simulate
    from railtrack.dynamics.stresses import maxima

    pads = {"track__pad__model": "distributed", "track__pad__width": 0.15, "track__rail__elements_per_bay": 8}
    run = simulate(centre_point(**pads))
    assert run.info["steady"]  # the zone after the 16-bay ramp is steady (half-zone differences <= 3e-5)
    td = maxima(run)
    per = maxima(simulate(centre_point(solver__method="periodic", **pads)))
    for name in ("contact_force", "sigma_rail_seat", "sigma_rail", "wheel_displacement"):
        assert per[name]["value"] == pytest.approx(td[name]["value"], rel=3e-3), name
    assert per["sigma_sleeper_centre"]["value"] == pytest.approx(td["sigma_sleeper_centre"]["value"], rel=1e-2)
    assert per["pad_force"]["value"] == pytest.approx(td["pad_force"]["value"], rel=5e-3)


def test_undamped_pad_resonance_is_refused():
    """An undamped pad layer under the rail mass resonates at sqrt(k_f / rhoA), where w_p / w_s is unbounded."""
    rail = RailBeam(EI=6.4e6, kGA=np.inf, rhoA=60.0, rhoI=0.0)
    k_f = 2e8 / 0.15
    s_res = 1j * np.sqrt(k_f / rail.rhoA)
    assert np.isfinite(pad_member(np.array([1.001 * s_res]), [(0.01, True)], rail, k_f, 0.0)).all()
    with pytest.raises(ModelError, match=r"track\.pad\.damping"):
        pad_member(np.array([s_res]), [(0.01, True)], rail, k_f, 0.0)


def test_point_pad_paths_refuse_distributed_pads():
    """The point pad's series stiffness K_s (what the several-wheel paths use) does not exist for a distributed
    pad: asking for it names the key."""
    t = parse_model({"track": {"pad": {"model": "distributed"}}}).track
    with pytest.raises(ModelError, match=r"track\.pad\.model = point"):
        support_on_grid(t, 1.0, 64)
    with pytest.raises(ModelError, match=r"track\.pad\.model = point"):
        moving_frame(t, 20.0, 16, 8)  # a caller that does not read the pad zone
    assert moving_frame(t, 20.0, 16, 8, distributed=True).pads is not None
    assert support_on_grid(t, 1.0, 64, pad=False).seat_receptance.shape == (64,)
