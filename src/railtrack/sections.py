"""Cross-section catalogue: rails (R65, R75, UIC60) and the five-segment half sleeper.

Values and sources are those of ``shared/reference/track-data.md``; the rail table
lives in ``railtrack/data/sections.yaml``. SI units throughout.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import lru_cache
from importlib import resources

import yaml

from .errors import ModelError


@dataclass(frozen=True)
class RailSection:
    """Rail cross-section and its bending properties about the horizontal axis.

    Parameters
    ----------
    name : str
        Catalogue name, or a label such as ``"R65..R75@0.50"`` for an interpolated section.
    mass_per_length : float
        Mass per metre of rail [kg/m].
    area : float
        Cross-sectional area [m^2].
    second_moment : float
        Second moment of area about the horizontal neutral axis [m^4].
    height : float
        Rail height [m].
    neutral_axis_to_foot : float
        Distance from the neutral axis to the bottom of the foot [m].
    """

    name: str
    mass_per_length: float
    area: float
    second_moment: float
    height: float
    neutral_axis_to_foot: float

    @property
    def neutral_axis_to_head(self) -> float:
        """Distance from the neutral axis to the top of the head [m]."""
        return self.height - self.neutral_axis_to_foot

    @property
    def section_modulus_foot(self) -> float:
        """Elastic section modulus of the foot, I / c_foot [m^3]."""
        return self.second_moment / self.neutral_axis_to_foot

    @property
    def section_modulus_head(self) -> float:
        """Elastic section modulus of the head, I / c_head [m^3]."""
        return self.second_moment / self.neutral_axis_to_head

    @property
    def density(self) -> float:
        """Equivalent density m / A [kg/m^3], used for the rotary inertia rho*I."""
        return self.mass_per_length / self.area


_RAIL_KEYS = tuple(f.name for f in fields(RailSection) if f.name != "name")


@lru_cache(maxsize=1)
def _catalogue() -> dict:
    text = resources.files("railtrack").joinpath("data/sections.yaml").read_text()
    return yaml.safe_load(text)["rails"]


def rail_names() -> list[str]:
    """Names of the rails in the catalogue."""
    return sorted(_catalogue())


def rail_section(name: str) -> RailSection:
    """Return a catalogue rail by name (``"R65"``, ``"R75"``, ``"UIC60"``)."""
    cat = _catalogue()
    if not isinstance(name, str) or name not in cat:
        raise ModelError(
            f"unknown rail {name!r}: allowed rails are {', '.join(rail_names())}"
        )
    return RailSection(name=name, **{k: float(cat[name][k]) for k in _RAIL_KEYS})


def interpolate_rails(low: RailSection, high: RailSection, fraction: float) -> RailSection:
    """Rail whose every property lies linearly between ``low`` (0) and ``high`` (1).

    Used for the coded centre level of the A_rail factor, which has no catalogue rail.
    """
    if not 0.0 <= fraction <= 1.0:
        raise ModelError(f"rail interpolation fraction {fraction!r} must lie in [0, 1]")
    values = {
        k: (1.0 - fraction) * getattr(low, k) + fraction * getattr(high, k) for k in _RAIL_KEYS
    }
    return RailSection(name=f"{low.name}..{high.name}@{fraction:.2f}", **values)


def rail_from_spec(spec) -> RailSection:
    """Build a rail from a model-file entry.

    ``spec`` is a catalogue name, a mapping ``{between: [R65, R75], fraction: 0.5}``,
    or a mapping with every property of :class:`RailSection` given explicitly.
    """
    if isinstance(spec, str):
        return rail_section(spec)
    if isinstance(spec, RailSection):
        return spec
    if isinstance(spec, dict) and "between" in spec:
        pair = spec["between"]
        if not (isinstance(pair, list) and len(pair) == 2):
            raise ModelError(f"track.rail.section.between must be a list of two rail names, got {pair!r}")
        return interpolate_rails(rail_section(pair[0]), rail_section(pair[1]), _number(spec, "fraction", "track.rail.section"))
    if isinstance(spec, dict):
        missing = [k for k in _RAIL_KEYS if k not in spec]
        if missing:
            raise ModelError(
                f"track.rail.section is missing {', '.join(missing)}: give a rail name "
                f"({', '.join(rail_names())}), {{between: [R65, R75], fraction: f}}, or all of {', '.join(_RAIL_KEYS)}"
            )
        vals = {k: _number(spec, k, "track.rail.section", positive=True) for k in _RAIL_KEYS}
        return RailSection(name=str(spec.get("name", "custom")), **vals)
    raise ModelError(f"track.rail.section must be a rail name or a mapping, got {spec!r}")


def _number(d: dict, key: str, where: str, positive: bool = False) -> float:
    v = d.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ModelError(f"{where}.{key} must be a number, got {v!r}")
    if positive and not v > 0:
        raise ModelError(f"{where}.{key} must be > 0, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class SleeperSegment:
    """One uniform rectangular segment of the half sleeper.

    Parameters
    ----------
    length : float
        Segment length along the sleeper [m].
    width : float
        Equivalent rectangular width [m].
    height : float
        Section height [m].
    """

    length: float
    width: float
    height: float

    @property
    def area(self) -> float:
        """Cross-sectional area b*h [m^2]."""
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        """Second moment of area b*h^3/12 [m^4]."""
        return self.width * self.height**3 / 12.0

    @property
    def section_modulus(self) -> float:
        """Section modulus b*h^2/6 (top = bottom for a rectangle) [m^3]."""
        return self.width * self.height**2 / 6.0


# Sh1-type concrete sleeper for 1520 mm track, half length 1.35 m, five segments from the
# centre outwards: centre, transition, rail seat, outer, end. Mean area 0.0405 m^2
# (270 kg full sleeper at 2450 kg/m^3), h = 0.145 m at the centre, 0.195 m at the seat.
DEFAULT_SLEEPER_SEGMENTS = (
    SleeperSegment(0.35, 0.220, 0.145),
    SleeperSegment(0.25, 0.230, 0.170),
    SleeperSegment(0.40, 0.235, 0.195),
    SleeperSegment(0.20, 0.240, 0.190),
    SleeperSegment(0.15, 0.240, 0.175),
)


def mean_area(segments) -> float:
    """Length-weighted mean cross-sectional area of a list of segments [m^2]."""
    total = sum(s.length for s in segments)
    return sum(s.area * s.length for s in segments) / total


def scale_segments(segments, target_mean_area: float):
    """Scale segment heights at fixed width so the mean area becomes ``target_mean_area``.

    This is how the A_sleeper factor acts: A and W scale with h, I with h^3.
    """
    if not target_mean_area > 0:
        raise ModelError(f"track.sleeper.mean_area must be > 0, got {target_mean_area!r}")
    factor = target_mean_area / mean_area(segments)
    return tuple(replace(s, height=s.height * factor) for s in segments)
