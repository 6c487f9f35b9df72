"""Wheel-rail contact laws, solved for the contact force in one scalar equation.

Every time integrator of :mod:`railtrack.dynamics.solvers` and :mod:`railtrack.dynamics.vehicle` reduces the contact at a step to

    D - beta F = delta_c(F) + g F,

where D is the wheel's approach to the rail predicted without the new contact force,
beta the combined compliance of wheel and track (modal or direct) over the step, g the
quasi-static residual flexibility of the truncated modes at the contact point (paper
section 6: its neglect makes the wheel displacement oscillate below the static level),
and delta_c the deformation of the contact itself: zero for the paper's rigid
constraint (eqs 5-6), F/k_c for a linear spring, (F/C_H)^(2/3) for Hertz, with loss of
contact (F = 0) when the wheel lifts off.

Each law is a :class:`ContactLaw` subclass registered under its ``wheel.contact`` name
(:data:`CONTACT_LAWS`); it owns its deformation, its scalar solve, its stiffness linearised at
the static load and whether it is linear. A new law is one more class (docs/extending.md).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

#: wheel.contact name -> law class
CONTACT_LAWS: dict[str, type[ContactLaw]] = {}


def register_contact_law(cls):
    """Class decorator: make ``cls`` the law of ``wheel.contact = cls.name``."""
    CONTACT_LAWS[cls.name] = cls
    return cls


class ContactLaw:
    """A contact law delta_c(F) between wheel and rail.

    Class attributes: ``name`` (the ``wheel.contact`` value), ``linear`` (delta_c = F / k: the
    several-wheel contact equations are then one linear solve), ``rigid`` (no contact
    deformation: the paper's constraint, eqs 5-6, with its acceleration form), ``can_separate``
    (the wheel may lose contact, F >= 0).
    """

    name: ClassVar[str]
    linear: ClassVar[bool] = False
    rigid: ClassVar[bool] = False
    can_separate: ClassVar[bool] = False

    @classmethod
    def from_wheel(cls, wheel) -> ContactLaw:
        """The law with the constants of a parsed wheel section (railtrack.model.typed.Wheel)."""
        return cls()

    def deformation(self, F: float) -> float:
        """Contact deformation delta_c(F) [m]."""
        raise NotImplementedError

    def solve(self, D: float, beta: float, g: float, guess: float | None = None) -> float:
        """Contact force F from D - beta F = delta_c(F) + g F (``guess``: e.g. the last step's force)."""
        raise NotImplementedError

    def stiffness(self, F0: float) -> float:
        """Contact stiffness [N/m] linearised at the force F0 (``inf`` for no deformation)."""
        raise NotImplementedError


class _Compliant(ContactLaw):
    """delta_c = compliance F: the linear spring, and the rigid constraint as compliance 0."""

    linear = True
    compliance = 0.0

    def deformation(self, F):
        return self.compliance * F

    def solve(self, D, beta, g, guess=None):
        return D / (beta + g + self.compliance)

    def solve_system(self, D, B):
        """Contact forces F of several wheels from D - B F = delta_c(F) (B the coupled flexibility)."""
        return np.linalg.solve(B + self.compliance * np.eye(len(D)), D)


@register_contact_law
class RigidContact(_Compliant):
    """The paper's rigid constraint (eqs 5-6): the wheel follows the rail."""

    name = "rigid"
    rigid = True

    def stiffness(self, F0):
        return float("inf")


@register_contact_law
class LinearContact(_Compliant):
    """A linear contact spring of stiffness k_c [N/m] (``wheel.contact_stiffness``), never separating."""

    name = "linear"

    def __init__(self, stiffness: float):
        self.contact_stiffness = stiffness
        self.compliance = 1.0 / stiffness

    @classmethod
    def from_wheel(cls, wheel):
        return cls(wheel.contact_stiffness)

    def stiffness(self, F0):
        return float(self.contact_stiffness)


@register_contact_law
class HertzContact(ContactLaw):
    """The Hertz spring F = C_H delta^1.5 (``wheel.hertz_constant`` [N/m^1.5]) with loss of contact."""

    name = "hertz"
    can_separate = True

    def __init__(self, hertz_constant: float):
        self.hertz_constant = hertz_constant

    @classmethod
    def from_wheel(cls, wheel):
        return cls(wheel.hertz_constant)

    def deformation(self, F):
        return (max(F, 0.0) / self.hertz_constant) ** (2.0 / 3.0)

    def stiffness(self, F0):
        return 1.5 * self.hertz_constant ** (2.0 / 3.0) * F0 ** (1.0 / 3.0)

    def solve(self, D, beta, g, guess=None):
        """Contact force F from D - beta F = delta_c(F) + g F, F >= 0 (loss of contact at D <= 0)."""
        c = beta + g
        if D <= 0.0:
            return 0.0  # loss of contact
        # h(d) = d + c C_H d^1.5 - D is convex and increasing in the contact deformation d, with its
        # root in (0, D]: Newton's iterates lie right of the root after the first step and fall to it.
        CH = self.hertz_constant
        cCH = c * CH
        if guess is not None and guess > 0.0:
            d = min((guess / CH) ** (2.0 / 3.0), D)
        else:
            d = min(D, (D / cCH) ** (2.0 / 3.0)) if cCH > 0 else D
        for _ in range(50):
            r = math.sqrt(d)
            step = (d + cCH * d * r - D) / (1.0 + 1.5 * cCH * r)
            d = min(max(d - step, 0.0), D)
            if abs(step) <= 1e-14 * D:
                break
        return CH * d**1.5


def contact_law(wheel) -> ContactLaw:
    """The contact law of a parsed wheel section (``wheel.contact`` and its constants)."""
    return CONTACT_LAWS[wheel.contact].from_wheel(wheel)


def contact_stiffness(wheel) -> float:
    """Contact stiffness [N/m] of a wheel section linearised at its static load (``inf`` for the rigid contact)."""
    return contact_law(wheel).stiffness(wheel.static_load)
