"""Design of experiments for the track study: two-level (fractional) factorial
designs, their alias structure, and the analysis of simulated responses.

Designs
-------
FactorialDesign, standard_design, STANDARD_DESIGNS, STUDY_FACTORS, DesignError,
to_physical, to_coded, max_resolution

Analysis
--------
analyse, Analysis, EmpiricalFunction, lenth, LenthResult, best_levels

Example
-------
>>> from railtrack.doe import standard_design
>>> d = standard_design("2^(8-3)_IV", center_points=1)
>>> d.defining_relation()[:3]
['ABCF', 'ABDG', 'CDFG']
"""

from .analysis import Analysis, analyse
from .coding import to_coded, to_physical
from .design import STANDARD_DESIGNS, STUDY_FACTORS, FactorialDesign, standard_design
from .empirical import EmpiricalFunction
from .errors import DesignError
from .generators import max_resolution
from .lenth import LenthResult, lenth
from .optimum import best_levels

__all__ = [
    "FactorialDesign", "standard_design", "STANDARD_DESIGNS", "STUDY_FACTORS",
    "DesignError", "to_physical", "to_coded", "max_resolution",
    "analyse", "Analysis", "EmpiricalFunction", "lenth", "LenthResult", "best_levels",
]
