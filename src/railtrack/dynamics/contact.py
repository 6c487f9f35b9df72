"""Wheel-rail contact laws, solved for the contact force in one scalar equation.

Every time integrator of :mod:`railtrack.dynamics.interaction` reduces the contact at a step to

    D - beta F = delta_c(F) + g F,

where D is the wheel's approach to the rail predicted without the new contact force,
beta the combined compliance of wheel and track (modal or direct) over the step, g the
quasi-static residual flexibility of the truncated modes at the contact point (paper
section 6: its neglect makes the wheel displacement oscillate below the static level),
and delta_c the deformation of the contact itself: zero for the paper's rigid
constraint (eqs 5-6), F/k_c for a linear spring, (F/C_H)^(2/3) for Hertz, with loss of
contact (F = 0) when the wheel lifts off.
"""

from __future__ import annotations

import math


class ContactLaw:
    """Contact law selected by ``wheel.contact`` (rigid, linear or hertz).

    Parameters
    ----------
    kind : {"rigid", "linear", "hertz"}
    stiffness : float
        Linear contact stiffness k_c [N/m] (``linear``).
    hertz_constant : float
        C_H in F = C_H delta^1.5 [N/m^1.5] (``hertz``).
    """

    def __init__(self, kind: str, stiffness: float = math.inf, hertz_constant: float = math.inf):
        self.kind = kind
        self.compliance = 1.0 / stiffness if kind == "linear" else 0.0
        self.hertz_constant = hertz_constant
        self.can_separate = kind == "hertz"

    def deformation(self, F: float) -> float:
        """Contact deformation delta_c(F) [m]."""
        if self.kind == "hertz":
            return (max(F, 0.0) / self.hertz_constant) ** (2.0 / 3.0)
        return self.compliance * F

    def solve(self, D: float, beta: float, g: float, guess: float | None = None) -> float:
        """Contact force F from D - beta F = delta_c(F) + g F (F >= 0 for Hertz).

        ``guess`` (e.g. the force of the previous time step) starts the Hertz iteration.
        """
        c = beta + g
        if self.kind != "hertz":
            return D / (c + self.compliance)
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
