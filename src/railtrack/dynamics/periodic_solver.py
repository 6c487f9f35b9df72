"""``solver.method: periodic``: the periodic steady state as a registered solver and an ordinary run result.

:class:`PeriodicSolver` runs :func:`railtrack.dynamics.periodic.steady_state` and
:func:`to_interaction_result` lays it out as the :class:`~railtrack.dynamics.result.InteractionResult`
of a wheel crossing the evaluated zone (``evaluation.first_sleeper`` .. ``last_sleeper``, with
``MARGIN_BAYS`` bays before and after): the contact force and the wheel and rail displacements repeat
with the period T = L / v, and the history of sleeper j (bay j) is the one passage history of the
fixed section shifted by the time the wheel needs to reach it. So the zone maxima, the steadiness
check, the NetCDF file, the responses and the study read it like any other run; ``info["solver"]``
says it is a periodic steady state.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np

from railtrack.dynamics import periodic
from railtrack.dynamics.methods import Solver, register_solver
from railtrack.dynamics.periodic import PeriodicSteadyState, steady_state
from railtrack.dynamics.periodic_vehicle import PeriodicVehicleSteadyState, vehicle_steady_state
from railtrack.dynamics.result import InteractionResult
from railtrack.dynamics.stresses import zone_sections
from railtrack.model.typed import Model

__all__ = ["PeriodicSolver", "PeriodicVehicleSolver", "to_interaction_result", "MARGIN_BAYS"]

#: bays of wheel path laid out before the first and after the last evaluated sleeper
MARGIN_BAYS = 4


@dataclass(frozen=True)
class PeriodicTrack:
    """What a result needs of its track: the bay length and the rail (an infinite track has no FE model)."""

    spacing: float
    rail: object
    n_dof: int = 0


@register_solver
class PeriodicSolver(Solver):
    """The steady state on the infinite periodic track: one wheel, smooth (no irregularity, no flat).

    It builds no finite track, wheel path or modes (``finite_track = False``): the driver hands it the
    parsed model (:meth:`run_model`) and checks the result as any other. ``railtrack check`` runs it
    whole: there are no time steps to cut, and one steady state costs about one time-domain step set-up.
    """

    method = "periodic"
    vehicle = False
    finite_track = False
    contact_laws = periodic.CONTACT_LAWS
    excitations = periodic.EXCITATIONS

    @classmethod
    def run_model(cls, model: Model):
        t0 = _time.perf_counter()
        res = to_interaction_result(model, steady_state(model))
        res.info["total_time"] = _time.perf_counter() - t0
        return res


def to_interaction_result(model: Model, steady: PeriodicSteadyState | PeriodicVehicleSteadyState):
    """Lay the steady state out along the wheel path over the evaluated zone.

    With several wheels the path is the first listed wheel's, long enough for every wheel to cross the
    zone with the margin; the other wheels' histories are taken at its instants
    (:meth:`~railtrack.dynamics.periodic_vehicle.PeriodicVehicleSteadyState.on_first_wheel_instants`) and
    ``result.vehicle`` holds every wheel's, as a time-domain vehicle run."""
    S, n = steady.spacing, len(steady.time)
    h = S / n
    sleepers, bays = zone_sections(model)
    vehicle = isinstance(steady, PeriodicVehicleSteadyState)
    ahead = behind = shift = 0
    if vehicle:  # bays the first wheel runs before / after the zone so that every wheel crosses it
        rel = steady.offset - steady.offset[0]
        ahead, behind = int(np.ceil(-rel.min() / S - 1e-9)), int(np.ceil(rel.max() / S - 1e-9))
        shift = int(np.rint(steady.passage_time[len(steady.passage_time) // 2] / (steady.period / n)))
    first = int(sleepers[0]) - MARGIN_BAYS - ahead
    last = int(sleepers[-1]) + MARGIN_BAYS + behind
    steps = np.arange((last - first) * n + 1)
    x = first * S + steps * h
    sample = steps % n  # x = first S + steps h: the (first) wheel over sample (steps mod n) of its bay
    centre = len(steady.passage_time) // 2 - shift  # index of the (first) wheel over the section

    def along(history, positions):  # history of the sections at `positions` [m] while the wheel runs
        offset = np.rint((x[:, None] - positions[None, :]) / h).astype(int)
        # farther than half the Bloch ring the response has decayed to the ring's far end, where it is at
        # most info["periodic_ring_residue"] of its maximum (guarded): hold that value there
        return history[np.clip(centre + offset, 0, len(history) - 1)]

    static = steady.static
    if vehicle:
        per_wheel = {
            name: steady.on_first_wheel_instants(values)[:, sample].T
            for name, values in (
                ("wheel_displacement", steady.wheel_displacement),
                ("rail_displacement", steady.rail_displacement),
                ("static_wheel_displacement", static["wheel_displacement"]),
                ("contact_force", steady.contact_force),
            )
        }
        if model.wheel.contact != "rigid":  # the force from the interpolated compression: >= 0 for Hertz
            delta = per_wheel["wheel_displacement"] - per_wheel["rail_displacement"]
            per_wheel["contact_force"] = contact_force_of(model.wheel, delta)
        per_wheel["contact_force"][:, 0] = steady.contact_force[0, sample]  # the first wheel: its own samples
        out_static = {"wheel_displacement": per_wheel["static_wheel_displacement"][:, 0]}
    else:
        out_static = {"wheel_displacement": static["wheel_displacement"][sample]}
    sig = {}
    for name, where in (
        ("sigma_rail_seat", sleepers * S),
        ("sigma_sleeper_centre", sleepers * S),
        ("sigma_rail", (bays - 0.5) * S),
        ("pad_force", sleepers * S),
    ):
        hist = getattr(steady, name)
        if hist is not None:  # sigma_A and sigma_B of rigid sleepers are absent, as in the time domain
            sig[name] = along(hist, where)
            out_static[name] = along(static[name], where)
    info = dict(steady.info)
    info.update({"n_steps": len(steps) - 1, "n_dof": 0, "solve_time": info["solver_time"]})
    first_wheel = {
        name: per_wheel[name][:, 0] if vehicle else getattr(steady, name)[sample]
        for name in ("wheel_displacement", "rail_displacement", "contact_force")
    }
    res = InteractionResult(
        model=model,
        track=PeriodicTrack(spacing=S, rail=model.track.rail.section),
        time=steps * (steady.period / n),
        wheel_position=x,
        **first_wheel,
        histories=sig,
        static=out_static,
        info=info,
        irregularity=np.zeros(len(steps)),
        sections={"sleeper": sleepers, "bay": bays},
    )
    if vehicle:
        lost = per_wheel["contact_force"] <= 0.0
        info["contact_loss_steps"] = int(np.count_nonzero(lost))
        info["contact_loss_steps_per_wheel"] = [int(c) for c in lost.sum(axis=0)]
        res.vehicle = {
            "wheel_position": x[:, None] - (steady.offset - steady.offset[0])[None, :],
            "wheel_displacement": per_wheel["wheel_displacement"],
            "rail_displacement": per_wheel["rail_displacement"],
            "contact_force": per_wheel["contact_force"],
            "irregularity": np.zeros((len(steps), len(steady.offset))),
            "offset": steady.offset,
            "static_load": steady.static_load,
            "mass": steady.mass,
            "static_wheel_displacement": per_wheel["static_wheel_displacement"],
        }
    else:
        info["contact_loss_steps"] = int(np.count_nonzero(steady.contact_force[sample] <= 0.0))
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    return res


def contact_force_of(wheel, delta):
    """The wheel section's contact law f(delta) (compression delta [m], downwards positive) [N]: Hertz with
    loss of contact or linear (bilateral, as in the time domain)."""
    if wheel.contact == "hertz":
        return wheel.hertz_constant * np.maximum(delta, 0.0) ** 1.5
    return wheel.contact_stiffness * delta


@register_solver
class PeriodicVehicleSolver(PeriodicSolver):
    """The periodic steady state of several wheels (``vehicle.wheels``, optionally ``vehicle.bogie``) on the
    infinite periodic track (:mod:`railtrack.dynamics.periodic_vehicle`), laid out as a vehicle run."""

    vehicle = True

    @classmethod
    def run_model(cls, model: Model):
        t0 = _time.perf_counter()
        res = to_interaction_result(model, vehicle_steady_state(model))
        res.info["total_time"] = _time.perf_counter() - t0
        return res
