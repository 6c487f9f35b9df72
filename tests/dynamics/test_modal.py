"""Complex modal analysis: sparse vs dense, modal identities, residual flexibility, receptance
convergence, pinned-pinned frequency and mesh convergence."""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from railtrack.dynamics.modal import dense_eigenvalues, modal_analysis, state_matrices
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel
from railtrack.track.receptance import receptance as direct_receptance

CENTRE_POINT = {"rail": {"section": {"between": ["R65", "R75"], "fraction": 0.5}}}


@pytest.fixture(scope="module")
def small():
    """4-bay default track (132 DOFs), its complete dense modal set and K^-1."""
    model = {
        "track": {"n_bays": 4},
        "wheel": {"entry_bay": 0, "exit_bay": 4},
        "evaluation": {"first_sleeper": 1, "last_sleeper": 4},
    }
    tr = TrackModel(parse_model(model))
    full = modal_analysis(tr, n_modes=None, method="dense")
    return tr, full, np.linalg.inv(tr.K.toarray())


def _match(lam, ref):
    """Relative distance from each lam to the nearest of ref."""
    return np.array([np.min(np.abs(ref - x)) / abs(x) for x in lam])


# --------------------------------------------------------------------------- eigenvalues
@pytest.mark.verifies(
    section="modes",
    claim="sparse shift-invert Arnoldi gives the 30 lowest eigenvalues of a dense solve, none missed",
    reference="second solver (dense eig)",
    tolerance="1e-8 (7.0e-14 measured; ARPACK 3.3e-14)",
)
def test_sparse_shift_invert_equals_dense(small):
    """Sparse shift-invert Arnoldi (Krylov-Schur, on the balanced B^-1 A) against a dense eig of the
    pencil built independently by dense_eigenvalues (la.solve(B, A)): the 30 lowest pairs agree to
    1e-8 relative (measured 7.0e-14; ARPACK 3.3e-14), and none of the 30 lowest dense eigenvalues is
    missed."""
    tr, _, _ = small
    b = modal_analysis(tr, n_modes=30)
    ref = dense_eigenvalues(tr)
    assert len(ref) == 2 * tr.n_dof
    up = ref[ref.imag >= 0]  # 4-bay default track: no overdamped (real) eigenvalue
    assert b.n_pairs == 30 and np.all(b.weight == 2)
    assert _match(b.lam, up).max() < 1e-8
    assert _match(up[:30], b.lam).max() < 1e-8
    # both dense routes agree to round-off over the whole spectrum
    full = small[1]
    assert full.n_pairs == tr.n_dof
    assert _match(full.lam, up).max() < 1e-10


@pytest.mark.verifies(
    section="modes",
    claim="`max_frequency` keeps exactly the dense modes below it",
    reference="second solver",
    tolerance="1e-8",
)
def test_max_frequency_selection_matches_dense(small):
    """max_frequency keeps exactly the dense modes below it (exercises the ARPACK enlargement loop)."""
    tr, full, _ = small
    f_max = 3000.0
    b = modal_analysis(tr, n_modes=None, max_frequency=f_max)
    expected = full.lam[full.frequencies <= f_max]
    assert len(b.lam) == len(expected)
    assert _match(b.lam, expected).max() < 1e-8
    assert b.frequencies.max() <= f_max


@pytest.mark.verifies(
    section="modes",
    claim="modes solve (λ²M + λC + K)φ = 0, bₙ = −λₙaₙ (eq. 4), distinct modes A-orthogonal",
    reference="identity",
    tolerance="residual 1e-10 (8.8e-13 measured), A-orthogonality 1e-9 (2.1e-11)",
)
def test_modes_satisfy_quadratic_eigenproblem_and_normalisation(small):
    """(lam^2 M + lam C + K) phi = 0, b = -lam a, and A-orthogonality of distinct modes
    (Krylov-Schur on the balanced state: measured residuals 8.8e-13, A-orthogonality 2.1e-11; ARPACK
    5.8e-13 and 1.8e-11; 1e-10 and 1e-9 allowed)."""
    tr, _, _ = small
    b = modal_analysis(tr, n_modes=20)
    for lam, phi in zip(b.lam, b.phi.T):
        r = (lam**2 * tr.M + lam * tr.C + tr.K) @ phi
        assert np.linalg.norm(r) < 1e-10 * np.linalg.norm(tr.K @ phi)
    A, B = state_matrices(tr.M, tr.C, tr.K)
    Psi = np.vstack([b.phi, b.phi * b.lam])
    np.testing.assert_allclose(np.einsum("ij,ij->j", Psi, B @ Psi), b.b, rtol=1e-7)
    O = Psi.T @ (A @ Psi)
    scale = np.sqrt(np.outer(np.abs(np.diag(O)), np.abs(np.diag(O))))
    off = np.abs(O) / scale
    np.fill_diagonal(off, 0.0)
    assert off.max() < 1e-9
    assert np.all(b.damping_ratios > 0) and np.all(b.damping_ratios < 1)


# --------------------------------------------------------------------------- modal identities
@pytest.mark.verifies(
    section="modes",
    claim="the complete expansion reproduces K⁻¹",
    reference="identity",
    tolerance="1e-10 rail block; 1e-4 whole matrix (near-degenerate sleeper modes)",
)
def test_complete_expansion_reproduces_flexibility(small):
    """K^-1 = -sum_n w_n Re(phi_n phi_n^T / (lam_n a_n)) over all 2N modes.
    Rail block: 1e-10 (measured 6e-14). Whole matrix (Frobenius): 1e-4 (measured 1.7e-5 with the
    trapezoidal Sh1 sleeper, 1.1e-6 with the earlier rectangular one) -- the 4-bay model has
    near-degenerate decoupled sleeper bending modes at 14-25 kHz (relative gaps ~1e-9), whose
    numerically computed eigenvectors are A-orthogonal only to ~eps/gap; this touches the
    sleeper DOFs only."""
    tr, full, Kinv = small
    G = full.truncated_static(np.eye(tr.n_dof))
    r = tr.rail_w_dofs[tr.rail_w_dofs >= 0]
    rb = np.ix_(r, r)
    assert np.abs(G[rb] - Kinv[rb]).max() < 1e-10 * np.abs(Kinv[rb]).max()
    assert np.linalg.norm(G - Kinv) < 1e-4 * np.linalg.norm(Kinv)


@pytest.mark.verifies(
    section="modes",
    claim="the complete expansion reproduces the direct receptance (K + iωC − ω²M)⁻¹ up to 5 kHz",
    reference="second solver",
    tolerance="1e-8",
)
def test_complete_expansion_reproduces_direct_receptance(small):
    """Full modal receptance vs (K + i w C - w^2 M)^-1 f from 0 to 5 kHz: 1e-8 (measured 1.9e-11)."""
    tr, full, _ = small
    f = tr.load_vector(tr.bay_midpoints[1], 1.0)
    omega = 2 * np.pi * np.array([0.0, 50.0, 133.0, 200.0, 800.0, 1100.0, 2000.0, 5000.0])
    Hd = direct_receptance(tr, omega, f)
    Hm = full.receptance(omega, f)
    assert np.abs(Hm - Hd).max() < 1e-8 * np.abs(Hd).max()
    rows = tr.rail_w_dofs[5:9]
    np.testing.assert_allclose(full.receptance(omega, f, rows=rows), Hd[:, rows], rtol=0, atol=1e-8 * np.abs(Hd).max())


@pytest.mark.parametrize("n_modes", [10, 20])
@pytest.mark.verifies(
    section="modes",
    claim="truncated modes + residual flexibility are statically exact; the residual equals the discarded modes' static part",
    reference="identity",
    tolerance="1e-12; 1e-7",
)
def test_truncated_plus_residual_is_exact_static(small, n_modes):
    """Truncated modes + residual flexibility give K^-1 f at w = 0 (to round-off, 1e-12), while the
    truncated set alone is far off (33 % / 12 %); and the residual flexibility equals the static
    contribution of the discarded modes of the complete set (1e-7; measured 5e-11 / 2e-9, limited
    by the ARPACK eigenvector accuracy)."""
    tr, full, Kinv = small
    f = tr.load_vector(tr.bay_midpoints[2] + 0.03, 1.0)
    u = Kinv @ f
    b = modal_analysis(tr, n_modes=n_modes)
    h0 = b.receptance(0.0, f, residual=True)[0]
    assert np.abs(h0.imag).max() < 1e-12 * np.abs(u).max()
    assert np.abs(h0.real - u).max() < 1e-12 * np.abs(u).max()
    trunc = b.truncated_static(f)
    assert np.abs(trunc - u).max() > 0.05 * np.abs(u).max()
    kept = _match(full.lam, b.lam) < 1e-6
    assert kept.sum() == len(b.lam)
    d = full.weight[~kept] / (full.lam[~kept] * full.a[~kept])
    discarded = -((full.phi[:, ~kept] * d) @ (full.phi[:, ~kept].T @ f)).real
    res = b.residual_static(f)
    assert np.abs(res - discarded).max() < 1e-7 * np.abs(res).max()
    cols = [tr.rail_w_dofs[9], tr.seat_dofs[1]]
    g = b.residual_flexibility(cols)
    e0 = np.zeros(tr.n_dof)
    e0[cols[0]] = 1.0
    np.testing.assert_allclose(g[:, 0], b.residual_static(e0), rtol=0, atol=1e-12 * np.abs(g).max())


@pytest.mark.verifies(
    section="modes",
    claim="modal receptance converges to the direct one as modes are added; the residual term always helps",
    reference="convergence; second solver",
    tolerance="monotone; < 1e-4 with residual at 80 modes",
)
def test_modal_receptance_converges_to_direct(small):
    """Fixed band 5-400 Hz, load at a midspan: the error decreases as modes are added and the
    residual term always helps. Measured max relative error without / with residual:
    10 modes 29 % / 14 %, 20: 8.4 % / 0.78 %, 40: 1.3 % / 0.012 %, 80: 0.61 % / 0.0019 %,
    complete set 1e-11."""
    tr, full, _ = small
    f = tr.load_vector(tr.bay_midpoints[1], 1.0)
    omega = 2 * np.pi * np.linspace(5.0, 400.0, 80)
    Hd = direct_receptance(tr, omega, f)
    scale = np.abs(Hd).max()
    errs, errs_res = [], []
    for n in (10, 20, 40, 80):
        b = modal_analysis(tr, n_modes=n)
        errs.append(np.abs(b.receptance(omega, f) - Hd).max() / scale)
        errs_res.append(np.abs(b.receptance(omega, f, residual=True) - Hd).max() / scale)
    errs.append(np.abs(full.receptance(omega, f) - Hd).max() / scale)
    assert np.all(np.diff(errs) < 0), errs
    assert np.all(np.diff(errs_res) < 0), errs_res
    assert np.all(np.array(errs_res) < np.array(errs[:-1]))
    assert errs[0] > 0.1  # 10 modes (up to 470 Hz) really are not enough: the test can fail
    assert errs_res[-1] < 1e-4 and errs[-1] < 1e-9


# --------------------------------------------------------------------------- pinned-pinned
def timoshenko_pinned_pinned(E, G, kappa, rho, A, I, S):
    """Lower root of (rho^2 I/(kappa G)) w^4 - [rho A + rho I k^2 (1 + E/(kappa G))] w^2 + EI k^4 = 0 [Hz]."""
    k = np.pi / S
    a = rho**2 * I / (kappa * G)
    b = -(rho * A + rho * I * k**2 * (1 + E / (kappa * G)))
    c = E * I * k**4
    return np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * np.pi)


def _stiff_support_track(theory, left_end="clamped", n_bays=25):
    model = {
        "track": {
            "n_bays": n_bays,
            "sleeper_spacing": 0.6,
            "rail": {"section": "UIC60", "theory": theory, "left_end": left_end, "shear_coefficient": 0.4},
            "pad": {"stiffness": 1.0e11, "damping": 0.0},
            "sleeper": {"model": "rigid", "rigid_mass": 1e-2},
            "ballast": {"rigid_stiffness": 1.0e14, "rigid_damping": 0.0},
        },
        "wheel": {"entry_bay": 0, "exit_bay": n_bays},
        "evaluation": {"first_sleeper": 1, "last_sleeper": n_bays},
    }
    return TrackModel(parse_model(model))


def _lowest_modes(tr, k=10):
    w2, V = sla.eigsh(tr.K, k=k, M=tr.M, sigma=0, which="LM")
    order = np.argsort(w2)
    return np.sqrt(w2[order]) / (2 * np.pi), V[:, order]


@pytest.mark.verifies(
    section="modes",
    claim="pinned–pinned formula reproduces the reference values",
    reference="publication",
    tolerance="0.1 % (Timoshenko), 0.5 % (Euler)",
)
def test_pinned_pinned_formula_reproduces_reference():
    """docs/verification.md: UIC60, S = 0.6 m, kappa = 0.4: ~1068 Hz Timoshenko, 1423 Hz Euler
    (the reference's Euler value uses a slightly different I: 0.5 % allowed)."""
    f_t = timoshenko_pinned_pinned(2.1e11, 8.1e10, 0.4, 60.21 / 76.7e-4, 76.7e-4, 3040e-8, 0.6)
    f_e = np.pi / (2 * 0.6**2) * np.sqrt(2.1e11 * 3040e-8 / 60.21)
    assert f_t == pytest.approx(1068, rel=1e-3)
    assert f_e == pytest.approx(1423, rel=5e-3)


@pytest.mark.parametrize("theory", ["timoshenko", "euler-bernoulli"])
@pytest.mark.verifies(
    section="modes",
    claim="rail on stiff supports: the first propagation band starts at the pinned–pinned frequency",
    reference="analytical",
    tolerance="3 % (+1.0 % measured)",
)
def test_pinned_pinned_frequency_of_rail_on_stiff_supports(theory):
    """Rail on 1e11 N/m pads over massless, rigidly supported sleepers: the lowest modes form the
    first propagation band (one mode per span), whose lower edge is the pinned-pinned frequency.
    Within 3 %: measured Timoshenko +1.0 % (4 elements per bay; +0.27 % with 8), Euler
    +0.11 %. The Timoshenko rail is 25 % below the Euler value, so the test separates the theories.
    The three lowest modes crowd at the edge (measured within +1.9 % / +0.9 %)."""
    tr = _stiff_support_track(theory)
    r = tr.rail
    E, G = tr.params.rail.youngs_modulus, tr.params.rail.shear_modulus
    if theory == "timoshenko":
        f_ref = timoshenko_pinned_pinned(E, G, 0.4, r.density, r.area, r.second_moment, 0.6)
    else:
        f_ref = np.pi / (2 * 0.6**2) * np.sqrt(tr.rail_EI / r.mass_per_length)
    f, _ = _lowest_modes(tr, k=30)
    assert f[0] == pytest.approx(f_ref, rel=0.03)
    assert f[0] >= f_ref * (1 - 1e-3)  # band edge from above (FE stiffer, finite track)
    assert f[2] < 1.03 * f_ref
    # a band of n_bays modes, then a stop band (measured frequency ratio across it 1.85-2.0)
    gaps = f[1:] / f[:-1]
    assert np.argmax(gaps) == tr.n_bays - 1 and gaps.max() > 1.5


@pytest.mark.verifies(
    section="modes",
    claim="pinned rail ends: the alternating half-sine is a mode at the pinned–pinned frequency",
    reference="analytical",
    tolerance="MAC > 0.99; frequency 3 %",
)
def test_pinned_pinned_mode_shape():
    """With pinned rail ends the alternating half-sine over every span is an exact mode: the mode
    nearest it (MAC > 0.99, measured 0.995) lies within 3 % of the Timoshenko frequency (+0.99 %)."""
    tr = _stiff_support_track("timoshenko", left_end="pinned")
    r = tr.rail
    f_ref = timoshenko_pinned_pinned(2.1e11, 8.1e10, 0.4, r.density, r.area, r.second_moment, 0.6)
    f, V = _lowest_modes(tr)
    ok = tr.rail_w_dofs >= 0
    W = np.zeros((len(tr.rail_x), V.shape[1]))
    W[ok] = V[tr.rail_w_dofs[ok]]
    target = np.sin(np.pi * tr.rail_x / 0.6)
    mac = (target @ W) ** 2 / ((target @ target) * np.sum(W**2, axis=0))
    i = np.argmax(mac)
    assert mac[i] > 0.99
    assert f[i] == pytest.approx(f_ref, rel=0.03)


# --------------------------------------------------------------------------- mesh convergence
@pytest.mark.verifies(
    section="modes",
    claim="the 25 lowest frequencies and damping ratios of the default track are mesh-converged (4 → 8 elements per bay)",
    reference="convergence",
    tolerance="0.5 % (3.3e-5 measured); damping ratio 0.005",
)
def test_mesh_convergence_of_lowest_25_frequencies():
    """Centre-point default track: doubling elements per bay (4 -> 8) and per sleeper interval
    (2 -> 4) changes the 25 lowest |lambda|/2pi by < 0.5 % (measured 3.3e-5 max).
    The damping ratios of the same modes move by < 0.005 (measured ~1e-5)."""

    def lowest(epb, eps):
        tr = TrackModel(
            parse_model(
                {
                    "track": {
                        **CENTRE_POINT,
                        "rail": {**CENTRE_POINT["rail"], "elements_per_bay": epb},
                        "sleeper": {"elements_per_segment": eps},
                    }
                }
            )
        )
        b = modal_analysis(tr, n_modes=25)
        order = np.argsort(b.frequencies)
        return tr.n_dof, b.frequencies[order], b.damping_ratios[order]

    n1, f1, z1 = lowest(4, 2)
    n2, f2, z2 = lowest(8, 4)
    assert n2 > 1.9 * n1  # the finer mesh really is finer (825 -> 1625 DOFs)
    assert len(f1) == len(f2) == 25
    assert np.abs(f2 / f1 - 1).max() < 5e-3
    assert np.abs(z2 - z1).max() < 5e-3


# --------------------------------------------------------------------------- determinism
@pytest.mark.verifies(
    section="modes", claim="two modal runs are bit-identical", reference="identity", tolerance="exact"
)
def test_modal_runs_are_bit_identical(short_model):
    """Two modal runs of the same model give identical arrays, bit for bit (ARPACK starts from a
    fixed vector; with its default random start the eigenvalues differed by ~2e-16 between runs)."""
    from railtrack.dynamics.run import simulate
    from railtrack.io.netcdf import to_dataset

    model = short_model(8)
    model["solver"] = {"n_modes": 30, "time_step": 2e-4, "start": "rest"}
    ds1, ds2 = (to_dataset(simulate(model)) for _ in range(2))
    assert set(ds1.data_vars) == set(ds2.data_vars)
    for name in ds1.data_vars:
        assert np.array_equal(ds1[name].values, ds2[name].values), name
    tr = TrackModel(parse_model(model))
    b1, b2 = modal_analysis(tr, n_modes=30), modal_analysis(tr, n_modes=30)
    assert np.array_equal(b1.lam, b2.lam) and np.array_equal(b1.phi, b2.phi)
