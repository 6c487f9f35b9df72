"""Wheel-rail contact laws, solved for the contact force in one scalar equation.

Every time integrator of :mod:`railtrack.interaction` reduces the contact at a step to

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

    def solve(self, D: float, beta: float, g: float) -> float:
        """Contact force F from D - beta F = delta_c(F) + g F (F >= 0 for Hertz)."""
        c = beta + g
        if self.kind != "hertz":
            return D / (c + self.compliance)
        if D <= 0.0:
            return 0.0  # loss of contact
        # f(d) = D - c C_H d^1.5 - d is decreasing on d in [0, D]; Newton from the linear guess,
        # kept inside the bracket.
        CH = self.hertz_constant
        lo, hi = 0.0, D
        d = min(D, (D / (c * CH)) ** (2.0 / 3.0) if c > 0 else D)
        for _ in range(60):
            f = D - c * CH * d**1.5 - d
            if f > 0:
                lo = d
            else:
                hi = d
            df = -1.5 * c * CH * math.sqrt(d) - 1.0
            d_new = d - f / df
            if not lo < d_new < hi:
                d_new = 0.5 * (lo + hi)
            if abs(d_new - d) <= 1e-14 * D:
                d = d_new
                break
            d = d_new
        return CH * d**1.5
