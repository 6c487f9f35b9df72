"""Unit tests of the contact laws (railtrack.dynamics.contact).

Every integrator reduces the contact at a step to the scalar equation
D - (beta + g) F = delta_c(F); these tests check its solution against closed forms.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from railtrack.dynamics.contact import HertzContact, LinearContact, RigidContact

CH = 9.0e10  # N/m^1.5, the default Hertz constant
KC = 1.2e9  # N/m, the default linear contact stiffness

# Approaches D [m] from 1 nm to 1 mm and combined compliances c [m/N] from none (wheel
# mass only over a tiny step) to very soft (1e-6 m/N, far softer than any track).
APPROACHES = np.logspace(-9, -3, 25)
COMPLIANCES = [0.0, 1e-13, 1e-11, 1e-10, 1e-9, 1e-8, 1e-6]


@pytest.mark.parametrize("c", COMPLIANCES)
@pytest.mark.verifies(
    section="contact",
    claim="Hertz contact solves its scalar contact equation",
    reference="identity",
    tolerance="residual 1e-10",
)
def test_hertz_solves_the_scalar_contact_equation(c):
    law = HertzContact(CH)
    for D in APPROACHES:
        F = law.solve(D, 0.3 * c, 0.7 * c)
        assert F > 0.0
        residual = D - c * F - (F / CH) ** (2.0 / 3.0)
        # The Newton iteration stops at |step| <= 1e-14 D: 1e-10 of D leaves four decades
        # of margin while any wrong term (e.g. an exponent 3/2 for 2/3) fails by orders.
        assert abs(residual) <= 1e-10 * D, (D, c, F, residual)


@pytest.mark.parametrize("c", [1e-11, 1e-9, 1e-7])
@pytest.mark.verifies(
    section="contact",
    claim="Hertz root against an independent bracketed root finder (brentq)",
    reference="second solver",
    tolerance="1e-10",
)
def test_hertz_matches_an_independent_root(c):
    """Closed-form root in the contact deformation d: D - c C_H d^1.5 - d = 0 (bracketed, brentq)."""
    law = HertzContact(CH)
    for D in (1e-8, 3e-6, 1e-4):
        d = brentq(lambda d: D - c * CH * d**1.5 - d, 0.0, D, xtol=1e-16 * D, rtol=1e-15)
        F_ref = CH * d**1.5
        # Both roots are converged to ~1e-14 in d; F = C_H d^1.5 amplifies that by 1.5.
        assert law.solve(D, c, 0.0) == pytest.approx(F_ref, rel=1e-10)


@pytest.mark.verifies(
    section="contact",
    claim="without compliance the solution is F = C_H δ^1.5",
    reference="analytical",
    tolerance="1e-12",
)
def test_hertz_without_compliance_is_the_hertz_law():
    law = HertzContact(CH)
    for D in (1e-7, 1e-5, 2e-4):
        # c = 0: the whole approach is contact deformation, F = C_H D^1.5 exactly.
        assert law.solve(D, 0.0, 0.0) == pytest.approx(CH * D**1.5, rel=1e-12)


@pytest.mark.verifies(
    section="contact",
    claim="loss of contact gives exactly zero force, never tensile",
    reference="identity",
    tolerance="exact",
)
def test_hertz_loss_of_contact():
    law = HertzContact(CH)
    assert law.can_separate
    for D in (-1e-3, -1e-9, -1e-300, 0.0):
        for c in (0.0, 1e-9):
            assert law.solve(D, c, 0.0) == 0.0  # exactly zero, never a (tensile) negative force
    # and recovery: the force grows continuously from zero with the approach
    Ds = np.linspace(0.0, 1e-6, 201)
    Fs = [law.solve(D, 0.0, 5e-9) for D in Ds]
    assert Fs[0] == 0.0
    assert np.all(np.diff(Fs) > 0.0)
    # no jump at first contact: the force is bounded by the bare Hertz law, C_H D^1.5 (0.03 N at 5 nm)
    assert 0.0 < Fs[1] <= CH * Ds[1] ** 1.5


@pytest.mark.verifies(section="contact", claim="deformation inverts the law", reference="identity", tolerance="1e-13")
def test_hertz_deformation_inverts_the_law():
    law = HertzContact(CH)
    for F in (1.0, 1e3, 99e3, 5e5):
        d = law.deformation(F)
        assert CH * d**1.5 == pytest.approx(F, rel=1e-13)
    assert law.deformation(0.0) == 0.0
    assert law.deformation(-10.0) == 0.0  # no deformation without contact


@pytest.mark.verifies(
    section="contact",
    claim="how the compliance is split does not change the force",
    reference="identity",
    tolerance="1e-13",
)
def test_hertz_split_of_compliance_does_not_matter():
    law = HertzContact(CH)
    D = 9e-4
    ref = law.solve(D, 8e-9, 0.0)
    assert law.solve(D, 0.0, 8e-9) == pytest.approx(ref, rel=1e-13)
    assert law.solve(D, 2e-9, 6e-9) == pytest.approx(ref, rel=1e-13)


@pytest.mark.verifies(
    section="contact", claim="linear contact: F = D / (β + g + 1/k_c)", reference="analytical", tolerance="1e-13"
)
def test_linear_contact_closed_form():
    law = LinearContact(KC)
    assert not law.can_separate
    for D in (-1e-5, 1e-6, 1e-3):
        for beta, g in ((0.0, 0.0), (1e-9, 0.0), (2e-9, 3e-9)):
            F = law.solve(D, beta, g)
            assert F == pytest.approx(D / (beta + g + 1.0 / KC), rel=1e-13)
            assert D - (beta + g) * F == pytest.approx(law.deformation(F), rel=1e-12)
    assert law.deformation(1.2e3) == pytest.approx(1e-6, rel=1e-13)


@pytest.mark.verifies(section="contact", claim="rigid contact closed form", reference="analytical", tolerance="1e-14")
def test_rigid_contact_closed_form():
    law = RigidContact()
    assert not law.can_separate
    assert law.deformation(99e3) == 0.0
    assert law.solve(1e-6, 1e-9, 1e-9) == pytest.approx(1e-6 / 2e-9, rel=1e-14)


@pytest.mark.verifies(
    section="contact",
    claim="Hertz linearised at F₀: k_H = 1.5 C_H^(2/3) F₀^(1/3) = 1.39e9 N/m at 99 kN",
    reference="analytical",
    tolerance="1e-6 (derivative), 1 % (value)",
)
def test_hertz_linearisation_at_the_static_load():
    """Around F0 the Hertz spring acts like k_H = 1.5 C_H^(2/3) F0^(1/3) (1.39e9 N/m at 99 kN)."""
    law = HertzContact(CH)
    F0, c = 99e3, 8e-9
    D0 = law.deformation(F0) + c * F0
    assert law.solve(D0, c, 0.0) == pytest.approx(F0, rel=1e-11)
    kH = 1.5 * CH ** (2.0 / 3.0) * F0 ** (1.0 / 3.0)
    dD = 1e-9
    dF = law.solve(D0 + dD, c, 0.0) - law.solve(D0 - dD, c, 0.0)
    # central difference of a smooth law over +-1 nm: exact to ~1e-8
    assert dF / (2 * dD) == pytest.approx(1.0 / (c + 1.0 / kH), rel=1e-6)
    assert math.isclose(kH, 1.39e9, rel_tol=0.01)
