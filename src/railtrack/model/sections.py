"""Cross-section catalogue: rails (R65, R75, UIC60) and the five-segment half sleeper.

The rail table and its sources live in ``railtrack/model/data/sections.yaml``; the sleeper's
shape and its sources are described in ``docs/sleeper-and-pads.md``. SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import lru_cache
from importlib import resources

import yaml

from railtrack.errors import ModelError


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
    text = resources.files("railtrack.model").joinpath("data/sections.yaml").read_text()
    return yaml.safe_load(text)["rails"]


def rail_names() -> list[str]:
    """Names of the rails in the catalogue."""
    return sorted(_catalogue())


def rail_section(name: str) -> RailSection:
    """Return a catalogue rail by name (``"R65"``, ``"R75"``, ``"UIC60"``)."""
    cat = _catalogue()
    if not isinstance(name, str) or name not in cat:
        raise ModelError(f"unknown rail {name!r}: allowed rails are {', '.join(rail_names())}")
    return RailSection(name=name, **{k: float(cat[name][k]) for k in _RAIL_KEYS})


def interpolate_rails(low: RailSection, high: RailSection, fraction: float) -> RailSection:
    """Rail whose every property lies linearly between ``low`` (0) and ``high`` (1).

    Used for the coded centre level of the A_rail factor, which has no catalogue rail.
    """
    if not 0.0 <= fraction <= 1.0:
        raise ModelError(f"rail interpolation fraction {fraction!r} must lie in [0, 1]")
    values = {k: (1.0 - fraction) * getattr(low, k) + fraction * getattr(high, k) for k in _RAIL_KEYS}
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
        return interpolate_rails(
            rail_section(pair[0]), rail_section(pair[1]), _number(spec, "fraction", "track.rail.section")
        )
    if isinstance(spec, dict):
        unknown = sorted(set(spec) - set(_RAIL_KEYS) - {"name"}, key=str)
        if unknown:
            import difflib

            hints = [
                f"{k!r}"
                + (f" (did you mean {m[0]}?)" if (m := difflib.get_close_matches(str(k), _RAIL_KEYS, 1)) else "")
                for k in unknown
            ]
            raise ModelError(
                f"track.rail.section has unknown key(s) {', '.join(hints)}; allowed: name, {', '.join(_RAIL_KEYS)}"
            )
        missing = [k for k in _RAIL_KEYS if k not in spec]
        if missing:
            raise ModelError(
                f"track.rail.section is missing {', '.join(missing)}: give a rail name "
                f"({', '.join(rail_names())}), {{between: [R65, R75], fraction: f}}, or all of {', '.join(_RAIL_KEYS)}"
            )
        vals = {k: _number(spec, k, "track.rail.section", positive=True) for k in _RAIL_KEYS}
        if not vals["neutral_axis_to_foot"] < vals["height"]:
            raise ModelError(
                f"track.rail.section.neutral_axis_to_foot = {vals['neutral_axis_to_foot']:g} m is not less than "
                f"track.rail.section.height = {vals['height']:g} m: the neutral axis must lie inside the rail"
            )
        return RailSection(name=str(spec.get("name", "custom")), **vals)
    raise ModelError(f"track.rail.section must be a rail name or a mapping, got {spec!r}")


def _number(d: dict, key: str, where: str, positive: bool = False) -> float:
    v = d.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ModelError(f"{where}.{key} must be a number, got {v!r}")
    if positive and not v > 0:
        raise ModelError(f"{where}.{key} must be > 0, got {v!r}")
    if not math.isfinite(float(v)):
        raise ModelError(f"{where}.{key} must be a finite number, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class SleeperSegment:
    """One uniform segment of the half sleeper with a trapezoidal cross-section.

    The section is symmetric about the vertical axis, ``bottom_width`` wide on the
    ballast and ``top_width`` wide at the top; equal widths give a rectangle. The
    neutral axis passes through the centroid, so the top and bottom fibres have their
    own section moduli.

    Parameters
    ----------
    length : float
        Segment length along the sleeper [m].
    top_width : float
        Width of the top face [m].
    bottom_width : float
        Width of the bottom face, the bearing on the ballast [m].
    height : float
        Section height [m].
    """

    length: float
    top_width: float
    bottom_width: float
    height: float

    @property
    def area(self) -> float:
        """Cross-sectional area h (b_top + b_bottom) / 2 [m^2]."""
        return 0.5 * self.height * (self.top_width + self.bottom_width)

    @property
    def centroid_to_bottom(self) -> float:
        """Height of the centroid above the bottom face, h (b_bottom + 2 b_top) / (3 (b_top + b_bottom)) [m]."""
        bt, bb = self.top_width, self.bottom_width
        return self.height * (bb + 2.0 * bt) / (3.0 * (bt + bb))

    @property
    def centroid_to_top(self) -> float:
        """Depth of the centroid below the top face [m]."""
        return self.height - self.centroid_to_bottom

    @property
    def second_moment(self) -> float:
        """Second moment of area about the centroidal horizontal axis,
        h^3 (b_top^2 + 4 b_top b_bottom + b_bottom^2) / (36 (b_top + b_bottom)) [m^4]."""
        bt, bb = self.top_width, self.bottom_width
        return self.height**3 * (bt * bt + 4.0 * bt * bb + bb * bb) / (36.0 * (bt + bb))

    @property
    def section_modulus_top(self) -> float:
        """Elastic section modulus of the top fibre, I / c_top [m^3]."""
        return self.second_moment / self.centroid_to_top

    @property
    def section_modulus_bottom(self) -> float:
        """Elastic section modulus of the bottom fibre, I / c_bottom [m^3]."""
        return self.second_moment / self.centroid_to_bottom

    @classmethod
    def from_spec(cls, spec: dict) -> "SleeperSegment":
        """A segment from a model-file entry: ``{length, width, height}`` (rectangle) or
        ``{length, top_width, bottom_width, height}`` (trapezoid)."""
        if "width" in spec:
            return cls(spec["length"], spec["width"], spec["width"], spec["height"])
        return cls(spec["length"], spec["top_width"], spec["bottom_width"], spec["height"])


def rectangle(length: float, width: float, height: float) -> SleeperSegment:
    """A rectangular segment (top width = bottom width)."""
    return SleeperSegment(length, width, width, height)


# Sh1 (Ш1) concrete sleeper for 1520 mm track, half length 1.35 m, five segments from the
# centre outwards: centre, transition, rail seat, outer, end. Trapezoidal sections after the
# outline of GOST 10629 (docs/sleeper-and-pads.md gives the figures, their sources and what is
# estimated): 0.145 m high at the centre, 0.193 m at the rail seat, base 0.25 m at the centre
# widening to 0.30 m under the rail seat, top 0.17-0.19 m. Mean area 0.0405 m^2 (about 268 kg
# for the full sleeper at 2450 kg/m^3).
DEFAULT_SLEEPER_SEGMENTS = (
    SleeperSegment(0.35, 0.170, 0.250, 0.145),
    SleeperSegment(0.25, 0.175, 0.275, 0.170),
    SleeperSegment(0.40, 0.190, 0.300, 0.193),
    SleeperSegment(0.20, 0.190, 0.300, 0.190),
    SleeperSegment(0.15, 0.170, 0.300, 0.175),
)

# The equivalent-rectangle sleeper of earlier versions (same heights, one width per segment,
# mean area 0.0405 m^2), kept for comparisons: top and bottom section moduli are equal.
RECTANGULAR_SLEEPER_SEGMENTS = (
    rectangle(0.35, 0.220, 0.145),
    rectangle(0.25, 0.230, 0.170),
    rectangle(0.40, 0.235, 0.195),
    rectangle(0.20, 0.240, 0.190),
    rectangle(0.15, 0.240, 0.175),
)

AREA_SCALINGS = ("height", "width", "both")


def mean_area(segments) -> float:
    """Length-weighted mean cross-sectional area of a list of segments [m^2]."""
    total = sum(s.length for s in segments)
    return sum(s.area * s.length for s in segments) / total


def scale_segments(segments, target_mean_area: float, rule: str = "height"):
    """Scale the segments so their mean area becomes ``target_mean_area`` (factor A_sleeper).

    With c = target / mean area and every segment scaled alike:

    - ``height``: heights times c at fixed widths: A ~ c, W ~ c^2, I ~ c^3;
    - ``width``: both widths times c at fixed heights: A, W and I ~ c;
    - ``both``: heights and widths times sqrt(c): A ~ c, W ~ c^1.5, I ~ c^2.

    Returns
    -------
    segments : tuple of SleeperSegment
        The scaled segments.
    width_ratio : float
        Scaled over reference width (1, c or sqrt(c)): the factor by which the bearing
        width on the ballast changed.
    """
    if not target_mean_area > 0:
        raise ModelError(f"track.sleeper.mean_area must be > 0, got {target_mean_area!r}")
    if rule not in AREA_SCALINGS:
        raise ModelError(f"track.sleeper.area_scaling must be one of {', '.join(AREA_SCALINGS)}, got {rule!r}")
    c = target_mean_area / mean_area(segments)
    fh, fb = {"height": (c, 1.0), "width": (1.0, c), "both": (c**0.5, c**0.5)}[rule]
    scaled = tuple(
        replace(s, height=s.height * fh, top_width=s.top_width * fb, bottom_width=s.bottom_width * fb) for s in segments
    )
    return scaled, fb


def sleeper_segments(track):
    """The half-sleeper segments of a typed track (:class:`railtrack.model.typed.Track`) scaled to
    ``track.sleeper.mean_area`` by ``track.sleeper.area_scaling``, and the width ratio (see
    :func:`scale_segments`)."""
    s = track.sleeper
    return scale_segments(s.segments, s.mean_area, s.area_scaling)
