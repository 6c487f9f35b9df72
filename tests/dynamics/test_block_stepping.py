"""The block-stepped exponential integrator against the step-by-step recurrence it replaces.

``step_by_step`` below is the previous per-step loop of ``ModalSolver._exponential`` (kept only
here, as the reference): every step z_{k+1} = E z_k + A0_k F_k + A1_{k+1} F_{k+1}, with the
contact force from the rail deflection c_{k+1} . (E z_k + A0_k F_k) and the wheel's trapezoidal
predictor/corrector. Both run through ``simulate`` on short tracks, so the stresses and the rail
displacement come from the same output recovery. The two orders of summation differ in
round-off only: measured 1e-15 to 3e-14 of each history's largest magnitude; asserted 1e-12.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from short_tracks import LOSS_OF_CONTACT, with_settings

from railtrack.dynamics.guards import RailtrackAccuracyWarning
from railtrack.dynamics.path import WheelPath, chunks, contact_vectors, on_path, path_interpolation
from railtrack.dynamics.run import simulate
from railtrack.dynamics.solvers import ModalSolver, TrapezoidalWheel, track_modes
from railtrack.runtime.progress import Progress

RTOL = 1e-12
HISTORIES = (
    "contact_force",
    "wheel_displacement",
    "rail_displacement",
    "sigma_rail_seat",
    "sigma_sleeper_centre",
    "sigma_rail",
)


def step_by_step(self):
    """The previous ``ModalSolver._exponential``: one Python step at a time (the reference)."""
    mb, path, w = self.basis, self.path, self.model.wheel
    h = path.dt
    lam = mb.lam
    E = np.exp(lam * h)
    I0 = (E - 1.0) / lam
    I1 = (E - 1.0 - lam * h) / (lam * lam * h)
    F0, Ma = w.static_load, w.mass
    load = F0 * path.load_factor
    wheel = TrapezoidalWheel(Ma, load, h)
    n = len(path)
    z, x, v = self._initial(F0)
    f = load[0]
    tick = Progress(n - 1, "modal solver")
    g_res, solve, r = self.g_res, self.contact.solve, path.r
    x_a, F = self.x_a, self.F
    x_a[0], F[0] = x, f
    for c0, c1 in chunks(n, self.chunk):
        s0 = max(c0 - 1, 0)
        g, c, d = self.vectors(s0, c1)
        A0 = (I0 - I1)[None, :] * g
        A1 = I1[None, :] * g
        alpha = np.einsum("kr,kr->k", c, A1).real
        Z = np.empty((c1 - s0, len(lam)), complex)
        Z[0] = z
        o = s0
        if self.accel_form:
            gain = 1.0 + Ma * (np.einsum("kr,kr->k", d, A1) + np.einsum("kr,kr->k", c, lam * g)).real
            for k in range(max(c0, 1) - 1, c1 - 1):
                j = k - o
                zE = E * z + A0[j] * f
                f = (load[k + 1] - Ma * (d[j + 1] @ zE).real) / gain[j + 1]
                z = zE + A1[j + 1] * f
                Z[j + 1], F[k + 1] = z, f
            x_a[s0:c1] = np.einsum("kr,kr->k", Z, c).real
        else:
            for k in range(max(c0, 1) - 1, c1 - 1):
                j = k - o
                zE = E * z + A0[j] * f
                x_pred = wheel.predict(k, x, v, f)
                f_new = solve(x_pred - (c[j + 1] @ zE).real - r[k + 1], wheel.beta + alpha[j + 1], g_res[k + 1], f)
                z = zE + A1[j + 1] * f_new
                x, v = wheel.update(k, x, v, f, f_new)
                f = f_new
                Z[j + 1], x_a[k + 1], F[k + 1] = z, x, f
        self._outputs(s0, c1, Z, c, g)
    tick.close()


def short_track(**settings):
    """A 12-bay track, wheel over bays 3..7 (1470 steps), 20 mode pairs, starting at rest, a 0.1 mm dip."""
    m = {
        "track": {"n_bays": 12},
        "irregularity": {"kind": "sinusoidal", "amplitude": 1e-4, "wavelength": 0.5, "start": 2.0},
        "wheel": {"entry_bay": 3, "exit_bay": 7},
        "evaluation": {"first_sleeper": 5, "last_sleeper": 7},
        "solver": {"start": "rest", "n_modes": 20, "time_step": 4.9e-5},  # 1470 steps
    }
    return with_settings(m, settings)


def run(model, monkeypatch, exponential=None, **solver_attrs):
    """simulate(model) with ModalSolver attributes replaced (block length, chunk size, the loop)."""
    with monkeypatch.context() as mp:
        for name, value in solver_attrs.items():
            mp.setattr(ModalSolver, name, value)
        if exponential is not None:
            mp.setattr(ModalSolver, "_exponential", exponential)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RailtrackAccuracyWarning)  # no residual terms: truncation bias
            return simulate(model)


def assert_same_histories(a, b, rtol=RTOL):
    for key in HISTORIES:
        x, y = getattr(a, key), getattr(b, key)
        if x is None:
            assert y is None
            continue
        scale = np.abs(x).max()
        assert scale > 0.0, key
        assert np.abs(y - x).max() <= rtol * scale, (key, np.abs(y - x).max() / scale)


CONTACTS = {
    "hertz-residual": {},
    "hertz": {"solver__residual": False},
    "linear-residual": {"wheel__contact": "linear", "wheel__contact_stiffness": 1.5e9},
    "linear": {"wheel__contact": "linear", "wheel__contact_stiffness": 1.5e9, "solver__residual": False},
    # the paper's eq. 6: rigid constraint, Euler-Bernoulli rail, no residual terms (acceleration form)
    "rigid-eq6": {
        "wheel__contact": "rigid",
        "track__rail__theory": "euler-bernoulli",
        "solver__residual": False,
        "irregularity__kind": "none",  # a rigid contact cannot follow the dip
    },
}


@pytest.mark.parametrize("contact", list(CONTACTS))
@pytest.mark.verifies(
    section="interaction",
    claim="the exponential integrator stepped in blocks reproduces the step-by-step recurrence: Hertz and linear contact with and without the residual terms, the rigid eq. (6); blocks of 11 in chunks of 64 steps and the default 32 in one chunk (neither divides the 1470 steps); the same info keys",
    reference="previous method (the per-step loop, kept in the test)",
    tolerance="1e-12 of each history's maximum (6e-15 to 3e-14 measured)",
)
def test_block_integrator_matches_step_by_step(contact, monkeypatch):
    """Blocks of 11 steps in chunks of 64 (neither divides the other nor the step count), and the
    default block length in one chunk, reproduce the per-step loop to round-off."""
    model = short_track(**CONTACTS[contact])
    ref = run(model, monkeypatch, exponential=step_by_step)
    assert ref.info["n_steps"] % 11 and ref.info["n_steps"] % ModalSolver.BLOCK_STEPS
    assert np.ptp(ref.contact_force) > 0.01 * ref.contact_force.max()  # a dynamic history, not a constant
    blocked = run(model, monkeypatch, BLOCK_STEPS=11, CHUNK_BYTES=1)  # chunk = 64 steps (the minimum)
    assert_same_histories(ref, blocked)
    assert_same_histories(ref, run(model, monkeypatch))
    assert blocked.info.keys() == ref.info.keys()


@pytest.mark.verifies(
    section="interaction",
    claim="the same with Hertz contact lost and regained inside blocks",
    reference="previous method",
    tolerance="1e-12; the same loss intervals",
)
def test_block_integrator_with_loss_of_contact(monkeypatch):
    """Hertz contact lost and regained five times (stiff, wide supports at 200 km/h): the contact
    solve switches to F = 0 and back inside blocks; 60 mode pairs with the residual terms."""
    # the short track's dip (x = 2 m) lies before this wheel path (x = 3..12 m on 1.5 m bays): no irregularity
    model = short_track(**LOSS_OF_CONTACT, irregularity__kind="none")
    ref = run(model, monkeypatch, exponential=step_by_step)
    assert ref.info["contact_loss_steps"] > 0
    blocked = run(model, monkeypatch, BLOCK_STEPS=13)
    assert_same_histories(ref, blocked)
    assert blocked.info["contact_loss_intervals"] == ref.info["contact_loss_intervals"]


@pytest.mark.verifies(
    section="interaction",
    claim="the block length keeps the modulus of E^-p within exp(230) for strongly damped modes; one-step blocks give the same histories",
    reference="analytical bound; previous method",
    tolerance="exact; 1e-12",
)
def test_block_length_bounds_the_powers_of_strongly_damped_modes(monkeypatch):
    """The block length keeps |E|^-(B-1) <= exp(BLOCK_DECAY); with a small BLOCK_DECAY the blocks
    of the short track shrink (here to single steps) and the result is unchanged."""
    lam = np.array([-2.0e6 + 1.0e3j, -10.0 + 600.0j])
    h = 5e-5  # the first mode decays by exp(-100) per step
    B = ModalSolver.block_length(ModalSolver, lam, h)
    assert B == 3  # 1 + int(230 / 100)
    assert np.abs(np.exp(-lam * h * (B - 1))).max() <= np.exp(ModalSolver.BLOCK_DECAY)
    assert np.abs(np.exp(-lam * h * B)).max() > np.exp(ModalSolver.BLOCK_DECAY)
    assert ModalSolver.block_length(ModalSolver, lam[1:], h) == ModalSolver.BLOCK_STEPS

    model = short_track()
    ref = run(model, monkeypatch, exponential=step_by_step)
    seen = []
    original = ModalSolver.block_length

    def spy(self, lam, h):
        seen.append(original(self, lam, h))
        return seen[-1]

    monkeypatch.setattr(ModalSolver, "block_length", spy)
    small = run(model, monkeypatch, BLOCK_DECAY=1e-9)  # any damping at all: one-step blocks
    assert set(seen) == {1}  # the run and its second solution at twice the step (railtrack.dynamics.accuracy)
    assert_same_histories(ref, small)


@pytest.mark.verifies(
    section="interaction",
    claim="the wheel's block kernels are the trapezoidal rule applied step by step (update and predictor)",
    reference="second implementation",
    tolerance="1e-14 (x), 1e-13 (v)",
)
def test_wheel_block_kernels_are_the_trapezoidal_rule():
    """x and v after 1..n steps from the block kernels equal TrapezoidalWheel.update applied step by step."""
    rng = np.random.default_rng(3)
    n, h, mass = 9, 5e-5, 1925.0
    load = 9.9e4 * (1.0 + 0.1 * rng.standard_normal(n + 1))
    F = 9.9e4 * (1.0 + 0.3 * rng.standard_normal(n + 1))
    wheel = TrapezoidalWheel(mass, load, h)
    x, v = 1.2e-3, 4e-3
    T, V = TrapezoidalWheel.block_kernels(n)
    a = (load - F) / mass
    xs = x + h * np.arange(1, n + 1) * v + 0.25 * h * h * (T @ a)
    vs = v + 0.5 * h * (V @ a)
    for i in range(n):
        x, v = wheel.update(i, x, v, F[i], F[i + 1])
        assert xs[i] == pytest.approx(x, rel=1e-14, abs=0.0)
        assert vs[i] == pytest.approx(v, rel=1e-13, abs=0.0)
        # the predictor is the update without the new force: x_pred = x_(k+1) + h^2/(4 M) F_(k+1)
        assert wheel.predict(i, *([1.2e-3, 4e-3] if i == 0 else [xs[i - 1], vs[i - 1]]), F[i]) == pytest.approx(
            xs[i] + wheel.beta * F[i + 1], rel=1e-14, abs=0.0
        )


@pytest.mark.verifies(
    section="interaction",
    claim="the sparse interpolation of the mode shapes along the path is the four-DOF sum of the gathered shapes; the contact vectors g, c are unchanged",
    reference="previous dense method",
    tolerance="1e-14 of the maximum",
)
def test_path_interpolation_is_the_gathered_sum():
    """N^T phi (and N'^T phi) at every step from the sparse interpolation equal the sum over the
    four element DOFs of the gathered mode shapes (the previous dense (m, 4, r) formation)."""
    rng = np.random.default_rng(5)
    n_dof, r, m = 40, 7, 25
    phi = np.asfortranarray(rng.standard_normal((n_dof, r)) + 1j * rng.standard_normal((n_dof, r)))
    first = rng.integers(0, n_dof - 4, size=m)
    dofs = first[:, None] + np.arange(4)[None, :]
    N, dN = rng.standard_normal((m, 4)), rng.standard_normal((m, 4))
    used, matrices = path_interpolation(dofs, N, dN)
    assert set(used) == set(dofs.ravel())
    for S, values in zip(matrices, (N, dN)):
        want = np.einsum("ki,kir->kr", values, phi[dofs])
        np.testing.assert_allclose(on_path(S, phi[used]), want, rtol=0, atol=1e-14 * np.abs(want).max())


@pytest.mark.verifies(
    section="interaction",
    claim="the sparse interpolation of the mode shapes along the path is the four-DOF sum of the gathered shapes; the contact vectors g, c are unchanged",
    reference="previous dense method",
    tolerance="1e-14 of the maximum",
)
def test_contact_vectors_unchanged_by_the_sparse_formation():
    """contact_vectors on a real track (phi scaled on the path's DOFs, then interpolated) equals
    g = N^T phi / a and c = N^T phi w formed densely, step by step."""
    from railtrack.model.typed import parse_model
    from railtrack.track.assembly import TrackModel

    model = parse_model(short_track())
    track = TrackModel(parse_model(model))
    path = WheelPath(track, model)
    mb = track_modes(track, model, {})
    g, c = contact_vectors(mb, path, 100, 400)
    C_raw = np.einsum("ki,kir->kr", path.N[100:400], mb.phi[path.dofs[100:400]])
    for got, want in ((g, C_raw / mb.a), (c, C_raw * mb.weight)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-14 * np.abs(want).max())
