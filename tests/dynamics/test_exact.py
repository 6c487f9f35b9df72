"""Exact dynamic-stiffness model (paper eqs 2 and 3) against closed forms and the FE model."""

import numpy as np
import pytest
from short_tracks import track_only

import railtrack.track.exact_members as exact_mod
from railtrack.dynamics.exact import exact_modes, fe_receptance, receptance_comparison, solve_eigen
from railtrack.dynamics.modal import modal_analysis
from railtrack.errors import ModelError
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel
from railtrack.track.beam import closed_form_stiffness
from railtrack.track.exact import ExactTrack
from railtrack.track.exact import with_mesh as _with_mesh
from railtrack.track.exact_members import ExactStructure, member_stiffness, pinned_pinned_frequency, wavenumbers

# UIC60-like rail and a sleeper-like member
EI, KGA, RHOA, RHOI = 6.4e6, 2.5e8, 60.0, 7850 * 3.04e-5
EIS, KGAS, RHOAS, RHOIS = 5.0e6, 5.8e8, 108.0, 0.32

SMALL = {"track": {"n_bays": 5}}
MESHES = [(2, 1), (4, 2), (8, 4), (16, 8)]


def two_member_condensed(s, L, *props):
    """Stiffness of a member of length L built from two L/2 members, middle node condensed."""
    K = member_stiffness(s, L / 2, *props)
    G = np.zeros((6, 6), complex)
    G[:4, :4] += K
    G[2:, 2:] += K
    b, i = [0, 1, 4, 5], [2, 3]
    return G[np.ix_(b, b)] - G[np.ix_(b, i)] @ np.linalg.solve(G[np.ix_(i, i)], G[np.ix_(i, b)])


# ------------------------------------------------------------------ single member
@pytest.mark.parametrize("kGA, rhoI", [(KGA, RHOI), (np.inf, 0.0)])
@pytest.mark.verifies(
    section="exact",
    claim="exact member at ω = 0 is the static Timoshenko stiffness",
    reference="analytical",
    tolerance="1e-12",
)
def test_member_static_limit(kGA, rhoI):
    Ks = closed_form_stiffness(0.3, EI, kGA)
    for s in (0.0, 1e-6j, 1e-3j):
        K = member_stiffness(s, 0.3, EI, kGA, RHOA, rhoI)
        assert np.allclose(K, Ks, rtol=1e-12, atol=1e-12 * abs(Ks).max())


@pytest.mark.verifies(
    section="exact",
    claim="exact member is symmetric; its low-frequency expansion gives the consistent mass",
    reference="analytical",
    tolerance="1e-5",
)
def test_member_symmetric_and_low_frequency_mass():
    # first-order in s^2: K(s) = K0 + s^2 M_exact + ...; the FE consistent mass of one EB element
    # is the first term of the expansion of the exact member (Przemieniecki), so they agree closely
    from railtrack.track.beam import element_matrices

    L = 0.3
    K0, M, _, _ = element_matrices(L, EI, np.inf, RHOA, 0.0)
    w = 2 * np.pi * 5.0
    K = member_stiffness(1j * w, L, EI, np.inf, RHOA, 0.0)
    assert np.allclose(K, K.T)
    Mex = -(K - K0) / w**2
    assert np.allclose(Mex.real, M, rtol=1e-5, atol=1e-9 * abs(M).max())


@pytest.mark.parametrize("L", [0.3, 3.0, 40.0])
@pytest.mark.parametrize("f", [50.0, 1000.0, 3000.0])
@pytest.mark.parametrize("kind", ["rail", "sleeper_on_ballast", "euler"])
@pytest.mark.verifies(
    section="exact",
    claim="two exact half members condensed equal the exact member, also at 3 kHz",
    reference="identity",
    tolerance="1e-9",
)
def test_member_exact_under_subdivision_and_stable_at_high_frequency(L, f, kind):
    """Two exact half members condensed = the exact member (no mesh error), also for long stiff members at 3 kHz."""
    props = {
        "rail": (EI, KGA, RHOA, RHOI, 0.0, 0.0),
        "sleeper_on_ballast": (EIS, KGAS, RHOAS, RHOIS, 6e7, 6.25e4),
        "euler": (EI, np.inf, RHOA, 0.0, 6e7, 6.25e4),
    }[kind]
    s = 2j * np.pi * f
    K = member_stiffness(s, L, *props)
    assert np.all(np.isfinite(K))
    assert np.allclose(K, K.T, rtol=1e-13, atol=0)
    K2 = two_member_condensed(s, L, *props)
    scale = np.abs(K).max(axis=1, keepdims=True) * np.abs(K).max(axis=0, keepdims=True)
    assert np.max(np.abs(K - K2) / np.sqrt(scale)) < 1e-9


@pytest.mark.verifies(
    section="exact",
    claim="the decaying-exponential and transfer-matrix formulations agree at their switch",
    reference="second formulation",
    tolerance="1e-9",
)
def test_member_formulations_agree_at_the_switch(monkeypatch):
    """The decaying-exponential basis and the transfer-matrix form give the same matrix."""
    for f, L, kf, cf in [
        (50.0, 0.3, 0.0, 0.0),
        (500.0, 0.3, 6e7, 6e4),
        (3000.0, 1.0, 0.0, 0.0),
        (200.0, 3.0, 6e7, 0.0),
    ]:
        monkeypatch.setattr(exact_mod, "EXPM_THRESHOLD", 1e9)
        Ka = member_stiffness(2j * np.pi * f, L, EI, KGA, RHOA, RHOI, kf, cf)
        monkeypatch.setattr(exact_mod, "EXPM_THRESHOLD", 0.0)
        Kb = member_stiffness(2j * np.pi * f, L, EI, KGA, RHOA, RHOI, kf, cf)
        assert np.abs(Ka - Kb).max() < 1e-9 * np.abs(Kb).max()


@pytest.mark.verifies(
    section="exact",
    claim="the wavenumbers solve the Timoshenko dispersion relation",
    reference="analytical",
    tolerance="1e-10",
)
def test_wavenumbers_solve_the_dispersion_relation():
    w = 2 * np.pi * np.array([10.0, 800.0, 3000.0])
    rho, I, A = RHOA / 7.6e-3, EI / 2.1e11, 7.6e-3
    E, kG = 2.1e11, KGA / A
    for lam in wavenumbers(w, E * I, kG * A, rho * A, rho * I):
        res = (
            lam**4
            + w**2 * rho * (1 / E + 1 / kG) * lam**2
            - (rho * A * w**2 / (E * I)) * (1 - rho * I * w**2 / (kG * A))
        )
        assert np.all(np.abs(res) < 1e-10 * np.abs(lam) ** 4)
        assert np.all(lam.real >= 0)


def _pinned_member(L, props, n_members=1):
    st = ExactStructure(2 * (n_members + 1))
    for e in range(n_members):
        st.add_member([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], L / n_members, *props)
    st.fix([0, 2 * n_members])
    return st.finalise()


def _ss_frequencies(L, n, EI_, kGA, rhoA, rhoI):
    """Both roots f of the simply supported Timoshenko member's n-th wavenumber (Euler: one)."""
    k = n * np.pi / L
    flex = 0.0 if not np.isfinite(kGA) else 1.0 / kGA
    a, b, c = rhoA * rhoI * flex, rhoA + k**2 * (rhoI + rhoA * EI_ * flex), EI_ * k**4
    if a == 0:
        return [np.sqrt(c / b) / (2 * np.pi)]
    r = np.sqrt(b * b - 4 * a * c)
    return [np.sqrt((b - r) / (2 * a)) / (2 * np.pi), np.sqrt((b + r) / (2 * a)) / (2 * np.pi)]


@pytest.mark.parametrize("theory", ["timoshenko", "euler"])
@pytest.mark.verifies(
    section="exact",
    claim="pinned–pinned member: exact eigenfrequencies (both Timoshenko branches) by Newton on eq. (3)",
    reference="analytical",
    tolerance="1e-12 (Euler), 1e-10 (root)",
)
def test_simply_supported_member_natural_frequencies(theory):
    """Exact eigenvalues of a pinned-pinned member (lower and upper Timoshenko branch) by Newton on eq. (3)."""
    L = 0.6
    props = (EI, KGA, RHOA, RHOI) if theory == "timoshenko" else (EI, np.inf, RHOA, 0.0)
    for n_members in (2, 4):
        st = _pinned_member(L, props, n_members)
        targets = [(n, f) for n in (1, 2, 3) for f in _ss_frequencies(L, n, *props)[:1]]
        if theory == "timoshenko":
            targets.append((1, _ss_frequencies(L, 1, *props)[1]))  # second spectrum, above the cut-off
        for n, f_exact in targets:
            if theory == "euler":
                assert f_exact == pytest.approx((n * np.pi / L) ** 2 * np.sqrt(EI / RHOA) / (2 * np.pi), rel=1e-12)
            if n == 1 and f_exact < 2000:
                assert f_exact == pytest.approx(pinned_pinned_frequency(L, *props), rel=1e-12)
            s, x, a, info = solve_eigen(st, 2j * np.pi * f_exact * 1.005)
            assert info["converged"] and info["residual"] < 1e-12
            assert s.imag / (2 * np.pi) == pytest.approx(f_exact, rel=1e-10)
            assert abs(s.real) < 1e-8 * abs(s)


@pytest.mark.verifies(
    section="exact",
    claim="pinned–pinned frequency of UIC60 on 0.6 m: about 1068 Hz Timoshenko, 1423 Hz Euler",
    reference="publication (reference values of the pinned–pinned formula, see below)",
    tolerance="2 % (Timoshenko), 1 % (Euler)",
)
def test_pinned_pinned_reference_values():
    # docs/verification.md: UIC60, S = 0.6 m: 1423 Hz Euler, about 1068 Hz Timoshenko with kappa = 0.4
    tr = ExactTrack(track_only({"track": {"n_bays": 5, "sleeper_spacing": 0.6, "rail": {"section": "UIC60"}}}))
    assert tr.pinned_pinned_frequency == pytest.approx(1068, rel=0.02)
    f_e = pinned_pinned_frequency(0.6, tr.rail_EI, np.inf, tr.rail_rhoA, 0.0)
    assert f_e == pytest.approx(1423, rel=0.01)


@pytest.mark.parametrize("f", [0.0, 80.0, 300.0, 1000.0, 3000.0])
@pytest.mark.verifies(
    section="exact",
    claim="Euler rail on a continuous viscoelastic support: α = −(1+i)/(4EIκ³), static 1/(8EIβ³)",
    reference="analytical",
    tolerance="1e-9; 1e-12 static",
)
def test_infinite_beam_receptance_limit(f):
    """Euler rail on a continuous viscoelastic support: alpha = -(1+i)/(4 EI kappa^3) (docs/verification.md)."""
    k, c, L = 1.0e8, 1.0e5, 200.0
    st = ExactStructure(6)
    st.add_member([0, 1, 2, 3], L, EI, np.inf, RHOA, 0.0, k, c)
    st.add_member([2, 3, 4, 5], L, EI, np.inf, RHOA, 0.0, k, c)
    st.fix([0, 1, 4, 5])
    st.finalise()
    w = 2 * np.pi * f
    alpha = st.solve(1j * w, [1.0, 0.0])[0]
    kap = ((RHOA * w**2 - k - 1j * w * c) / EI + 0j) ** 0.25
    # the root with Re > 0, Im < 0
    roots = kap * np.array([1, 1j, -1, -1j])
    kap = roots[(roots.real > 0) & (roots.imag < 0)][0]
    ref = -(1 + 1j) / (4 * EI * kap**3)
    assert abs(alpha - ref) < 1e-9 * abs(ref)
    if f == 0.0:
        beta = (k / (4 * EI)) ** 0.25
        assert alpha.real == pytest.approx(1 / (8 * EI * beta**3), rel=1e-12)


# ------------------------------------------------------------------ the track
@pytest.fixture(scope="module")
def small():
    return ExactTrack(track_only(SMALL))


@pytest.mark.verifies(
    section="exact",
    claim="the track matrix is symmetric, finite, with the documented DOF layout",
    reference="identity",
    tolerance="1e-14",
)
def test_track_matrix_structure(small):
    fe = TrackModel(parse_model(_with_mesh(small.model, 4, 2)))
    E = small.matrix(2j * np.pi * 700)
    assert E.shape == (small.n_dof, small.n_dof)
    assert np.allclose(E, E.T, rtol=0, atol=1e-14 * abs(E).max())
    # same DOFs as the FE model on the exact nodes (clamped left end, free right end, sleeper centre rotation fixed)
    assert small.rail_w_dofs[0] == -1 and small.rail_psi_dofs[0] == -1 and small.rail_w_dofs[-1] >= 0
    assert len(small.rail_x) == 2 * small.n_bays + 1 and len(small.sleeper_y) == 7
    dm = small.fe_dof_map(fe)
    assert len(np.unique(dm)) == small.n_dof
    assert np.isfinite(small.matrix(0.0)).all()


def test_track_receptance_needs_a_node(small):
    H = small.receptance([2 * np.pi * 300], 1.05)  # builds a refined copy with a node at 1.05 m
    assert np.isfinite(H).all()
    with pytest.raises(ModelError, match="not a rail node"):
        small.rail_dof(1.05)


@pytest.fixture(scope="module")
def receptance_errors(small):
    S = small.spacing
    f = np.array([50.0, 250.0, 600.0, 1000.0])
    w = 2 * np.pi * f
    out = {}
    for x in (2 * S, 2.5 * S):
        He = small.receptance(w, x)
        out[x] = [
            np.abs(fe_receptance(small.model, w, x, elements_per_bay=m[0], elements_per_segment=m[1]) - He) / np.abs(He)
            for m in MESHES[:3]
        ]
    return out


@pytest.mark.verifies(
    section="exact",
    claim="FE receptance over a sleeper and at midspan converges to the exact one",
    reference="convergence against the exact track",
    tolerance="error at least halves per refinement; < 1 % at the finest mesh",
)
def test_fe_receptance_converges_to_exact(receptance_errors):
    for x, errs in receptance_errors.items():
        worst = [e.max() for e in errs]
        assert all(np.all(b < 0.5 * a) for a, b in zip(errs[:-1], errs[1:])), (x, worst)
        assert worst[-1] < 0.01, (x, worst)


@pytest.mark.verifies(
    section="exact",
    claim="static receptance is real and positive and equals the FE static flexibility",
    reference="second solver",
    tolerance="1e-4",
)
def test_receptance_high_frequency_and_static(small):
    S = small.spacing
    H = small.receptance(2 * np.pi * np.array([0.0, 3000.0]), 2.5 * S)
    assert np.isfinite(H).all()
    # static point flexibility of the rail is real and positive (w positive downwards)
    assert H[0].real > 0 and abs(H[0].imag) < 1e-12 * H[0].real
    # the FE static flexibility (statically exact rail elements) agrees closely
    fe = fe_receptance(small.model, [0.0], 2.5 * S, elements_per_bay=8, elements_per_segment=4)[0]
    assert fe.real == pytest.approx(H[0].real, rel=1e-4)


@pytest.mark.parametrize(
    "change",
    [
        {"rail": {"left_end": "pinned", "right_end": "clamped"}},
        {"rail": {"theory": "euler-bernoulli"}},
        {"sleeper": {"model": "rigid"}},
    ],
)
@pytest.mark.verifies(
    section="exact",
    claim="rigid sleepers, Euler rail, other end conditions: FE matches exact",
    reference="convergence against the exact track",
    tolerance="< 1 % at 8/4 elements, error ÷ 4 from 2/1",
)
def test_receptance_variants_match_fe(change):
    model = track_only({"track": {"n_bays": 4, **change}})
    ex = ExactTrack(model)
    w = 2 * np.pi * np.array([100.0, 400.0])
    x = 1.5 * ex.spacing
    He = ex.receptance(w, x)
    errs = [
        np.max(np.abs(fe_receptance(model, w, x, elements_per_bay=m[0], elements_per_segment=m[1]) - He) / np.abs(He))
        for m in ((2, 1), (8, 4))
    ]
    assert errs[1] < 0.25 * errs[0] and errs[1] < 0.01


@pytest.fixture(scope="module")
def eigen(small):
    fe = {m: TrackModel(parse_model(_with_mesh(small.model, *m))) for m in MESHES}
    bases = {m: modal_analysis(t, n_modes=20) for m, t in fe.items()}
    modes = exact_modes(small, start=(fe[MESHES[-1]], bases[MESHES[-1]]))
    return fe, bases, modes


@pytest.mark.verifies(
    section="exact",
    claim="exact eigenpairs make E_t(sₙ) singular (eq. 3), 20 distinct roots",
    reference="identity",
    tolerance="residual 1e-12",
)
def test_exact_eigenpairs_solve_eq3(eigen, small):
    _, _, modes = eigen
    assert len(modes.lam) == 20
    assert np.all(modes.residual < 1e-12)
    assert np.all(modes.lam.real < 0) and np.all(modes.lam.imag > 0)
    for s, x in zip(modes.lam[:3], modes.phi.T[:3]):
        sv = np.linalg.svd(small.matrix(s), compute_uv=False)
        assert sv[-1] < 1e-10 * sv[-2]  # E_t(s_n) singular: det E_t = 0
    assert len(np.unique(np.round(modes.lam, 3))) == 20


@pytest.mark.verifies(
    section="exact",
    claim="FE eigenvalues and normalisation constants aₙ converge to the exact ones",
    reference="convergence",
    tolerance="λ: 1e-3 at 16/8, 2e-3 at 8/4; aₙ: 5e-3",
)
def test_fe_eigenvalues_converge_to_exact(eigen, small):
    fe, bases, modes = eigen
    lam_err, a_err = [], []
    for m in MESHES:
        b = bases[m]
        dm = small.fe_dof_map(fe[m])
        le, ae = [], []
        for i, s in enumerate(modes.lam):
            j = int(np.argmin(np.abs(b.lam - s)))
            le.append(abs(b.lam[j] - s) / abs(s))
            k = int(np.argmax(np.abs(modes.phi[:, i])))
            c = 1.0 / b.phi[dm, j][k]  # same normalisation as the exact eigenvector
            ae.append(abs(b.a[j] * c**2 - modes.a[i]) / abs(modes.a[i]))
        lam_err.append(np.array(le))
        a_err.append(np.array(ae))
    for errs in (lam_err, a_err):
        for e0, e1 in zip(errs[:-1], errs[1:]):
            assert np.all(e1 < 0.5 * e0)
    assert lam_err[-1].max() < 1e-3  # 16 elements per bay, 8 per sleeper interval
    assert lam_err[2].max() < 2e-3  # 8 / 4
    assert a_err[-1].max() < 5e-3


def test_exact_modes_default_start():
    modes = exact_modes(ExactTrack(track_only({"track": {"n_bays": 4}})), n_modes=6)
    assert np.all(modes.iterations <= 6)
    assert np.all(np.diff(modes.frequencies) > 0)


@pytest.mark.verifies(
    section="exact",
    claim="FE rail receptance: two load points solved together equal each point's own solve; the mesh converges below 500 Hz",
    reference="identity; convergence against the exact track",
    tolerance="1e-12; error falls 2/1 → 4/2 elements, < 5 %",
)
def test_receptance_comparison():
    out = receptance_comparison(track_only({"track": {"n_bays": 6}}), f_max=3000, n_freq=60, meshes=((2, 1), (4, 2)))
    assert out["exact"].shape == (60, 2) and len(out["fe"]) == 2
    assert 500 < out["f_pp"] < 1500
    # the two load points solved together give each point's own FE receptance
    for c, x in enumerate(out["points"]):
        H = fe_receptance(
            out["track"].model, 2 * np.pi * out["frequency"], x, elements_per_bay=4, elements_per_segment=2
        )
        np.testing.assert_allclose(out["fe"][(4, 2)][:, c], H, rtol=1e-12)
    # the FE mesh converges to the exact receptance at the low frequencies
    low = out["frequency"] < 500
    err = {m: np.max(np.abs(H[low] - out["exact"][low]) / np.abs(out["exact"][low])) for m, H in out["fe"].items()}
    assert err[(4, 2)] < err[(2, 1)] < 0.05
