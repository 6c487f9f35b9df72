"""Statics of beams on elastic foundations: Hetényi / Zimmermann.

Reference (Hetényi 1946; Zimmermann): beta = (k / 4EI)^(1/4), w0 = P beta / 2k,
M0 = P / 4 beta for an infinite Euler-Bernoulli beam on a Winkler bed. These are Euler results;
for a Timoshenko beam the exact infinite-beam solution below (same bed, shear deformation
included) is the reference, and the difference between the two is itself checked.
"""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from railtrack.model.parameters import MODEL_SPEC
from railtrack.model.sections import RECTANGULAR_SLEEPER_SEGMENTS
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel
from railtrack.track.beam import element_matrices

P = 1.0e5  # N


def hetenyi(EI, k, P=P):
    """w0, M0 of an infinite Euler-Bernoulli beam on a Winkler bed under a point load."""
    beta = (k / (4 * EI)) ** 0.25
    return P * beta / (2 * k), P / (4 * beta)


def timoshenko_winkler(EI, kGA, k, P=P):
    """w0, M0 under a point load on an infinite Timoshenko beam on a Winkler bed (static).

    For x >= 0, w = Re(A e^{lam x}), psi = Re(A r e^{lam x}) with the decaying root of
    lam^4 - (k/kGA) lam^2 + k/EI = 0 and r = lam - k/(kGA lam) (docs/verification.md, omega = 0
    with rho A omega^2 -> -k). Conditions: psi(0) = 0 (symmetry), k * int_0^inf w dx = P/2.
    """
    if np.isfinite(kGA):
        lam2 = np.roots([1.0, -k / kGA, k / EI]).astype(complex)
        lam = np.sqrt(lam2)
        lam = np.where(lam.real < 0, lam, -lam)
        lam = lam[np.argmax(lam.imag)]
        r = lam - k / (kGA * lam)
    else:
        lam = (k / (4 * EI)) ** 0.25 * (-1 + 1j)
        r = lam
    q = -k / lam
    ar, ai = np.linalg.solve([[r.real, -r.imag], [q.real, -q.imag]], [0.0, P / 2])
    A = ar + 1j * ai
    return A.real, abs((EI * A * r * lam).real)


# --------------------------------------------------------------------------- reference itself
@pytest.mark.verifies(
    section="beam",
    claim="Timoshenko–Winkler reference reduces to Hetényi for κGA → ∞",
    reference="analytical",
    tolerance="1e-12; 1e-5 at κGA = 1e6 EI",
)
def test_timoshenko_reference_reduces_to_hetenyi():
    EI, k = 5.5e6, 6.0e7
    w0, M0 = hetenyi(EI, k)
    assert timoshenko_winkler(EI, np.inf, k) == pytest.approx((w0, M0), rel=1e-12)
    assert timoshenko_winkler(EI, 1e6 * EI, k) == pytest.approx((w0, M0), rel=1e-5)


# --------------------------------------------------------------------------- sleeper-like beam
def _sleeper_section():
    """Rail-seat segment of the rectangular reference half sleeper (b = 0.235 m, h = 0.195 m, concrete)."""
    seg = RECTANGULAR_SLEEPER_SEGMENTS[2]
    s = MODEL_SPEC["track"]["sleeper"]
    Es = s["youngs_modulus"].default
    Gs = Es / (2 * (1 + s["poisson_ratio"].default))
    return Es * seg.second_moment, s["shear_coefficient"].default * Gs * seg.area, seg


def _winkler_beam(length, n_el, EI, kGA, k):
    """Assemble a free-free uniform beam on a Winkler bed with scipy.sparse; load P at midspan."""
    le = length / n_el
    Kb, _, Kf, _ = element_matrices(le, EI, kGA, 1.0, 0.0, k_found=k)
    Ke = (Kb + Kf).ravel()
    dofs = 2 * np.arange(n_el)[:, None] + np.arange(4)
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    K = sp.csc_matrix((np.tile(Ke, n_el), (rows, cols)), shape=(2 * n_el + 2,) * 2)
    mid = n_el // 2
    f = np.zeros(K.shape[0])
    f[2 * mid] = P
    u = sla.spsolve(K, f)
    m0 = (Kb + Kf)[1] @ u[2 * mid : 2 * mid + 4]  # sagging moment at the load: start moment of the right element
    return u[2 * mid], m0


K_BED = MODEL_SPEC["track"]["ballast"]["stiffness_end"].default  # 6e7 N/m per m


@pytest.mark.parametrize("n_el", [200, 400])  # element 0.15 m and 0.075 m (beta L_e = 0.19, 0.10)
@pytest.mark.verifies(
    section="beam",
    claim="30 m Euler beam on a Winkler bed: w₀ = Pβ/2k, M₀ = P/4β",
    reference="analytical (Hetényi 1946)",
    tolerance="1e-3 (6e-6 and 4e-7 measured)",
)
def test_long_sleeper_beam_euler_vs_hetenyi(n_el):
    """30 m free-free beam (12 pi/beta): the ends are e^-19 away from the load.
    1 % would do; the Hermite element is far better (measured 6e-6 and 4e-7),
    so 1e-3 is used: a wrong foundation matrix or element factor fails it by orders of magnitude."""
    EI, _, _ = _sleeper_section()
    w0, m0 = _winkler_beam(30.0, n_el, EI, np.inf, K_BED)
    w_ref, m_ref = hetenyi(EI, K_BED)
    assert w0 == pytest.approx(w_ref, rel=1e-3)
    assert m0 == pytest.approx(m_ref, rel=1e-3)


@pytest.mark.verifies(
    section="beam",
    claim="Timoshenko sleeper beam on a Winkler bed; its shear correction to Hetényi is +2.24 % in w₀, −0.74 % in M₀",
    reference="analytical (exact infinite Timoshenko beam on Winkler)",
    tolerance="1e-3; correction ±5e-4",
)
def test_long_sleeper_beam_timoshenko_vs_exact_and_shear_correction():
    """Timoshenko sleeper beam: against the exact Timoshenko-Winkler solution (measured 1.4e-4 in w0,
    4.9e-5 in M0 with 0.15 m elements; tolerance 1e-3 as above), and its difference from Hetényi must be
    the analytical shear correction (+2.24 % in w0, -0.74 % in M0 for this section) -- so the
    Timoshenko sleeper does NOT meet Hetényi to 1 % in w0, as it should not."""
    EI, kGA, _ = _sleeper_section()
    w0, m0 = _winkler_beam(30.0, 200, EI, kGA, K_BED)
    w_t, m_t = timoshenko_winkler(EI, kGA, K_BED)
    w_h, m_h = hetenyi(EI, K_BED)
    assert w0 == pytest.approx(w_t, rel=1e-3)
    assert m0 == pytest.approx(m_t, rel=1e-3)
    assert w_t / w_h - 1 == pytest.approx(0.0224, abs=5e-4)
    assert m_t / m_h - 1 == pytest.approx(-0.0074, abs=5e-4)


@pytest.mark.verifies(
    section="beam",
    claim="the TrackModel's own half-sleeper assembly and σA operator on a long uniform bed",
    reference="analytical",
    tolerance="1e-3 (1.4e-4 and 5e-5 measured)",
)
def test_trackmodel_long_sleeper_vs_timoshenko_winkler(short_model):
    """The TrackModel's own half-sleeper assembly and sigma_A operator: a 30 m 'half sleeper' of
    five identical 6 m segments on a uniform bed, rail seat at 15 m (far from the symmetry end and
    the free end). The pad force P_pad loads the sleeper; w and M at the seat must match the exact
    infinite Timoshenko beam on Winkler for P_pad (element 0.3 m; measured 1.4e-4 and 5e-5;
    tolerance 1e-3)."""
    w, h = 0.235, 0.195
    model = short_model(
        2,
        {
            "sleeper": {
                "segments": [{"length": 6.0, "width": w, "height": h}] * 5,
                "mean_area": w * h,
                "rail_seat": 15.0,
                "centre_portion": 0.0,
                "elements_per_segment": 20,
            },
            "ballast": {"stiffness_centre": K_BED, "stiffness_end": K_BED},
        },
    )
    tr = TrackModel(parse_model(model))
    u = sla.spsolve(tr.K.tocsc(), tr.load_vector(tr.sleeper_positions[0], P))
    w_seat = u[tr.seat_dofs[0]]
    w_rail = u[tr.rail_w_dofs[tr.rail_seat_nodes[0]]]
    p_pad = tr.params.pad.stiffness * (w_rail - w_seat)
    assert 0.05 * P < p_pad < P
    EI, kGA, _ = _sleeper_section()
    seg = tr.segments[2]
    w_ref, m_ref = timoshenko_winkler(EI, kGA, K_BED, p_pad)
    assert w_seat == pytest.approx(w_ref, rel=1e-3)
    assert tr.section_operators["sigma_rail_seat"](u)[0] * seg.section_modulus_bottom == pytest.approx(m_ref, rel=1e-3)
    # 15 m from the load the centre stress is nil next to the seat stress
    assert (
        abs(tr.section_operators["sigma_sleeper_centre"](u)[0]) < 1e-6 * tr.section_operators["sigma_rail_seat"](u)[0]
    )


# --------------------------------------------------------------------------- rail on discrete supports
S_CLOSE, K_PAD_CLOSE = 0.1, 4.0e7  # k = k_pad / S = 4e8 N/m^2, beta S = 0.19 for R65


def _zimmermann_track(short_model, theory, spacing=S_CLOSE, k_pad=K_PAD_CLOSE, n_bays=60):
    """R65 on rigid sleepers of negligible mass resting on nearly rigid ballast: the rail sees
    discrete pads only. 60 bays of 0.1 m: the load at the middle is 3 m = 5.7/beta from the ends."""
    return TrackModel(
        parse_model(
            short_model(
                n_bays,
                {
                    "sleeper_spacing": spacing,
                    "rail": {"section": "R65", "theory": theory},
                    "pad": {"stiffness": k_pad},
                    "sleeper": {"model": "rigid", "rigid_mass": 1e-3},
                    "ballast": {"rigid_stiffness": 1.0e14},  # pad in series: relative softening 4e-7
                },
            )
        )
    )


def _static(tr, x):
    u = sla.spsolve(tr.K.tocsc(), tr.load_vector(x, P))
    dofs, N = tr.interpolation(x)
    return u, float(np.asarray(N) @ u[np.asarray(dofs)])


def _rail_moment_at_node(tr, u, node):
    """Sagging moment at a rail node from the element right of it (start moment)."""
    full = 2 * node + np.arange(4)
    idx = tr.free_index[full]
    d = np.where(idx >= 0, u[np.maximum(idx, 0)], 0.0)
    return tr.rail_element_stiffness[1] @ d


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.verifies(
    section="beam",
    claim="rail on closely spaced discrete pads (βS = 0.19), load at midspan and over a sleeper, Euler and Timoshenko rail",
    reference="analytical (Zimmermann; exact Timoshenko–Winkler)",
    tolerance="2 % (≤ 0.83 % measured)",
)
def test_rail_on_close_discrete_supports_vs_continuous(short_model, theory):
    """w0 and M0 within 2 % of the continuous beam with k = k_pad/S, for the load at
    midspan of a middle bay (moment via rail_sigma * W_foot) and over a middle sleeper.
    Reference: Zimmermann for the Euler rail, the exact Timoshenko-Winkler beam for the
    Timoshenko rail. The discreteness error grows like (beta S)^2 (at the default S = 0.5 m,
    beta S = 0.96, the midspan M0 is 9 % above Zimmermann); measured here at beta S = 0.19:
    Euler midspan w0 +0.005 %, M0 +0.31 %, over the sleeper w0 +0.003 %, M0 -0.61 %;
    Timoshenko midspan w0 +0.21 %, M0 +0.47 %, over the sleeper w0 -0.16 %, M0 -0.83 %."""
    tr = _zimmermann_track(short_model, theory)
    k = K_PAD_CLOSE / S_CLOSE
    w_ref, m_ref = timoshenko_winkler(tr.rail_EI, tr.rail_kGA, k)
    if theory == "euler-bernoulli":
        assert (w_ref, m_ref) == pytest.approx(hetenyi(tr.rail_EI, k), rel=1e-12)
    j = tr.n_bays // 2
    x_mid = tr.bay_midpoints[j]
    u, w0 = _static(tr, x_mid)
    m0 = tr.rail_sigma(u, x_mid)[j] * tr.rail.section_modulus_foot
    assert w0 == pytest.approx(w_ref, rel=0.02)
    assert m0 == pytest.approx(m_ref, rel=0.02)
    x_s = tr.sleeper_positions[j]
    u, w0 = _static(tr, x_s)
    assert w0 == pytest.approx(w_ref, rel=0.02)
    assert _rail_moment_at_node(tr, u, tr.rail_seat_nodes[j]) == pytest.approx(m_ref, rel=0.02)


@pytest.mark.verifies(
    section="beam",
    claim="the Timoshenko rail deflects 14.7 % more than Euler on that support",
    reference="analytical",
    tolerance="1 % of w₀",
)
def test_rail_shear_is_visible_on_stiff_support(short_model):
    """On this support (k = 4e8 N/m^2) the Timoshenko rail deflects 14.7 % more than Zimmermann:
    the Euler and Timoshenko assemblies must differ by that much (tolerance 1 % of w0)."""
    k = K_PAD_CLOSE / S_CLOSE
    w_e = _static(_zimmermann_track(short_model, "euler-bernoulli"), 3.05)[1]
    tr = _zimmermann_track(short_model, "timoshenko")
    w_t = _static(tr, 3.05)[1]
    expected = timoshenko_winkler(tr.rail_EI, tr.rail_kGA, k)[0] / hetenyi(tr.rail_EI, k)[0]
    assert expected == pytest.approx(1.1467, abs=1e-3)
    assert w_t / w_e == pytest.approx(expected, abs=0.01)


@pytest.mark.verifies(
    section="beam",
    claim="vertical equilibrium: the ballast springs carry the whole load",
    reference="identity",
    tolerance="1e-9",
)
def test_vertical_equilibrium_of_track(short_model):
    """Free rail ends, rigid sleepers: the ballast springs (end sleeper with its stiffness factor)
    carry the whole load, to round-off."""
    tr = TrackModel(
        parse_model(
            short_model(
                10,
                {
                    "rail": {"left_end": "free", "right_end": "free"},
                    "sleeper": {"model": "rigid"},
                },
            )
        )
    )
    b = tr.params.ballast
    half = sum(s.length for s in tr.segments)
    cp = tr.params.sleeper.centre_portion
    k_s = b.stiffness_centre * cp + b.stiffness_end * (half - cp)
    factors = np.ones(tr.n_bays)
    factors[-1] = b.end_sleeper_stiffness_factor
    for x in (0.0, 1.3, 4.75, tr.rail_x[-1]):
        u, _ = _static(tr, x)
        assert np.sum(k_s * factors * u[tr.seat_dofs]) == pytest.approx(P, rel=1e-9)
