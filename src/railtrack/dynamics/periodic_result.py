"""The periodic steady state as an ordinary run result (the one adapter between the two).

:func:`simulate_periodic` runs :func:`railtrack.dynamics.periodic.steady_state` and lays it out as
the :class:`railtrack.dynamics.interaction.InteractionResult` of a wheel crossing the evaluated zone
(``evaluation.first_sleeper`` .. ``last_sleeper``, with ``MARGIN_BAYS`` bays before and after): the
contact force and the wheel and rail displacements repeat with the period T = L / v, and the stress
history of sleeper j (bay j) is the one passage history of the fixed section shifted by the time the
wheel needs to reach it. So the zone maxima, the steadiness check, the NetCDF file, the responses and
the study read it like any other run; ``info["solver"]`` says it is a periodic steady state.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np

from railtrack.dynamics.periodic import PeriodicSteadyState, steady_state
from railtrack.dynamics.stresses import zone_sections
from railtrack.model.typed import Model, parse_model

__all__ = ["simulate_periodic", "to_interaction_result", "MARGIN_BAYS"]

#: bays of wheel path laid out before the first and after the last evaluated sleeper
MARGIN_BAYS = 4


@dataclass(frozen=True)
class PeriodicTrack:
    """What a result needs of its track: the bay length and the rail (an infinite track has no FE model)."""

    spacing: float
    rail: object
    n_dof: int = 0


def simulate_periodic(model: Model | dict):
    """``solver.method: periodic``: the steady state as an :class:`~railtrack.dynamics.interaction.InteractionResult`."""
    from railtrack.dynamics.interaction import check_run

    t0 = _time.perf_counter()
    model = parse_model(model)
    steady = steady_state(model)
    res = to_interaction_result(model, steady)
    res.info["total_time"] = _time.perf_counter() - t0
    check_run(res)
    return res


def to_interaction_result(model: Model, steady: PeriodicSteadyState):
    """Lay the steady state out along the wheel path over the evaluated zone."""
    from railtrack.dynamics.interaction import InteractionResult

    S, n = steady.spacing, len(steady.time)
    h = S / n
    sleepers, bays = zone_sections(model)
    first, last = int(sleepers[0]) - MARGIN_BAYS, int(sleepers[-1]) + MARGIN_BAYS
    steps = np.arange((last - first) * n + 1)
    x = first * S + steps * h
    sample = steps % n  # x = first S + steps h: the wheel over sample (steps mod n) of its bay
    centre = len(steady.passage_time) // 2

    def along(history, positions):  # history of the sections at `positions` [m] while the wheel runs
        offset = np.rint((x[:, None] - positions[None, :]) / h).astype(int)
        # farther than half the Bloch ring the response has decayed to the ring's far end, where it is at
        # most info["periodic_ring_residue"] of its maximum (guarded): hold that value there
        return history[np.clip(centre + offset, 0, len(history) - 1)]

    static = steady.static
    out_static = {"wheel_displacement": static["wheel_displacement"][sample]}
    sig = {}
    for name, where in (
        ("sigma_rail_seat", sleepers * S),
        ("sigma_sleeper_centre", sleepers * S),
        ("sigma_rail", (bays - 0.5) * S),
    ):
        hist = getattr(steady, name)
        if hist is None:
            sig[name] = None
            continue
        sig[name] = along(hist, where)
        out_static[name] = along(static[name], where)
    info = dict(steady.info)
    info.update(
        {
            "n_steps": len(steps) - 1,
            "n_dof": 0,
            "solve_time": info["solver_time"],
            "contact_loss_steps": int(np.count_nonzero(steady.contact_force[sample] <= 0.0)),
        }
    )
    res = InteractionResult(
        model=model,
        track=PeriodicTrack(spacing=S, rail=model.track.rail.section),
        time=steps * (steady.period / n),
        wheel_position=x,
        wheel_displacement=steady.wheel_displacement[sample],
        rail_displacement=steady.rail_displacement[sample],
        contact_force=steady.contact_force[sample],
        sigma_rail_seat=sig["sigma_rail_seat"],
        sigma_sleeper_centre=sig["sigma_sleeper_centre"],
        sigma_rail=sig["sigma_rail"],
        static=out_static,
        info=info,
        irregularity=np.zeros(len(steps)),
        sections={"sleeper": sleepers, "bay": bays},
    )
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    return res
