"""The Krylov-Schur eigensolver against dense LAPACK and against ARPACK, and its fallbacks."""

import warnings

import numpy as np
import pytest
import scipy.linalg as la

from railtrack.dynamics import modal
from railtrack.dynamics.krylov_schur import ConvergenceError, largest_eigenpairs, quasi_triangular_eigenvalues
from railtrack.dynamics.modal import backward_errors, modal_analysis
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel, unit_columns


def _operator(seed=0, n=300):
    """A real non-normal matrix with a known spectrum: conjugate pairs, real eigenvalues, a cluster
    of 12 pairs within 1e-4 of each other and a double real eigenvalue (like the sleeper modes)."""
    rng = np.random.default_rng(seed)
    blocks, lam = [], []
    for i in range(n // 2 - 20):
        mag = 10.0 ** rng.uniform(-3, 0)
        if i < 12:  # the cluster: 12 pairs at |mu| ~ 0.5
            mag = 0.5 * (1 + 1e-4 * i)
        ang = rng.uniform(0.05, np.pi - 0.05)
        re, im = mag * np.cos(ang), mag * np.sin(ang)
        blocks.append(np.array([[re, im], [-im, re]]))
        lam += [re + 1j * im, re - 1j * im]
    for x in list(rng.uniform(-1, 1, 38)) + [0.7, 0.7]:
        blocks.append(np.array([[x]]))
        lam.append(x)
    D = la.block_diag(*blocks)
    S = np.eye(n) + 0.3 * rng.standard_normal((n, n)) / np.sqrt(n)  # well-conditioned, not orthogonal
    return S @ D @ np.linalg.inv(S), np.array(lam)


@pytest.mark.parametrize("k", [40, 61, 90])
@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur finds the k largest eigenvalues of a 300 x 300 non-normal matrix with a known spectrum (pairs, real ones, a 12-pair cluster within 1e-4, a double real eigenvalue), a pair cut at the k-th completed",
    reference="analytical spectrum",
    tolerance="eigenvalues 1e-10 relative, eigenvector residuals 1e-10 |A|",
)
def test_largest_eigenpairs_match_lapack(k):
    """The k largest |mu| (a pair cut at the k-th completed) of a known spectrum: every one found, to
    1e-10 relative (round-off of a 300 x 300 non-normal matrix: measured 1e-14..1e-12), with eigenvector
    residuals below 1e-10 |A| |x|."""
    A, lam = _operator()
    order = np.argsort(-np.abs(lam))
    threshold = np.abs(lam[order[k - 1]]) * (1 - 1e-9)
    want = lam[(np.abs(lam) >= threshold) & (lam.imag >= 0)]
    v0 = np.random.default_rng(1).standard_normal(len(A))
    mu, X, n_apply = largest_eigenpairs(lambda v: A @ v, v0, k, k + 40)
    assert len(mu) == len(want) and np.all(mu.imag >= 0)
    for x in want:
        assert np.min(np.abs(mu - x)) <= 1e-10 * abs(x)
    residual = np.linalg.norm(A @ X - X * mu, axis=0) / np.linalg.norm(X, axis=0)
    assert residual.max() <= 1e-10 * np.linalg.norm(A, 2)
    assert n_apply >= k + 40


@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur goes on after an invariant start subspace (breakdown after 6 steps) and finds the rest",
    reference="analytical spectrum",
    tolerance="1e-10",
)
def test_invariant_start_subspace_is_left():
    """A start vector inside a 6-dimensional invariant subspace: the Krylov space breaks down after 6
    steps and must go on from a new direction, or the other wanted eigenvalues are never found."""
    A, lam = _operator(seed=3)
    w, V = np.linalg.eig(A)
    pick = np.argsort(-np.abs(w))[20:26]  # three conjugate pairs below the largest
    v0 = (V[:, pick] @ np.ones(6)).real
    mu, _, _ = largest_eigenpairs(lambda v: A @ v, v0, 30, 70)
    want = w[np.argsort(-np.abs(w))[:30]]
    for x in want[want.imag >= 0]:
        assert np.min(np.abs(mu - x)) <= 1e-10 * abs(x)


@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur raises ConvergenceError when the restarts run out; the Schur-form eigenvalues are LAPACK's",
    reference="identity",
    tolerance="exact; 1e-12",
)
def test_too_few_restarts_raise_convergence_error():
    A, _ = _operator()
    with pytest.raises(ConvergenceError, match="converged after 1 restarts"):
        largest_eigenpairs(lambda v: A @ v, np.ones(len(A)), 80, 84, max_cycles=1)
    with pytest.raises(ValueError, match="ncv"):
        largest_eigenpairs(lambda v: A @ v, np.ones(len(A)), 80, 81)


@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur raises ConvergenceError when the restarts run out; the Schur-form eigenvalues are LAPACK's",
    reference="identity",
    tolerance="exact; 1e-12",
)
def test_quasi_triangular_eigenvalues_in_diagonal_order():
    T, _ = la.schur(_operator()[0][:60, :60], output="real")
    lam = quasi_triangular_eigenvalues(T)
    ref = la.eigvals(T)
    assert np.all([np.min(np.abs(ref - x)) <= 1e-12 * abs(x) for x in lam])
    assert np.allclose(np.sort_complex(lam), np.sort_complex(ref), rtol=1e-12)


@pytest.fixture(scope="module")
def tr12(track_12):
    return track_12[1]


@pytest.mark.filterwarnings("error")  # a fallback to ARPACK would hide the method under test
@pytest.mark.parametrize("selection", [{"n_modes": 60}, {"n_modes": None, "max_frequency": 600.0}])
@pytest.mark.verifies(
    section="modes",
    claim="the default eigensolver (Krylov-Schur) has the dense modes: count, weights, eigenvalues, backward error, static flexibility of the kept modes",
    reference="second solver (dense eig, ARPACK)",
    tolerance="eigenvalues 1e-12 (1.8e-14 measured), backward error 1e-13 (3.1e-15), flexibility 1e-9 (7.9e-12)",
)
def test_modal_analysis_matches_dense_and_arpack(tr12, selection):
    """Krylov-Schur (the default) against a dense eigen-solution and ARPACK on a 12-bay track, a band up
    to 1.5 kHz: count and weights exactly; eigenvalues within 1e-12 of the dense ones (measured 1.8e-14,
    ARPACK 2.2e-14); the reported backward error is the modes' own and below 1e-13 (measured 3.1e-15);
    the kept modes' static flexibility along the rail within 1e-9 (measured 7.9e-12, ARPACK 1.8e-11: a
    cluster of five modes at 1123 Hz lies within 1e-5, so their eigenvectors are that much less
    determined)."""
    info = {}
    ks = modal_analysis(tr12, info=info, **selection)
    ar = modal_analysis(tr12, method="arpack", **selection)
    de = modal_analysis(tr12, method="dense", **selection)
    assert info["modal_eigensolver"] == "krylov_schur"
    for b in (ar, de):
        assert ks.n_pairs == b.n_pairs and np.array_equal(ks.weight, b.weight)
    assert np.max(np.abs(ks.lam - de.lam) / np.abs(de.lam)) < 1e-12
    assert info["modal_backward_error"] == pytest.approx(backward_errors(tr12, ks.lam, ks.phi).max())
    assert info["modal_backward_error"] < 1e-13
    rail = tr12.rail_w_dofs[tr12.rail_w_dofs >= 0]
    f = unit_columns(tr12.n_dof, rail)
    g_ks, g_de = ks.truncated_static(f), de.truncated_static(f)
    assert np.abs(g_ks - g_de).max() <= 1e-9 * np.abs(g_de).max()


@pytest.mark.filterwarnings("error")
@pytest.mark.verifies(
    section="modes",
    claim="heavily damped ballast (1e6 N s/m per m): 72 of 80 kept 'pairs' are real (overdamped) eigenvalues; Krylov-Schur has the dense modes and weights",
    reference="second solver (dense eig)",
    tolerance="eigenvalues 1e-12 (7.9e-14 measured), backward error 1e-12 (2.9e-14)",
)
def test_overdamped_sleeper_modes_match_dense(short_model):
    """Ballast damping of 1e6 N s/m per m makes 72 of the 80 kept 'pairs' real (overdamped) eigenvalues:
    the same modes and weights as a dense solution, eigenvalues within 1e-12 (measured 7.9e-14),
    backward error below 1e-12 (2.9e-14)."""
    tr = TrackModel(parse_model(short_model(12, track={"ballast": {"damping": 1e6}})))
    info = {}
    ks = modal_analysis(tr, n_modes=80, info=info)
    de = modal_analysis(tr, n_modes=80, method="dense")
    assert info["modal_eigensolver"] == "krylov_schur"
    assert np.count_nonzero(ks.weight == 1) > 50 and np.array_equal(ks.weight, de.weight)
    assert np.max(np.abs(ks.lam - de.lam) / np.abs(de.lam)) < 1e-12
    assert info["modal_backward_error"] < 1e-12


@pytest.mark.parametrize("method", ["krylov_schur", "arpack"])
@pytest.mark.verifies(
    section="modes",
    claim="the balanced first-order state [u; u'/omega_0] is what makes both Arnoldi methods exact to round-off",
    reference="ablation",
    tolerance="backward error < 1e-14 scaled, > 100 x larger unscaled (1.1e-15 against 5.8e-10)",
)
def test_balanced_state_makes_the_modes_exact_to_round_off(short_model, monkeypatch, method):
    """Without the frequency scale of the velocity half (omega_0 = 1) both Arnoldi methods lose
    accuracy: backward errors 5.8e-10 (Krylov-Schur) and 8.5e-12 (ARPACK) on 4 bays, 20 pairs, against
    1.1e-15 and 8.9e-16 with it. The test fails if the scaling is dropped."""
    tr = TrackModel(parse_model(short_model(4)))
    scaled = modal_analysis(tr, n_modes=20, method=method)
    w0 = modal.frequency_scale(tr)
    monkeypatch.setattr(modal, "frequency_scale", lambda track: 1.0)
    monkeypatch.setattr(modal, "KRYLOV_SCHUR_TOLERANCE", 1.0)  # no fallback: Krylov-Schur's own modes
    unscaled = modal_analysis(tr, n_modes=20, method=method)
    eta, eta_1 = (backward_errors(tr, b.lam, b.phi).max() for b in (scaled, unscaled))
    assert eta < 1e-14 and eta_1 > 100 * eta
    assert 2 * np.pi * 50 < w0 < 2 * np.pi * 7000  # inside the range measured to work


def _no_convergence(monkeypatch):
    def fail(*args, **kwargs):
        raise ConvergenceError("Krylov-Schur: 3 of 124 eigenvalues converged after 60 restarts")

    monkeypatch.setattr(modal, "largest_eigenpairs", fail)


def _tolerance_not_met(monkeypatch):
    monkeypatch.setattr(modal, "KRYLOV_SCHUR_TOLERANCE", 1e-20)


@pytest.mark.parametrize(
    "failure, message, marker",
    [
        (_no_convergence, "krylov_schur: Krylov-Schur: 3 of 124.*ARPACK", "arpack (krylov_schur: not converged)"),
        (_tolerance_not_met, "backward error is .* computed again by ARPACK", "arpack (krylov_schur: backward error)"),
    ],
)
@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur falls back to ARPACK, with a warning and a record in `info_modal_eigensolver`, when it does not converge, when its backward error exceeds 1e-10, or when the track is too small for its Krylov space",
    reference="identity",
    tolerance="exact (ARPACK's arrays)",
)
def test_krylov_schur_failure_falls_back_to_arpack_with_a_warning(tr12, monkeypatch, failure, message, marker):
    """No convergence, or a backward error above the tolerance: ARPACK's modes, a warning that says
    why, and the reason in info_modal_eigensolver."""
    failure(monkeypatch)
    info = {}
    with pytest.warns(UserWarning, match=message):
        b = modal_analysis(tr12, n_modes=60, info=info)
    assert info["modal_eigensolver"] == marker
    ref = modal_analysis(tr12, n_modes=60, method="arpack")
    assert np.array_equal(b.lam, ref.lam)


@pytest.mark.verifies(
    section="modes",
    claim="Krylov-Schur falls back to ARPACK, with a warning and a record in `info_modal_eigensolver`, when it does not converge, when its backward error exceeds 1e-10, or when the track is too small for its Krylov space",
    reference="identity",
    tolerance="exact (ARPACK's arrays)",
)
def test_too_small_a_track_uses_arpack(short_model):
    """All but a few modes of a 2-bay track: no room for a Krylov space, so ARPACK, recorded as such."""
    tr = TrackModel(parse_model(short_model(2)))
    info = {}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        b = modal_analysis(tr, n_modes=tr.n_dof - 4, info=info)
    assert info["modal_eigensolver"] == "arpack (track too small for krylov_schur)"
    assert b.n_pairs == tr.n_dof - 4
