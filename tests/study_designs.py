"""The study's designs and factor symbols for the DOE tests, taken from the study's own config files
(``config/config.yaml``, ``config/followup/resolution_v.yaml``): the generic DOE package holds none."""

from __future__ import annotations

from pathlib import Path

from railtrack.doe import FactorialDesign
from railtrack.io.studyconfig import load_study_config

CONFIG = Path(__file__).resolve().parents[1] / "config"
_STUDY = load_study_config([CONFIG / "config.yaml"])
#: the study's factor letters and the symbols they stand for (A_sleeper, S, ...)
STUDY_FACTORS: dict[str, str] = {letter: f["name"] for letter, f in sorted(_STUDY["factors"].items())}
#: name -> the design section of the config file that runs it (the full factorial: no generators)
_DESIGNS = {
    "2^(8-3)_IV": _STUDY["design"],
    "2^(8-2)_V": load_study_config([CONFIG / "followup" / "resolution_v.yaml"])["design"],
    "2^8": {"generators": [], "resolution": None},
}


def standard_design(name: str = "2^(8-3)_IV", center_points: int = 0, factors="ABCDEFGH") -> FactorialDesign:
    """The study's 2^(8-3) resolution IV design, its resolution V follow-up or the full 2^8, with the
    resolution its config file requires."""
    d = _DESIGNS[name]
    return FactorialDesign.from_generators(factors, d["generators"], center_points, resolution=d["resolution"])
