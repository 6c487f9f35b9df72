"""The responses railtrack computes: one registry for stresses, NetCDF files, tables and figures.

Every place that names a response (the stress recovery, the NetCDF variables, the columns of
``responses.csv``, the study tables, the figure labels and the workflow schema) reads it from
:data:`RESPONSES`. The values are SI inside (Pa, N, m); ``scale`` and ``display_unit`` only
format numbers for people.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Response:
    """One response of a run.

    Attributes
    ----------
    name : str
        Column name in ``responses.csv`` and the study tables (e.g. ``sigma_rail_seat``).
    symbol : str
        Short symbol for tables (e.g. ``σA``).
    variable : str
        NetCDF history variable (``max_<variable>`` holds its maximum over the evaluated zone).
    dimension : str or None
        Section dimension of the history: ``"sleeper"`` or ``"bay"`` for the section responses
        (one history per section of the evaluated zone), None for the wheel histories (time only).
    unit : str
        SI unit (UDUNITS spelling) of the values.
    long_name : str
        What the value is, for NetCDF ``long_name`` attributes and figure captions.
    scale : float
        Factor from the SI value to the display unit.
    display_unit : str
        Unit shown in tables and figures.
    label : str
        Matplotlib label of the response.
    kind : str
        ``"stress"`` (a bending stress of a section, tension positive), ``"section_force"`` (a force
        in a section of the zone) or ``"wheel"`` (a history of the wheel).

    A section response is computed by the track's operator of the same name
    (:attr:`railtrack.track.assembly.TrackModel.section_operators`); everything after that (zone
    histories, residual terms, static references, maxima, NetCDF variables, the study's tables)
    follows this registry.
    """

    name: str
    symbol: str
    variable: str
    dimension: str | None
    unit: str
    long_name: str
    scale: float
    display_unit: str
    label: str
    kind: str

    @property
    def maximum(self) -> str:
        """NetCDF scalar holding the maximum over time and the evaluated zone."""
        return f"max_{self.variable}"

    def display(self, value: float) -> float:
        """``value`` (SI) in the display unit."""
        return value * self.scale


RESPONSES: dict[str, Response] = {
    r.name: r
    for r in (
        Response(
            "sigma_rail_seat",
            "σA",
            "sigma_rail_seat",
            "sleeper",
            "Pa",
            "sigma_A: sleeper bottom fibre at the rail seat",
            1e-6,
            "MPa",
            r"$\sigma_A$ sleeper, rail seat, bottom",
            "stress",
        ),
        Response(
            "sigma_sleeper_centre",
            "σB",
            "sigma_sleeper_centre",
            "sleeper",
            "Pa",
            "sigma_B: sleeper top fibre at the centre",
            1e-6,
            "MPa",
            r"$\sigma_B$ sleeper centre, top",
            "stress",
        ),
        Response(
            "sigma_rail",
            "σC",
            "sigma_rail",
            "bay",
            "Pa",
            "sigma_C: rail foot midway between sleepers",
            1e-6,
            "MPa",
            r"$\sigma_C$ rail foot, midspan",
            "stress",
        ),
        Response(
            "contact_force",
            "F",
            "contact_force",
            None,
            "N",
            "wheel-rail contact force, compression positive",
            1e-3,
            "kN",
            "contact force",
            "wheel",
        ),
        Response(
            "wheel_displacement",
            "x_a",
            "wheel_displacement",
            None,
            "m",
            "vertical wheel displacement, downwards positive",
            1e3,
            "mm",
            "wheel displacement",
            "wheel",
        ),
        Response(
            "pad_force",
            "F_p",
            "pad_force",
            "sleeper",
            "N",
            "rail-pad force between rail and sleeper, compression positive",
            1e-3,
            "kN",
            "rail-pad force",
            "section_force",
        ),
    )
}

KINDS = ("stress", "section_force", "wheel")
if any(r.kind not in KINDS for r in RESPONSES.values()):
    raise ValueError(f"Response.kind must be one of {KINDS}")

#: the three bending stresses, in the paper's order A, B, C
STRESSES: tuple[str, ...] = tuple(n for n, r in RESPONSES.items() if r.kind == "stress")
#: every response with one history per section of the zone (stresses and section forces)
SECTION_RESPONSES: tuple[str, ...] = tuple(n for n, r in RESPONSES.items() if r.dimension is not None)
#: the responses of the study's main tables and of the steadiness check
MAIN_RESPONSES: tuple[str, ...] = STRESSES + ("contact_force",)


def response(name: str) -> Response:
    """The registry entry of ``name``; a clear error for an unknown name."""
    try:
        return RESPONSES[name]
    except KeyError:
        raise KeyError(f"unknown response {name!r}; railtrack computes {', '.join(RESPONSES)}") from None
