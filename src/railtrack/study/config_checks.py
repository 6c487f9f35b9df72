"""Checks of a study config that need its run models, made when the workflow reads the config (before any job).

The schema (:mod:`railtrack.study.config_keys`) bounds each value on its own; some options are usable
only within limits that depend on the study's models. Each limit here is the one the job itself would
apply, taken from the same guard or budget, so that a value the job would refuse stops the config
check with the key, the value and what is allowed:

- ``solver_check.time_step``: every direct run must fit the machine's memory
  (:func:`railtrack.model.budget.estimate`, :func:`~railtrack.model.budget.machine_memory`) and move the
  wheel at most :data:`~railtrack.dynamics.guards.MAX_TRAVEL_PER_ELEMENT` rail elements per step;
- ``speed_sweep.max_time_step``: the cap must resolve the wheel-on-contact resonance
  (:data:`~railtrack.dynamics.guards.MIN_STEPS_PER_PERIOD` steps per period, the guard's own rule) and
  keep the travel per step within the same limit at the slowest speed of the sweep;
- ``followup.grid``: ``grid^k`` within the optimum search's budget
  (:data:`railtrack.doe.response_surface.MAX_GRID_POINTS`);
- ``base_model.irregularity.file``: a profile CSV every run can read, with a message naming the study key
  (:func:`railtrack.io.studyconfig.read_config_file` takes a relative path relative to the config file).
"""

from __future__ import annotations

import math

from railtrack.doe.response_surface import MAX_GRID_POINTS, max_grid
from railtrack.dynamics.contact import contact_stiffness
from railtrack.dynamics.guards import (
    MAX_TRAVEL_PER_ELEMENT,
    MIN_STEPS_PER_PERIOD,
    contact_step_limit,
    travel_step_limit,
    wheel_contact_resonance,
)
from railtrack.errors import ModelError
from railtrack.model.budget import estimate, machine_memory
from railtrack.model.files import load_profile
from railtrack.model.parameters import set_value
from railtrack.model.typed import Model, parse_model
from railtrack.study.solver_check import direct_model


def contact_period_limit(model: Model) -> float:
    """The step guard's contact limit for ``model`` (inf for LSODA, which picks its own steps)."""
    if model.solver.method == "modal" and model.solver.integrator == "lsoda":
        return math.inf
    return contact_step_limit(wheel_contact_resonance(model, contact_stiffness(model.wheel)))


def check_solver_check(config: dict, models: dict) -> None:
    """``solver_check.time_step``: each design run with the direct solver fits in memory and passes the step guard."""
    step = config["solver_check"]["time_step"]
    where = f"solver_check.time_step = {step:g} s"
    total, _ = machine_memory()
    for run, m in models.items():
        try:
            model = parse_model(direct_model(m, step))
        except ModelError:
            continue  # a model the direct solver refuses whatever the step (its job says why); not this key's fault
        limit = travel_step_limit(model, model.wheel.speed)
        if step > limit:
            raise ModelError(
                f"{where}: the direct run {run} would move the wheel more than {MAX_TRAVEL_PER_ELEMENT[0]:g} rail "
                f"elements per step, which its step guard refuses; allowed: at most {limit:.3g} s"
            )
        e = estimate(model)
        if math.isfinite(total) and e["memory"] > total:
            smallest = step * e["memory"] / total  # the per-step histories dominate a run this long
            raise ModelError(
                f"{where}: the direct run {run} would take {e['n_steps']:.3g} steps and about "
                f"{e['memory'] / 1e9:.3g} GB, more than the machine's {total / 1e9:.3g} GB (its memory budget "
                f"refuses it); allowed: a step of about {smallest:.2g} s or more"
            )


def check_speed_sweep(config: dict, models: dict) -> None:
    """``speed_sweep.max_time_step``: the cap on the sweep's scaled step resolves the contact and the rail mesh."""
    sw = config["speed_sweep"]
    if not sw["constant_step_length"]:
        return  # the cap is not used: every sweep run keeps the study's steps
    cap = sw["max_time_step"]
    slowest = min(float(v) for v in sw["speeds_kmh"])
    limits = []
    for m in models.values():
        model = parse_model(set_value(m, "wheel.speed", slowest / 3.6))
        limits.append((contact_period_limit(model), "the wheel-on-contact resonance"))
        limits.append((travel_step_limit(model, slowest / 3.6), f"the rail elements at {slowest:g} km/h"))
    limit, what = min(limits)
    if cap > limit:
        raise ModelError(
            f"speed_sweep.max_time_step = {cap:g} s: a sweep step that long would not resolve {what} (the step "
            f"guard of every run: at least {MIN_STEPS_PER_PERIOD:g} steps per contact period, at most "
            f"{MAX_TRAVEL_PER_ELEMENT[0]:g} rail elements per step); allowed: at most {limit:.3g} s"
        )


def check_followup(config: dict) -> None:
    """``followup.grid``: the optimum search's grid of ``grid^k`` points within its budget."""
    fu = config["followup"]
    k = fu["n_factors"] if fu["factors"] == "auto" else len(fu["factors"])
    if fu["grid"] ** k > MAX_GRID_POINTS:
        raise ModelError(
            f"followup.grid = {fu['grid']}: the optimum search over {k} factors would evaluate {fu['grid']}^{k} = "
            f"{float(fu['grid']) ** k:.3g} points, more than its budget of {MAX_GRID_POINTS:g}; allowed for {k} "
            f"factors: 3 .. {max_grid(k)}"
        )


def check_late_options(config: dict, models: dict) -> None:
    """The checks of the opt-in targets' options, on a validated config (defaults filled) and its run models
    (:func:`check_profile` comes first, before the run models are made)."""
    check_solver_check(config, models)
    check_speed_sweep(config, models)
    check_followup(config)


def check_profile(config: dict) -> None:
    """``base_model.irregularity.file``: a profile every run can read (read here once, as each run reads it)."""
    irr = (config.get("base_model") or {}).get("irregularity") or {}
    path = irr.get("file") if isinstance(irr, dict) else None
    if not isinstance(path, str):
        return
    try:
        load_profile(path)
    except ModelError as e:
        raise ModelError(
            f"base_model.{e}; allowed: a CSV file of x [m], dip [m] (a relative path is taken relative to the "
            "config file that names it)"
        ) from None
