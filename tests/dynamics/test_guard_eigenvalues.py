"""The guards' structured eigenvalues (secular equation) against dense eigenvalues of the same matrices."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from railtrack.dynamics import guards, step_map
from railtrack.dynamics.contact import contact_law, contact_stiffness
from railtrack.dynamics.path import PathFlexibility, WheelPath
from railtrack.dynamics.solvers import ModalSolver
from railtrack.dynamics.stresses import zone_operators
from railtrack.io.modelfile import load_model
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"


def _matched(a, b):
    """Largest distance from a root of either set to the nearest of the other, relative to max |root|."""
    d = np.abs(a[:, None] - b[None, :])
    return max(d.min(1).max(), d.min(0).max()) / np.abs(b).max()


def _dense_secular(poles, res, b1, b2):
    """Eigenvalues of diag(p, conj p, J) + u w^T, J the 2 x 2 Jordan block at 0: the roots of the secular function."""
    pp = np.concatenate([poles, poles.conj()])
    aa = np.concatenate([res, res.conj()])
    n = len(pp) + 2
    D = np.zeros((n, n), complex)
    D[np.arange(n - 2), np.arange(n - 2)] = pp
    D[n - 2, n - 1] = 1.0
    u = np.concatenate([np.ones(len(pp)), [0.0, 1.0]])
    w = np.concatenate([-aa, [-b2, -b1]])
    return np.linalg.eigvals(D + np.outer(u, w))


@pytest.mark.verifies(
    section="guards",
    claim="the guards' structured (secular-equation) roots equal the dense eigenvalues of random diagonal-plus-rank-one matrices, unstable and real roots included; uncertified cases are reported",
    reference="second solver (LAPACK eigenvalues)",
    tolerance="every root within 1e-10 of max |root|; max Re to 1e-8",
)
def test_random_diagonal_plus_rank_one():
    """Random conjugate pole pairs in the left half plane, residues large enough to push roots across the
    axis and, in some cases, onto the real axis (the conjugate-symmetric iteration cannot reach those)."""
    rng = np.random.default_rng(7)
    n_unstable = n_real = n_ok = 0
    for _ in range(24):
        K = int(rng.integers(5, 60))
        poles = -rng.uniform(5, 300, K) + 1j * rng.uniform(50, 4000, K)
        res = (rng.normal(size=K) + 1j * rng.normal(size=K)) * rng.uniform(1, 200)
        b1, b2 = rng.uniform(0, 5), rng.uniform(1e3, 1e6)
        z, ok = step_map.secular_roots(poles, res[None], b1, b2)
        dense = _dense_secular(poles, res, b1, b2)
        if not ok[0]:
            continue  # reported as not certified: the guard then takes the dense eigenvalues
        n_ok += 1
        assert _matched(z[0], dense) < 1e-10
        assert z[0].real.max() == pytest.approx(dense.real.max(), rel=1e-8, abs=1e-9 * np.abs(dense).max())
        n_unstable += dense.real.max() > 0
        n_real += np.sum(np.abs(dense.imag) < 1e-8 * np.abs(dense).max()) >= 2
    assert n_ok >= 22 and n_unstable >= 10 and n_real >= 2, (n_ok, n_unstable, n_real)


@pytest.mark.verifies(
    section="guards",
    claim="coinciding poles (a double root) are not certified",
    reference="identity",
    tolerance="flagged",
)
def test_uncertified_roots_are_reported():
    """Coinciding poles make P(s) = s^2 prod(s - p) f(s) share a factor with an approximation's neighbour: a
    double pole here is a double root, whose inclusion discs overlap: reported, not guessed."""
    poles = np.array([-10.0 + 100.0j, -10.0 + 100.0j])
    z, ok = step_map.secular_roots(poles, np.array([[1.0 + 0j, 2.0 + 0j]]), 0.0, 1.0e4)
    assert not ok[0]


@pytest.fixture(scope="module")
def centre_solver():
    def build(**changes):
        m = load_model(CENTRE)
        for k, v in changes.items():
            m = set_value(m, k.replace("__", "."), v)
        model = parse_model(m)
        track = TrackModel(parse_model(model))
        path = WheelPath(track, model)
        w = model.wheel
        ops, sections = zone_operators(track, model)
        flex = PathFlexibility(track, path, ops, sections)
        info = {}
        contact = contact_law(w)
        return ModalSolver(track, path, model, contact, info, ops, [flex])

    return build


@pytest.mark.parametrize("changes", [{}, {"wheel__contact": "linear", "wheel__contact_stiffness": 1e10}])
@pytest.mark.verifies(
    section="guards",
    claim="on the centre-point track (Hertz and the stiff linear contact of the sweep) the coupled eigenvalues and the step spectral radii (at the run's step and 7.9e-4 / 8.1e-4 s around the limit) equal the dense ones, same stability decision",
    reference="second solver (dense eigenvalues, the previous method)",
    tolerance="roots 1e-12 of max |root|, growth rate 1e-9, radii 1e-12 [measured 7e-14, 3e-15]",
)
def test_centre_track_against_dense(centre_solver, changes):
    """The default model (Hertz) and the stiff contact of the stability-limit sweep: coupled eigenvalues at the
    path samples and step spectral radii at the probe steps, at the run's step and near the limit (8.0e-4 s)."""
    solver = centre_solver(**changes)
    mb, path, w = solver.basis, solver.path, solver.model.wheel
    k = contact_stiffness(w)
    samples = np.unique(np.linspace(0, len(path.x) - 1, guards.N_PATH_SAMPLES).astype(int))
    G, C = (np.array([solver.vectors(j, j + 1)[i][0] for j in samples]) for i in (0, 1))
    comp = 1.0 / k + solver.g_res[samples]
    z, ok = step_map.secular_roots(mb.lam, C * G / (2 * comp[:, None]), 0.0, 1.0 / (w.mass * comp))
    assert ok.all()  # the structured path is taken, not the fallback
    for i, mu in enumerate(step_map.coupled_eigenvalues_along(mb.lam, G, C, solver.g_res[samples], w.mass, k)):
        dense = step_map.coupled_eigenvalues(mb.lam, G[i], C[i], solver.g_res[samples[i]], w.mass, k)
        assert _matched(mu, dense) < 1e-12
        assert mu.real.max() == pytest.approx(dense.real.max(), rel=1e-9)
    steps = guards._probe_steps(path, solver.track.spacing)
    G, C = (np.array([solver.vectors(j, j + 1)[i][0] for j in steps]) for i in (0, 1))
    for h in (path.dt, 2e-4, 7.9e-4, 8.1e-4):
        rho = step_map.step_spectral_radii(mb.lam, G, C, solver.g_res[steps], w.mass, k, h)
        dense = [
            step_map.spectral_radius(
                step_map.exponential_step_matrix(mb.lam, G[i], C[i], solver.g_res[j], w.mass, k, h)
            )
            for i, j in enumerate(steps)
        ]
        np.testing.assert_allclose(rho, dense, rtol=1e-12)
        assert (rho.max() > 1 + guards.STABILITY_TOLERANCE) == (max(dense) > 1 + guards.STABILITY_TOLERANCE)
    assert math.isfinite(rho.max())
