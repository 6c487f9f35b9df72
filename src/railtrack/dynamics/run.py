"""One driver for every run: :func:`simulate`, one wheel or a vehicle over one track model.

The prologue (track model, wheel paths, contact law, zone operators, path flexibilities,
guards) and the epilogue (static references, contact-loss bookkeeping, the checks after the
run) are written here once; the solvers beneath (:mod:`railtrack.dynamics.solvers` for one
wheel, :mod:`railtrack.dynamics.vehicle` for several) only integrate. A solver without a finite
track (:mod:`railtrack.dynamics.periodic_solver`, ``finite_track = False``) gets the parsed model
only; its result gets the same checks after the run.
"""

from __future__ import annotations

import time as _time
import warnings

import numpy as np

import railtrack.dynamics.periodic_solver  # noqa: F401  (registers solver.method: periodic)
import railtrack.dynamics.solvers  # noqa: F401  (registers the single-wheel solvers; a new solver's module goes here)
from railtrack.dynamics import guards
from railtrack.dynamics.contact import ContactLaw, contact_law
from railtrack.dynamics.methods import solver_for
from railtrack.dynamics.path import PathFlexibility, WheelPath
from railtrack.dynamics.result import InteractionResult
from railtrack.dynamics.stresses import section_histories, steadiness, zone_operators
from railtrack.dynamics.vehicle import VehiclePath, static_vehicle_references
from railtrack.model.budget import check_budget
from railtrack.model.typed import Model, parse_model
from railtrack.runtime.threads import with_limited_blas
from railtrack.track.assembly import TrackModel


def static_references(track: TrackModel, path: WheelPath, contact: ContactLaw, F0: float, flex: PathFlexibility):
    """Static wheel displacement and stress influence lines along the path.

    Returns a dict with ``wheel_displacement`` (n_t,) for F0 standing at X(t), and the
    static stresses of the evaluated sections at every step (for the quasi-static check;
    their maxima over the path per section are the normalisers of the paper's Fig. 2).
    """
    x_stat = (flex.point(flex.Kinv_blocks) + path.g_elem) * F0 + contact.deformation(F0)
    out = {"wheel_displacement": x_stat}
    line = {name: flex.influence(KD) * F0 for name, KD in flex.Kinv_DT.items()}
    out.update(section_histories(line, flex.side))
    return out


@with_limited_blas
def simulate(model: Model | dict, steps: int | None = None) -> InteractionResult:
    """Run one wheel (or the wheels of ``vehicle.wheels``) over one track model (:func:`_simulate`).

    The accuracy warnings the run raised are issued as usual and also kept in the result:
    ``info["accuracy_warnings"]`` (their texts, one per line; empty if none) and
    ``info["n_accuracy_warnings"]``, written to the run's NetCDF file as ``info_*`` attributes.
    """
    messages = []
    with guards.recorded_accuracy_warnings(messages):
        res = _simulate(model, steps)
    res.info["n_accuracy_warnings"] = len(messages)
    res.info["accuracy_warnings"] = "\n".join(messages)
    return res


def _simulate(model: Model | dict, steps: int | None = None) -> InteractionResult:
    """Run one wheel (or the wheels of ``vehicle.wheels``) over one track model.

    Parameters
    ----------
    model : Model or mapping
        A parsed :class:`~railtrack.model.typed.Model`, or a model mapping
        (``railtrack.model.parameters``), parsed and validated here, once.
    steps : int, optional
        Integrate only the first ``steps`` time steps (``railtrack check``); every guard
        before the run still looks at the whole path.

    Returns
    -------
    InteractionResult
        With several wheels, the 1-D wheel histories are the first listed wheel's;
        ``result.vehicle`` holds every wheel's, (n_t, n_wheels); the stresses and their static
        references are those of all wheels together.
    """
    model = parse_model(model)
    check_budget(model)  # memory and time estimated before anything is allocated
    solver_class = solver_for(model)
    if not solver_class.finite_track:  # no finite track, path or modes to build: nothing to cut for a check
        res = solver_class.run_model(model)
        check_run(res)
        return res
    t0 = _time.perf_counter()
    track = TrackModel(model)
    if solver_class.vehicle:
        path = VehiclePath(track, model)
        paths, models = path.paths, path.models
    else:
        path = WheelPath(track, model)
        paths, models = [path], [model]
    contact = contact_law(model.wheel)
    info = {
        "assembly_time": _time.perf_counter() - t0,
        "n_dof": track.n_dof,
        "n_steps": len(path) - 1,
        "time_step": path.dt,
    }
    if solver_class.vehicle:
        info["n_wheels"] = len(paths)
    t1 = _time.perf_counter()
    ops, sections = zone_operators(track, model)
    flexes = [PathFlexibility(track, p, ops, sections) for p in paths]
    info["flexibility_time"] = _time.perf_counter() - t1
    for m, p in zip(models, paths):  # every wheel's step against its contact, irregularity, rail mesh
        info.update(guards.check_path(m, p))
    solver = solver_class(track, path, model, contact, info, ops, flexes)
    info.update(solver.guard())
    if steps is not None:  # railtrack check: a short run through the same code
        solver.keep_first_steps(steps + 1)
    res = solver.run()
    res.sections = sections
    if steps is None:
        info.update(solver.check_accuracy(res))  # a cheap second solution, compared
    t1 = _time.perf_counter()
    if solver_class.vehicle:
        res.static = static_vehicle_references(track, path, contact, flexes)
        res.vehicle["static_wheel_displacement"] = res.static.pop("vehicle_wheel_displacement")
    else:
        res.static = static_references(track, path, contact, model.wheel.static_load, flexes[0])
    info["static_time"] = _time.perf_counter() - t1
    truncated = None if model.solver.residual else solver.truncated_static_stresses(model.wheel.static_load)
    if truncated is not None:
        _warn_truncation_bias(res, truncated)
    info["total_time"] = _time.perf_counter() - t0
    forces = res.contact_force[:, None] if res.vehicle is None else res.vehicle["contact_force"]
    lost = (forces <= 0.0) & (path.load_factor[:, None] > 0.0)
    info["contact_loss_steps"] = int(np.count_nonzero(lost))
    if solver_class.vehicle:
        info["contact_loss_steps_per_wheel"] = [int(c) for c in lost.sum(axis=0)]
    info["contact_loss_intervals"] = res.contact_loss_intervals()
    check_run(res, shortened=steps is not None)
    return res


def check_run(res, shortened: bool = False):
    """After a run: finite histories and plausibility (guards), then the steadiness of the zone maxima.

    A shortened run (``railtrack check``) has no zone maxima to judge, so it skips the steadiness check.
    """
    guards.check_result(res)
    if shortened:
        return
    info = res.info
    info.update(steadiness(res))
    if not info["steady"]:
        warnings.warn(
            f"zone maxima not steady ({info['steady_flags']}): a start-up transient or end effect exceeds "
            f"evaluation.steady_tolerance = {res.model.evaluation.steady_tolerance:g} of the maximum; lengthen "
            "solver.ramp_length / the run-in or move the evaluated zone away from the ends",
            guards.RailtrackAccuracyWarning,
            stacklevel=3,
        )


def _warn_truncation_bias(res, truncated):
    """solver.residual = false: the kept modes' share of the static stresses, in info and a warning.

    Without the residual terms the stresses are the kept modes' sum only; the static
    part the truncated modes carry is missing, and the kept modes' sum oscillates about
    the static stress distribution (80 mode pairs on the centre-point track: sigma_C
    0.50 x, sigma_A 1.25 x, sigma_B 2.3 x the full static maxima; the dynamic maxima
    come out at 0.50 x, 1.30 x and 2.4 x their static values). The ratio of the kept
    modes' static stress maximum to the full static one over the evaluated zone
    measures that bias for this run.
    """
    ratios = {}
    for name, sig in truncated.items():  # both hold the zone's sections only
        ratios[name] = float(sig.max() / res.static[name].max())
        res.info[f"truncation_static_ratio_{name}"] = ratios[name]
    listing = ", ".join(f"{k} {v:.2f}" for k, v in ratios.items())
    warnings.warn(
        f"solver.residual = false: the {res.info['n_mode_pairs']:g} kept mode pairs give this multiple of the "
        f"static stresses ({listing}); the stresses are off by these factors. Use solver.residual = true for stresses",
        guards.RailtrackAccuracyWarning,
        stacklevel=3,
    )
