"""The result of one run: histories at every time step (:class:`InteractionResult`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railtrack.dynamics.stresses import section_histories
from railtrack.model.responses import SECTION_RESPONSES
from railtrack.model.typed import Model
from railtrack.track.assembly import TrackModel


@dataclass
class InteractionResult:
    """Histories at every time step of one run (all SI).

    ``histories`` holds the section responses keyed by response name
    (:data:`railtrack.model.responses.SECTION_RESPONSES`: the stresses ``sigma_*`` and any section
    force), each (n_t, n_sections) over the sleepers / bays of the evaluated zone (their numbers in
    ``sections["sleeper"]`` and ``sections["bay"]``), at every step, so that the maxima of
    :mod:`railtrack.dynamics.stresses` see every step; ``static[name]`` the same columns. A response
    the track does not compute (sigma_A, sigma_B of rigid sleepers) is absent. ``result.<name>``
    reads ``histories[name]`` (None when absent).
    """

    model: Model
    track: TrackModel
    time: np.ndarray
    wheel_position: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    contact_force: np.ndarray
    histories: dict
    static: dict
    info: dict = field(default_factory=dict)
    irregularity: np.ndarray | None = None
    sections: dict = field(default_factory=dict)
    load_factor: np.ndarray | None = None  # applied fraction of the static wheel load (solver.start: ramp)
    vehicle: dict | None = None  # vehicle.wheels: per-wheel histories (n_t, n_wheels), railtrack.dynamics.vehicle

    def __getattr__(self, name):
        if name in SECTION_RESPONSES:  # result.sigma_rail_seat etc.: the section history of that name
            return self.__dict__.get("histories", {}).get(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @property
    def contact_lost(self):
        """Steps without contact force under a (partly) applied wheel load."""
        lost = self.contact_force <= 0.0
        return lost if self.load_factor is None else lost & (self.load_factor > 0.0)

    def contact_loss_intervals(self):
        """Wheel positions [m] where contact was lost and recovered: [(x_lost, x_recovered), ...]."""
        lost = self.contact_lost
        edges = np.flatnonzero(np.diff(np.concatenate([[False], lost, [False]]).astype(int)))
        x = self.wheel_position
        return [(float(x[a]), float(x[min(b, len(x) - 1)])) for a, b in zip(edges[::2], edges[1::2])]


def wheel_result(track, path, model, x_a, w_rail, F, sig, info, side):
    """The result of one wheel: ``sig`` the zone operators' outputs (railtrack.dynamics.stresses)."""
    return InteractionResult(
        model=model,
        track=track,
        time=path.time,
        wheel_position=path.x,
        wheel_displacement=x_a,
        rail_displacement=w_rail,
        contact_force=F,
        histories=section_histories(sig, side),
        static={},
        info=info,
        irregularity=path.r,
        load_factor=path.load_factor,
    )
