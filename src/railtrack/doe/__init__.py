"""Design of experiments: two-level (fractional) factorial
designs, their alias structure, and the analysis of simulated responses.

Designs
-------
FactorialDesign, DesignError,
to_physical, to_coded, max_resolution

Analysis
--------
analyse, Analysis, EmpiricalFunction, lenth, LenthResult, best_levels

Follow-ups
----------
central_composite, three_level, fit_quadratic, QuadraticFit, optimise,
canonical_analysis (second-order response surfaces); full_effects,
fraction_responses, alias_comparison, chain_members (a fraction's aliases
against the full factorial)

Example
-------
>>> from railtrack.doe import FactorialDesign
>>> d = FactorialDesign.from_generators("ABCDEFGH", ["F=ABC", "G=ABD", "H=BCDE"], center_points=1)
>>> d.defining_relation()[:3]
['ABCF', 'ABDG', 'CDFG']
"""

from .alias_check import alias_comparison, chain_members, fraction_responses, full_effects
from .analysis import Analysis, analyse
from .coding import to_coded, to_physical
from .design import FactorialDesign
from .empirical import EmpiricalFunction
from .errors import DesignError
from .generators import max_resolution
from .lenth import LenthResult, lenth
from .optimum import best_levels
from .response_surface import (
    QuadraticFit,
    canonical_analysis,
    central_composite,
    fit_quadratic,
    model_matrix,
    optimise,
    quadratic_terms,
    three_level,
)

__all__ = [
    "FactorialDesign",
    "DesignError",
    "to_physical",
    "to_coded",
    "max_resolution",
    "analyse",
    "Analysis",
    "EmpiricalFunction",
    "lenth",
    "LenthResult",
    "best_levels",
    "central_composite",
    "three_level",
    "quadratic_terms",
    "model_matrix",
    "fit_quadratic",
    "QuadraticFit",
    "canonical_analysis",
    "optimise",
    "full_effects",
    "fraction_responses",
    "alias_comparison",
    "chain_members",
]
