"""Rigid contact: the growth above about 140 mode pairs is the formulation's, not the track's.

A passive track (M, C, K symmetric, positive (semi)definite) with a wheel mass rigidly attached at the
contact cannot gain energy: every eigenvalue of the full finite-element model with the wheel attached
has Re <= 0. The modal formulation (kept complex modes + their static residual flexibility) attached
rigidly to the same wheel at the same positions has growing eigenvalues: the static residual does not
stand for the truncated modes near the top of the kept band. So the guard refuses those runs.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la

from railtrack.dynamics import guards
from railtrack.dynamics.contact import contact_law
from railtrack.dynamics.path import PathFlexibility, WheelPath
from railtrack.dynamics.run import simulate
from railtrack.dynamics.solvers import ModalSolver
from railtrack.dynamics.stresses import zone_operators
from railtrack.io.modelfile import read_yaml
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

CENTRE = Path(__file__).parents[2] / "config" / "models" / "centre_point.yaml"
SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10, "contact": "rigid"},
    "solver": {"n_modes": 30, "start": "rest"},
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def _modal_solver(model):
    model = parse_model(model)
    track = TrackModel(model)
    path = WheelPath(track, model)
    ops, sections = zone_operators(track, model)
    flex = PathFlexibility(track, path, ops, sections)
    return ModalSolver(track, path, model, contact_law(model.wheel), {}, ops, [flex])


@pytest.mark.verifies(
    section="guards",
    claim="the rigid-contact growth is the formulation's: the full FE track with the wheel attached rigidly has every eigenvalue Re ≤ 0 where the modal formulation grows; the guard refuses it (centre point: 116 pairs pass, 170 refused)",
    reference="dense eigenvalues of the full model (energy argument)",
    tolerance="Re ≤ 1e-9 |μ|max; growth > 10 1/s",
)
def test_full_track_with_a_rigidly_attached_wheel_is_stable_where_the_modal_formulation_grows():
    solver = _modal_solver(SMALL)
    track, path, mb, mass = solver.track, solver.path, solver.basis, solver.model.wheel.mass
    steps = np.array([len(path.x) // 3, len(path.x) // 2])
    M, C, K = (A.toarray() for A in (track.M, track.C, track.K))
    n = track.n_dof
    for j in steps:
        e = np.zeros(n)
        e[path.dofs[j]] = path.N[j]  # the wheel at the contact point: x_a = e . u
        Minv = la.inv(M + mass * np.outer(e, e))  # symmetric positive definite
        mu = la.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]]), check_finite=False)
        assert mu.real.max() < 1e-9 * np.abs(mu).max()  # physical: no growth anywhere (round-off aside)
    G = np.array([solver.vectors(j, j + 1)[0][0] for j in steps])
    Cv = np.array([solver.vectors(j, j + 1)[1][0] for j in steps])
    growth = [
        float(mu[np.abs(mu) > 0].real.max())
        for mu in guards.coupled_eigenvalues_along(mb.lam, G, Cv, solver.g_res[steps], mass, math.inf)
    ]
    assert max(growth) > 10.0  # the formulation grows at those positions (tens to hundreds of 1/s)


def test_rigid_contact_outside_its_band_is_refused_with_the_reason():
    with pytest.raises(guards.NumericalGuardError, match="truncated formulation, not the track"):
        simulate(SMALL, steps=1)


@pytest.mark.parametrize("pairs, refused", [(116, False), (170, True)])
def test_centre_point_rigid_band(pairs, refused):
    """The issue's cases: 116 pairs clean, 170 pairs rang at about 1.6 kHz (the growing root: 1485 Hz)."""
    m = copy.deepcopy(read_yaml(CENTRE))
    m["wheel"]["contact"] = "rigid"
    m["solver"]["n_modes"] = pairs
    if refused:
        with pytest.raises(guards.NumericalGuardError, match=r"near 14\d\d Hz growing"):
            simulate(m, steps=1)
    else:
        simulate(m, steps=1)
