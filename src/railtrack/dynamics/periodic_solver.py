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
from railtrack.dynamics.irregularity import rail_profile
from railtrack.dynamics.methods import Solver, register_solver
from railtrack.dynamics.periodic import PeriodicSteadyState, steady_state
from railtrack.dynamics.result import InteractionResult
from railtrack.dynamics.stresses import zone_sections
from railtrack.model.typed import Model

__all__ = ["PeriodicSolver", "PeriodicVehicleSolver", "to_interaction_result", "to_vehicle_result", "MARGIN_BAYS"]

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
    """The steady state on the infinite periodic track: one wheel, a smooth rail or a corrugation periodic in L.
    Several wheels: :class:`PeriodicVehicleSolver`.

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
        res = cls.solve(model)
        res.info["total_time"] = _time.perf_counter() - t0
        return res

    @classmethod
    def refuse(cls, model: Model) -> None:
        periodic.refuse_unsupported(model)  # why (not periodic in L, ...) and the alternative, before the generic

    @staticmethod
    def solve(model: Model):
        """The steady state laid out as a run."""
        return to_interaction_result(model, steady_state(model))


def to_interaction_result(model: Model, steady: PeriodicSteadyState):
    """Lay the steady state out along the wheel path over the evaluated zone."""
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
        ("pad_force", sleepers * S),
    ):
        hist = getattr(steady, name)
        if hist is not None:  # sigma_A and sigma_B of rigid sleepers are absent, as in the time domain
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
        histories=sig,
        static=out_static,
        info=info,
        irregularity=rail_profile(model, x),
        sections={"sleeper": sleepers, "bay": bays},
    )
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    return res


@register_solver
class PeriodicVehicleSolver(PeriodicSolver):
    """The periodic steady state of several wheels (``vehicle.wheels``, optionally ``vehicle.bogie``) on the
    infinite periodic track (:mod:`railtrack.dynamics.periodic_vehicle`), laid out as a vehicle run."""

    vehicle = True

    @classmethod
    def refuse(cls, model: Model) -> None:
        from railtrack.dynamics.periodic_vehicle import refuse_unsupported  # only a vehicle run imports it

        refuse_unsupported(model)

    @staticmethod
    def solve(model: Model):
        from railtrack.dynamics.periodic_vehicle import vehicle_steady_state

        return to_vehicle_result(model, vehicle_steady_state(model))


def to_vehicle_result(model: Model, steady):
    """Lay the steady state of several wheels out as a time-domain vehicle run over the evaluated zone.

    The path is the first listed wheel's, long enough for every wheel to cross the zone with
    ``MARGIN_BAYS`` before and after. Its instants are the union of every wheel's own instants (the ones
    at which it stands over a rail node), so each wheel's contact force and displacements and each
    section's history when a wheel is over it are the steady state's own samples, never interpolated: the
    steps are uneven when the offsets are not multiples of the node spacing, and ``info["time_step"]`` is
    their mean. Between its own instants a wheel's samples are interpolated linearly
    (:meth:`~railtrack.dynamics.periodic_vehicle.PeriodicVehicleSteadyState.at_positions`).
    ``result.vehicle`` holds every wheel's histories, as a time-domain vehicle run.
    """
    S, n = steady.spacing, len(steady.time)
    h = S / n
    sleepers, bays = zone_sections(model)
    rel = (steady.offset - steady.offset[0]) / h  # nodes each wheel runs behind the first
    ahead, behind = int(np.ceil(-rel.min() / n - 1e-9)), int(np.ceil(rel.max() / n - 1e-9))
    first = int(sleepers[0]) - MARGIN_BAYS - ahead
    last = int(sleepers[-1]) + MARGIN_BAYS + behind
    # the fractions of a node step at which some wheel stands over a node (0: the first wheel)
    frac = np.mod(rel, 1.0)
    frac = np.unique(np.where(frac > 1.0 - 1e-9, 0.0, np.round(frac, 12)))
    nodes = np.arange((last - first) * n)
    u = np.r_[(nodes[:, None] + frac[None, :]).ravel(), (last - first) * n]  # the first wheel's position in nodes
    x = first * S + u * h
    wheel_nodes = (first * n + u)[:, None] - rel[None, :]  # every wheel's position in nodes from sleeper 0

    def snap(pos):  # a wheel over a node: exactly its own sample
        near = np.rint(pos)
        return np.where(np.abs(pos - near) < 1e-9, near, pos)

    wheel_nodes = snap(wheel_nodes)
    per_wheel = {
        name: steady.at_positions(values, wheel_nodes)
        for name, values in (
            ("wheel_displacement", steady.wheel_displacement),
            ("rail_displacement", steady.rail_displacement),
            ("contact_force", steady.contact_force),
            ("static_wheel_displacement", steady.static["wheel_displacement"]),
        )
    }
    sig, out_static = {}, {"wheel_displacement": per_wheel["static_wheel_displacement"][:, 0]}
    for name, where in (
        ("sigma_rail_seat", sleepers * n),
        ("sigma_sleeper_centre", sleepers * n),
        ("sigma_rail", (bays - 0.5) * n),
        ("pad_force", sleepers * n),
    ):
        shares = getattr(steady, name)
        if shares is None:  # sigma_A and sigma_B of rigid sleepers are absent, as in the time domain
            continue
        past = wheel_nodes[:, None, :] - np.asarray(where, float)[None, :, None]  # (n_t, n_sec, n_w)
        flat = past.reshape(-1, past.shape[2])
        sig[name] = steady.section_history(shares, flat).reshape(past.shape[:2])
        out_static[name] = steady.section_history(steady.static[name], flat).reshape(past.shape[:2])
    info = dict(steady.info)
    T = steady.period
    info.update(
        {"n_steps": len(u) - 1, "n_dof": 0, "solve_time": info["solver_time"], "time_step": T / (n * len(frac))}
    )
    res = InteractionResult(
        model=model,
        track=PeriodicTrack(spacing=S, rail=model.track.rail.section),
        time=u * (T / n),
        wheel_position=x,
        wheel_displacement=per_wheel["wheel_displacement"][:, 0],
        rail_displacement=per_wheel["rail_displacement"][:, 0],
        contact_force=per_wheel["contact_force"][:, 0],
        histories=sig,
        static=out_static,
        info=info,
        irregularity=np.zeros(len(u)),
        sections={"sleeper": sleepers, "bay": bays},
    )
    lost = per_wheel["contact_force"] <= 0.0
    info["contact_loss_steps"] = int(np.count_nonzero(lost))
    info["contact_loss_steps_per_wheel"] = [int(c) for c in lost.sum(axis=0)]
    res.vehicle = {
        "wheel_position": x[:, None] - (steady.offset - steady.offset[0])[None, :],
        "wheel_displacement": per_wheel["wheel_displacement"],
        "rail_displacement": per_wheel["rail_displacement"],
        "contact_force": per_wheel["contact_force"],
        "irregularity": np.zeros((len(u), len(steady.offset))),
        "offset": steady.offset,
        "static_load": steady.static_load,
        "mass": steady.mass,
        "static_wheel_displacement": per_wheel["static_wheel_displacement"],
    }
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    return res
