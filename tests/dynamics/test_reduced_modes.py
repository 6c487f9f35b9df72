"""The reduced eigensolver (Rayleigh-Ritz on undamped modes plus their damping correction) against
ARPACK, and the backward error that bounds it."""

import warnings

import numpy as np
import pytest

from railtrack.dynamics import modal
from railtrack.dynamics.modal import backward_errors, modal_analysis
from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima


def _match(lam, ref):
    """Relative distance from each lam to the nearest of ref."""
    return np.array([np.min(np.abs(ref - x)) / abs(x) for x in lam])


@pytest.mark.verifies(
    section="modes",
    claim="the backward error is round-off for ARPACK's modes and bounds a perturbed eigenvalue",
    reference="identity; first-order bound",
    tolerance="1e-10 (5e-17..4e-16 measured); <= 2 delta",
)
def test_backward_error_of_exact_and_of_perturbed_modes(track_12):
    """ARPACK's modes satisfy the quadratic eigenproblem to round-off (eta <= 1e-10, measured 5e-17 ..
    4e-16); a relative eigenvalue error delta shows as at most 2 delta (first-order bound: the residual
    grows by delta (2 lam^2 M + lam C) phi) and as at least 1e2 x the round-off."""
    _, tr = track_12
    b = modal_analysis(tr, n_modes=40, method="arpack")
    eta = backward_errors(tr, b.lam, b.phi)
    assert eta.max() < 1e-10
    delta = 1e-6
    eta_p = backward_errors(tr, b.lam * (1 + delta), b.phi)
    assert np.all(eta_p <= 2 * delta)
    assert np.all(eta_p > 1e2 * np.maximum(eta, 1e-14))


@pytest.mark.filterwarnings("error")  # no fallback to ARPACK here: the reduced modes themselves are checked
@pytest.mark.parametrize("selection", [{"n_modes": 24}, {"n_modes": None, "max_frequency": 400.0}])
@pytest.mark.verifies(
    section="modes",
    claim="the reduced eigensolver finds ARPACK's modes (count, weights) for n_modes and max_frequency",
    reference="second solver",
    tolerance="eigenvalues within 10 x the reported backward error (<= 1e-5)",
)
def test_reduced_modes_match_arpack(track_12, selection):
    """Same modes as ARPACK (count, weights), eigenvalues within 10 x the reported backward error
    (measured: relative eigenvalue error ~ eta), eta within the tolerance."""
    _, tr = track_12
    info = {}
    ref = modal_analysis(tr, method="arpack", **selection)
    red = modal_analysis(tr, method="reduced", info=info, **selection)
    eta = info["modal_backward_error"]
    assert 0 < eta <= modal.REDUCED_TOLERANCE and info["modal_eigensolver"] == "reduced"
    assert eta == pytest.approx(backward_errors(tr, red.lam, red.phi).max())
    assert red.n_pairs == ref.n_pairs and np.array_equal(red.weight, ref.weight)
    assert _match(red.lam, ref.lam).max() < 10 * eta
    assert _match(ref.lam, red.lam).max() < 10 * eta


@pytest.mark.verifies(
    section="modes",
    claim="a run with the reduced eigensolver has ARPACK's maxima",
    reference="second solver",
    tolerance="1e-4 (2e-6..5e-5 measured on 25-100 bays)",
)
def test_reduced_eigensolver_maxima_match_arpack(track_12):
    """A whole run with solver.eigensolver = reduced: maxima within 1e-4 of the ARPACK run's
    (measured 2e-6 .. 5e-5 on 25-100 bays), far inside the 0.5 % modal-against-direct tolerance."""
    model, _ = track_12
    model = {**model, "solver": {"max_frequency": 400.0, "time_step": 2e-4, "start": "rest"}}
    ref = simulate(model)
    red = simulate({**model, "solver": {**model["solver"], "eigensolver": "reduced"}})
    assert red.info["modal_backward_error"] <= modal.REDUCED_TOLERANCE
    assert ref.info["modal_backward_error"] < 1e-10
    a, b = maxima(ref), maxima(red)
    for name in a:
        assert b[name]["value"] == pytest.approx(a[name]["value"], rel=1e-4), name


@pytest.mark.verifies(
    section="modes",
    claim="the reduced eigensolver falls back to the default (Krylov-Schur), with a warning, when it cannot meet its tolerance",
    reference="identity",
    tolerance="exact (Krylov-Schur's arrays)",
)
def test_reduced_eigensolver_falls_back_to_krylov_schur_with_a_warning(track_12, monkeypatch):
    """A backward error above the tolerance with every basis size: the default (Krylov-Schur) modes,
    and a warning that says so (no silently inaccurate modes)."""
    _, tr = track_12
    monkeypatch.setattr(modal, "REDUCED_TOLERANCE", 1e-14)
    info = {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        b = modal_analysis(tr, n_modes=40, method="reduced", info=info)
    assert any("eigensolver = reduced" in str(w.message) and "Krylov-Schur" in str(w.message) for w in caught)
    assert info["modal_eigensolver"] == "krylov_schur (reduced did not meet its tolerance)"
    assert "modal_undamped_modes" not in info
    ref = modal_analysis(tr, n_modes=40)
    assert np.array_equal(b.lam, ref.lam) and np.array_equal(b.phi, ref.phi)
