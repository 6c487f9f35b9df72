"""The keys of the track section (``track``, ``track.rail``, ``.pad``, ``.sleeper``, ``.ballast``), each declared once.

See :mod:`railtrack.model.declare`; the other sections are in :mod:`railtrack.model.keys`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from railtrack.model.declare import key, section
from railtrack.model.sections import DEFAULT_SLEEPER_SEGMENTS, RailSection, SleeperSegment

#: the Sh1 sleeper's trapezoidal sections (railtrack.model.sections.DEFAULT_SLEEPER_SEGMENTS) as key mappings
_SEGMENTS_DEFAULT = [asdict(seg) for seg in DEFAULT_SLEEPER_SEGMENTS]
_SEGMENT_KEYS = ({"length", "width", "height"}, {"length", "top_width", "bottom_width", "height"})


@dataclass(frozen=True)
class Rail:
    """``track.rail``: the rail beam. ``section`` is the resolved cross-section (catalogue
    rail, interpolation between two, or explicit properties)."""

    section: RailSection = key(
        "rail",
        "R65",
        "",
        "catalogue rail (R65, R75, UIC60), {between: [R65, R75], fraction: f}, or explicit properties (factor C)",
    )
    youngs_modulus: float = key(
        "number", 2.1e11, "Pa", "Young's modulus of rail steel", minimum=0, exclusive_minimum=True
    )
    shear_modulus: float = key("number", 8.1e10, "Pa", "shear modulus of rail steel", minimum=0, exclusive_minimum=True)
    shear_coefficient: float = key(
        "number",
        0.4,
        "1",
        "Timoshenko shear coefficient kappa of the rail section",
        minimum=0,
        exclusive_minimum=True,
        maximum=1,
    )
    theory: str = key("choice", "timoshenko", "", "rail beam theory", choices=("timoshenko", "euler-bernoulli"))
    left_end: str = key(
        "choice", "clamped", "", "rail condition at x = 0 (paper: fixed)", choices=("clamped", "pinned", "free")
    )
    right_end: str = key(
        "choice",
        "free",
        "",
        "rail condition at x = n_bays*S (paper: free over the last sleeper)",
        choices=("clamped", "pinned", "free"),
    )
    elements_per_bay: int = key(
        "integer",
        4,
        "1",
        "rail elements per sleeper bay (even, so a node lies midway between sleepers)",
        minimum=2,
    )


@dataclass(frozen=True)
class Pad:
    """``track.pad``: the rail pads (point spring-dampers or a distributed layer)."""

    stiffness: float = key(
        "number", 2.0e8, "N/m", "rail pad stiffness k_pad (factor D)", minimum=0, exclusive_minimum=True
    )
    damping: float = key("number", 4.0e4, "N s/m", "rail pad viscous damping c_pad (factor E)", minimum=0)
    model: str = key(
        "choice",
        "point",
        "",
        "pad as a discrete spring-damper at the sleeper position (paper), or spread uniformly over track.pad.width along the rail (Winkler layer between the rail and the rail seat; same total stiffness and damping)",
        choices=("point", "distributed"),
    )
    width: float = key(
        "number",
        0.15,
        "m",
        "length along the rail over which a distributed pad acts (pad.model: distributed); at most the sleeper spacing; 4 rail elements per 0.5 m bay give maxima within 1 %, 8 within 0.2 %",
        minimum=0,
        exclusive_minimum=True,
    )


@dataclass(frozen=True)
class Sleeper:
    """``track.sleeper``: the half sleeper; ``segments`` as given (before scaling to ``mean_area``)."""

    model: str = key(
        "choice",
        "beam",
        "",
        "half sleeper as a Timoshenko beam on Winkler ballast, or as a rigid mass on a discrete spring-damper",
        choices=("beam", "rigid"),
    )
    mean_area: float = key(
        "number",
        0.0405,
        "m^2",
        "mean cross-sectional area of the half sleeper A_sleeper (factor A); the segments are scaled to it by area_scaling",
        minimum=0,
        exclusive_minimum=True,
    )
    area_scaling: str = key(
        "choice",
        "height",
        "",
        "how the segments are scaled to mean_area: heights (W ~ A^2, I ~ A^3), widths (W, I ~ A; the ballast bed follows the width) or both by the square root (W ~ A^1.5, I ~ A^2)",
        choices=("height", "width", "both"),
    )
    segments: tuple[SleeperSegment, ...] = key(
        "segments",
        _SEGMENTS_DEFAULT,
        "m",
        "five uniform segments from the sleeper centre outwards, each {length, top_width, bottom_width, height} (trapezoid) or {length, width, height} (rectangle); default the Sh1 sleeper, scaled to mean_area",
    )
    rail_seat: float = key(
        "number",
        0.80,
        "m",
        "distance from the sleeper centre to the rail seat (1520 mm gauge)",
        minimum=0,
        exclusive_minimum=True,
    )
    centre_portion: float = key(
        "number",
        0.35,
        "m",
        "half length of the centre portion under which k_centre acts (0.7 m full)",
        minimum=0,
    )
    youngs_modulus: float = key(
        "number", 3.8e10, "Pa", "Young's modulus of the sleeper concrete", minimum=0, exclusive_minimum=True
    )
    poisson_ratio: float = key(
        "number", 0.2, "1", "Poisson's ratio of the concrete (G = E / (2 (1 + nu)))", minimum=0, maximum=0.5
    )
    density: float = key(
        "number", 2450.0, "kg/m^3", "density of the sleeper concrete", minimum=0, exclusive_minimum=True
    )
    shear_coefficient: float = key(
        "number",
        5.0 / 6.0,
        "1",
        "Timoshenko shear coefficient of the rectangular sleeper section",
        minimum=0,
        exclusive_minimum=True,
        maximum=1,
    )
    elements_per_segment: int = key(
        "integer",
        2,
        "1",
        "beam elements per interval between segment boundaries, centre-portion edge and rail seat",
        minimum=1,
    )
    rigid_mass: float | None = key(
        "number",
        None,
        "kg",
        "mass of the rigid half sleeper (rigid model); default: the beam sleeper's mass",
        minimum=0,
        exclusive_minimum=True,
        nullable=True,
    )


@dataclass(frozen=True)
class Ballast:
    """``track.ballast``: the damped Winkler bed (or discrete supports of rigid sleepers)."""

    stiffness_centre: float = key(
        "number",
        2.5e7,
        "N/m per m",
        "ballast bed stiffness under the sleeper centre portion k_centre (factor F)",
        minimum=0,
    )
    stiffness_end: float = key(
        "number",
        6.0e7,
        "N/m per m",
        "ballast bed stiffness under the rail-carrying portion k_end (factor G)",
        minimum=0,
        exclusive_minimum=True,
    )
    damping: float = key(
        "number",
        6.25e4,
        "N s/m per m",
        "ballast viscous damping c_ball over the whole sleeper length (factor H)",
        minimum=0,
    )
    follows_sleeper_width: bool = key(
        "bool",
        True,
        "",
        "the per-metre bed stiffness and damping are those of the reference segments; when area_scaling changes the sleeper width they scale with it (bed modulus x bearing width)",
    )
    end_sleeper_stiffness_factor: float = key(
        "number",
        2.0,
        "1",
        "stiffness multiplier for the foundation of the rightmost (free) sleeper",
        minimum=0,
        exclusive_minimum=True,
    )
    rigid_stiffness: float | None = key(
        "number",
        None,
        "N/m",
        "discrete ballast stiffness per rigid sleeper; default: integral of the bed stiffness",
        minimum=0,
        exclusive_minimum=True,
        nullable=True,
    )
    rigid_damping: float | None = key(
        "number",
        None,
        "N s/m",
        "discrete ballast damping per rigid sleeper; default: integral of the bed damping",
        minimum=0,
        nullable=True,
    )


@dataclass(frozen=True)
class Track:
    """``track``: the half track."""

    n_bays: int = key("integer", 36, "1", "number of sleeper bays (and sleepers) in the half-track model", minimum=2)
    sleeper_spacing: float = key(
        "number", 0.50, "m", "sleeper distance S (factor B)", minimum=0, exclusive_minimum=True
    )
    rail: Rail = section(Rail)
    pad: Pad = section(Pad)
    sleeper: Sleeper = section(Sleeper)
    ballast: Ballast = section(Ballast)

    @property
    def length(self) -> float:
        """Rail length n_bays * sleeper_spacing [m]."""
        return self.n_bays * self.sleeper_spacing
