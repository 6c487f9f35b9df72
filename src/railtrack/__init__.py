"""railtrack: vertical dynamic interaction between a moving wheel-set mass and a
flexible railway track, and a fractional-factorial track design study.

Built from G. Bureika, R. Subačius, "Mathematical model of dynamic interaction
between wheel-set and rail track" (after J.C.O. Nielsen, Vehicle System Dynamics
23 (1994) 115-132). SI units throughout.
"""

__version__ = "0.1.0"
