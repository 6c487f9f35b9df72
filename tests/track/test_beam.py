"""Timoshenko IIE beam element against closed-form beam theory.

Sign convention of :mod:`railtrack.track.beam`: w positive downwards (with the load), psi the
section rotation (dw/dx for Euler-Bernoulli), DOFs [w1, psi1, w2, psi2].
"""

import numpy as np
import pytest
import scipy.linalg as la

from railtrack.track.beam import closed_form_stiffness, element_matrices, shape_functions, shear_parameter

# A rail-like section (UIC60-ish, kappa = 0.4) where shear matters, and a sleeper-like one.
E, G, KAPPA = 2.1e11, 8.1e10, 0.4
AREA, I2 = 76.7e-4, 3040e-8
RHO = 7850.0
EI, KGA = E * I2, KAPPA * G * AREA
RHOA, RHOI = RHO * AREA, RHO * I2

# The element is built by 5-point Gauss quadrature of polynomials of degree <= 6: the result
# must equal the closed form to round-off (1e-12 relative leaves room for summation order).
ROUNDOFF = 1e-12


def _assemble(n_el, length, EI=EI, kGA=KGA, rhoA=RHOA, rhoI=RHOI):
    le = length / n_el
    K = np.zeros((2 * n_el + 2,) * 2)
    M = np.zeros_like(K)
    Ke, Me, _, _ = element_matrices(le, EI, kGA, rhoA, rhoI)
    for e in range(n_el):
        d = slice(2 * e, 2 * e + 4)
        K[d, d] += Ke
        M[d, d] += Me
    return K, M, le


@pytest.mark.parametrize("length", [0.05, 0.125, 0.6])
@pytest.mark.parametrize("kGA", [KGA, np.inf])
@pytest.mark.verifies(
    section="beam",
    claim="Timoshenko element stiffness by 5-point Gauss quadrature equals its closed form, symmetric",
    reference="analytical",
    tolerance="1e-12 relative",
)
def test_quadrature_stiffness_equals_closed_form(length, kGA):
    K, _, _, _ = element_matrices(length, EI, kGA, RHOA, RHOI)
    Kc = closed_form_stiffness(length, EI, kGA)
    np.testing.assert_allclose(K, Kc, rtol=ROUNDOFF, atol=ROUNDOFF * np.abs(Kc).max())
    np.testing.assert_allclose(K, K.T, rtol=0, atol=ROUNDOFF * np.abs(Kc).max())


@pytest.mark.verifies(
    section="beam",
    claim="rigid-body translation and rotation carry no elastic force",
    reference="identity",
    tolerance="1e-12 of max stiffness",
)
def test_rigid_body_modes_carry_no_stiffness():
    L = 0.15
    K, _, _, _ = element_matrices(L, EI, KGA, RHOA, RHOI)
    scale = np.abs(K).max()
    # translation and rigid rotation (w = x, psi = 1, no shear strain)
    for r in (np.array([1.0, 0.0, 1.0, 0.0]), np.array([0.0, 1.0, L, 1.0])):
        assert np.abs(K @ r).max() < ROUNDOFF * scale


@pytest.mark.verifies(
    section="beam",
    claim="κGA → ∞ gives the Hermite stiffness, consistent mass and foundation matrix of the textbook",
    reference="analytical",
    tolerance="1e-12; 1e-6 at κGA × 1e8",
)
def test_euler_limit_is_hermite_element():
    """kGA -> inf gives phi = 0 and the Hermite stiffness/consistent mass of the textbook."""
    L = 0.2
    assert shear_parameter(EI, np.inf, L) == 0.0
    K, M, Kf, _ = element_matrices(L, EI, np.inf, RHOA, 0.0, k_found=3.0e7)
    Kh = (
        EI
        / L**3
        * np.array(
            [
                [12, 6 * L, -12, 6 * L],
                [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                [-12, -6 * L, 12, -6 * L],
                [6 * L, 2 * L**2, -6 * L, 4 * L**2],
            ]
        )
    )
    Mh = (
        np.array(
            [
                [156, 22 * L, 54, -13 * L],
                [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                [54, 13 * L, 156, -22 * L],
                [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
            ]
        )
        * L
        / 420
    )
    np.testing.assert_allclose(K, Kh, rtol=ROUNDOFF, atol=ROUNDOFF * np.abs(Kh).max())
    np.testing.assert_allclose(M, RHOA * Mh, rtol=ROUNDOFF, atol=ROUNDOFF * RHOA * np.abs(Mh).max())
    np.testing.assert_allclose(Kf, 3.0e7 * Mh, rtol=ROUNDOFF, atol=ROUNDOFF * 3.0e7 * np.abs(Mh).max())
    # a very large kGA approaches the Euler element continuously (phi ~ 1e-8 here)
    K_big, _, _, _ = element_matrices(L, EI, 1e8 * KGA, RHOA, 0.0)
    np.testing.assert_allclose(K_big, Kh, rtol=1e-6, atol=1e-6 * np.abs(Kh).max())


@pytest.mark.verifies(
    section="beam",
    claim="element mass ρA L, foundation resultants k L and c L, rotary inertia ρI L",
    reference="analytical",
    tolerance="1e-12 (1e-10 for the rotation)",
)
def test_mass_and_foundation_resultants():
    """Rigid translation: total mass rhoA*L, total foundation force k*L; rotary inertia rhoI*L."""
    L, k, c = 0.3, 5.0e7, 4.0e4
    _, M, Kf, Cf = element_matrices(L, EI, KGA, RHOA, RHOI, k_found=k, c_found=c)
    t = np.array([1.0, 0.0, 1.0, 0.0])
    assert t @ M @ t == pytest.approx(RHOA * L, rel=ROUNDOFF)
    assert t @ Kf @ t == pytest.approx(k * L, rel=ROUNDOFF)
    assert t @ Cf @ t == pytest.approx(c * L, rel=ROUNDOFF)
    # uniform rotation psi = 1 about the element centre, w = x - L/2: kinetic energy of
    # translation rhoA*L^3/12 plus rotary inertia rhoI*L
    r = np.array([-L / 2, 1.0, L / 2, 1.0])
    assert r @ M @ r == pytest.approx(RHOA * L**3 / 12 + RHOI * L, rel=1e-10)
    assert np.all(la.eigvalsh(M) > 0)


@pytest.mark.verifies(
    section="beam",
    claim="shape functions solve the static Timoshenko equations (constant shear strain) and interpolate the nodal values",
    reference="analytical; finite differences",
    tolerance="1e-10 (shear strain), 1e-6 (derivatives)",
)
def test_shape_functions_solve_static_timoshenko_equations():
    """IIE property: constant shear strain and EI psi'' + kGA (w' - psi) = 0 inside the element;
    interpolation (w(0)=w1, psi(0)=psi1, ...) and derivatives consistent with finite differences."""
    L = 0.125
    phi = shear_parameter(EI, KGA, L)
    xi = np.linspace(0.0, 1.0, 11)
    Nw, dNw, d2Nw, Npsi, dNpsi = shape_functions(xi, L, phi)
    np.testing.assert_allclose(Nw[0], [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Nw[-1], [0, 0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(Npsi[0], [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Npsi[-1], [0, 0, 0, 1], atol=1e-15)
    gamma = dNw - Npsi
    np.testing.assert_allclose(gamma, np.broadcast_to(gamma[0], gamma.shape), rtol=1e-10, atol=1e-12)
    d2psi = np.gradient(dNpsi, xi * L, axis=0)  # dNpsi is linear: the central difference is exact
    np.testing.assert_allclose(EI * d2psi + KGA * gamma, 0.0, atol=1e-6 * KGA * np.abs(gamma).max())
    # derivative consistency: central differences of cubic/quadratic polynomials
    h = 1e-6
    p, m = shape_functions(xi[1:-1] + h, L, phi), shape_functions(xi[1:-1] - h, L, phi)
    np.testing.assert_allclose((p[0] - m[0]) / (2 * h * L), dNw[1:-1], rtol=1e-6, atol=1e-6 / L)
    np.testing.assert_allclose((p[1] - m[1]) / (2 * h * L), d2Nw[1:-1], rtol=1e-6, atol=1e-6 / L**2)
    np.testing.assert_allclose((p[3] - m[3]) / (2 * h * L), dNpsi[1:-1], rtol=1e-6, atol=1e-6 / L)


@pytest.mark.parametrize("kGA", [KGA, np.inf])
@pytest.mark.verifies(
    section="beam",
    claim="one-element cantilever, tip force and tip moment: w = PL³/3EI + PL/κGA, ψ = PL²/2EI, …",
    reference="analytical",
    tolerance="1e-12",
)
def test_single_element_cantilever_closed_form(kGA):
    """Clamped at node 1: tip force P gives w = PL^3/3EI + PL/kGA, psi = PL^2/2EI;
    tip moment M0 gives w = M0 L^2/2EI, psi = M0 L/EI (exact for the IIE element)."""
    L, P, M0 = 0.6, 1.0e5, 2.0e4
    K, _, _, _ = element_matrices(L, EI, kGA, RHOA, RHOI)
    w, psi = np.linalg.solve(K[2:, 2:], [P, 0.0])
    shear = L / kGA if np.isfinite(kGA) else 0.0
    assert w == pytest.approx(P * L**3 / (3 * EI) + P * shear, rel=1e-12)
    assert psi == pytest.approx(P * L**2 / (2 * EI), rel=1e-12)
    w, psi = np.linalg.solve(K[2:, 2:], [0.0, M0])
    assert w == pytest.approx(M0 * L**2 / (2 * EI), rel=1e-12)
    assert psi == pytest.approx(M0 * L / EI, rel=1e-12)
    if np.isfinite(kGA):
        # the shear term is not negligible for a 0.6 m rail cantilever (a test that can fail)
        assert P * shear / (P * L**3 / (3 * EI)) > 0.1


@pytest.mark.verifies(
    section="beam",
    claim="five-element cantilever: nodal and interior deflection and rotation with shear",
    reference="analytical",
    tolerance="1e-11",
)
def test_multi_element_cantilever_deflection_with_shear():
    """Five elements, tip load: nodal w(x) = P x^2 (3L - x) / 6EI + P x / kGA exactly, and the
    interpolated interior field too (the exact solution is a cubic plus a linear shear term)."""
    n_el, L, P = 5, 1.2, 5.0e4
    K, _, le = _assemble(n_el, L)
    f = np.zeros(K.shape[0])
    f[-2] = P
    u = np.zeros_like(f)
    u[2:] = np.linalg.solve(K[2:, 2:], f[2:])

    def exact_w(x):
        return P * x**2 * (3 * L - x) / (6 * EI) + P * x / KGA

    def exact_psi(x):
        return P * x * (2 * L - x) / (2 * EI)

    x = np.arange(n_el + 1) * le
    np.testing.assert_allclose(u[0::2], exact_w(x), rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(u[1::2], exact_psi(x), rtol=1e-11, atol=1e-14)
    xi = np.linspace(0, 1, 7)
    Nw, _, _, Npsi, _ = shape_functions(xi, le, shear_parameter(EI, KGA, le))
    for e in range(n_el):
        d = u[2 * e : 2 * e + 4]
        xe = (e + xi) * le
        np.testing.assert_allclose(Nw @ d, exact_w(xe), rtol=1e-11, atol=1e-14)
        np.testing.assert_allclose(Npsi @ d, exact_psi(xe), rtol=1e-11, atol=1e-14)


@pytest.mark.verifies(
    section="beam",
    claim="simply supported beam, central load: w = PL³/48EI + PL/4κGA",
    reference="analytical",
    tolerance="1e-11",
)
def test_simply_supported_midspan_load_with_shear():
    """Pinned-pinned beam, central load: w_mid = PL^3/48EI + PL/4kGA (nodal exactness)."""
    n_el, L, P = 8, 0.6, 1.0e5
    K, _, _ = _assemble(n_el, L)
    free = np.setdiff1d(np.arange(K.shape[0]), [0, 2 * n_el])
    f = np.zeros(K.shape[0])
    f[n_el] = P  # node n_el/2 -> DOF 2*(n_el/2)
    u = np.zeros_like(f)
    u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
    assert u[n_el] == pytest.approx(P * L**3 / (48 * EI) + P * L / (4 * KGA), rel=1e-11)


@pytest.mark.verifies(
    section="beam",
    claim="lowest frequency of a pinned 0.6 m rail span (12 elements) is the lower root of the Timoshenko frequency equation, 33 % below Euler",
    reference="analytical (Timoshenko 1921)",
    tolerance="0.3 % (+0.11 % measured)",
)
def test_simply_supported_timoshenko_frequency():
    """Consistent mass incl. rotary inertia: the lowest frequency of a pinned 0.6 m rail span with
    12 elements matches the lower root of the Timoshenko frequency equation (docs/verification.md).
    The consistent IIE mass converges as L_e^2 here (+1.0 % with 4, +0.27 % with 8, +0.11 % with
    12 elements per span): 0.3 % tolerance; the Euler value lies 33 % higher."""
    n_el, S = 12, 0.6
    K, M, _ = _assemble(n_el, S)
    free = np.setdiff1d(np.arange(K.shape[0]), [0, 2 * n_el])
    w2 = la.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True, subset_by_index=[0, 0])[0]
    f_fe = np.sqrt(w2) / (2 * np.pi)
    kn = np.pi / S
    a = RHO**2 * I2 / (KAPPA * G)
    b = -(RHOA + RHO * I2 * kn**2 * (1 + E / (KAPPA * G)))
    c = EI * kn**4
    f_timo = np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * np.pi)
    f_euler = np.pi / (2 * S**2) * np.sqrt(EI / RHOA)
    assert f_fe == pytest.approx(f_timo, rel=3e-3)
    assert abs(f_fe / f_euler - 1) > 0.2
