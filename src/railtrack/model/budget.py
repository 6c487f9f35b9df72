"""Memory and time of a run estimated from the model before anything is allocated.

:func:`check_budget` is called by :func:`railtrack.dynamics.run.simulate` right after the model
is parsed, before the track is assembled. It estimates the degrees of freedom, the mode pairs and the
time steps from the model keys alone, then the peak memory of the largest arrays (per-step histories and
stress histories, the modal basis and its eigensolver workspace, the factorised stiffness, the
flexibility batches) and the time (modal analysis, time stepping, stress recovery), with constants
measured on the centre-point track (docs/guards.md). A run whose estimate exceeds the machine's memory is
refused naming the estimate and the key that drives it; a run estimated above a minute is warned about.
The estimates are order-of-magnitude figures (within a factor of about 2 on the models measured), meant to
stop a run that cannot fit before it takes the machine down, not to predict its cost.
"""

from __future__ import annotations

import math
import os
import warnings

#: seconds above which a run is warned about
WARN_SECONDS = 60.0
#: time constants [s] measured on the centre-point track (1188 DOFs, 116 pairs, 9720 steps), unloaded machine
SECONDS_PER_MODAL_UNIT = 3.0e-8  # modal analysis per n_dof x r x (r + 20)
SECONDS_PER_STEP_MODE = 2.0e-7  # exponential integrator per step and mode pair
SECONDS_PER_STEP_MODE_LSODA = 2.0e-5  # LSODA per step and mode pair (varies tenfold with the tolerances)
SECONDS_PER_STEP_DOF = 2.5e-7  # direct Newmark solver per step and DOF
SECONDS_PER_STEP_MODE_SECTION = 1.0e-8  # stress recovery per step, mode pair and stress section


class RailtrackCostWarning(UserWarning):
    """A run that will take long (the message gives the estimate and the keys that drive it)."""


def _limits() -> list[float]:
    """The process's address-space limit and its cgroup's memory limit [bytes], where set."""
    out = []
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        if soft not in (resource.RLIM_INFINITY, -1) and soft > 0:
            out.append(float(soft))
    except (ImportError, OSError, ValueError):
        pass
    try:
        with open("/sys/fs/cgroup/memory.max") as fh:
            text = fh.read().strip()
        if text.isdigit():
            out.append(float(text))
    except OSError:
        pass
    return out


def machine_memory() -> tuple[float, float]:
    """(total, available) memory of the machine [bytes], at most the process's address-space and cgroup
    limits; from /proc/meminfo, else sysconf."""
    total = avail = float("nan")
    try:
        with open("/proc/meminfo") as fh:
            info = {line.split(":")[0]: float(line.split()[1]) * 1024 for line in fh if ":" in line}
        total, avail = info.get("MemTotal", total), info.get("MemAvailable", info.get("MemFree", avail))
    except (OSError, ValueError, IndexError):
        try:
            total = avail = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
        except (ValueError, OSError, AttributeError):
            pass
    for limit in _limits():
        total, avail = min(total, limit), min(avail, limit)
    return total, avail


#: the periodic steady state: seconds per frequency and sample of its window (kernel, supports, sections),
#: measured on the centre point (1025 frequencies x 64 samples, 35 ms unloaded)
SECONDS_PER_PERIODIC_UNIT = 5.0e-7


def vehicle_span_bays(model) -> int:
    """The vehicle's length in whole bays (first to last wheel; 0 for one wheel): what its periodic ring adds."""
    if model.vehicle.wheels is None:
        return 0
    offsets = [wh.offset for wh in model.vehicle.wheels]
    return math.ceil((max(offsets) - min(offsets)) / model.track.sleeper_spacing - 1e-9)


def estimate_periodic(model, n_bays: int | None = None) -> dict:
    """Sizes, peak memory [bytes] and time [s] of a periodic steady state (``solver.method: periodic``).

    It has no track mesh, modes or time steps: its size is the window of frequencies, (Bloch phases x samples
    per period) / 2, each with the free rail's sub-Bloch waves (samples), at most ``MAX_RING_DOUBLINGS``
    doublings of the phases (railtrack.dynamics.periodic), the wheels' dense harmonic balance, and with
    distributed pads the pad zone's Woodbury block per frequency. ``n_bays``: the single wheel's Bloch phases
    (default ``solver.periodic_bays``; the doubling checks each longer ring with it before it runs)."""
    t, s = model.track, model.solver
    bays = s.periodic_bays if n_bays is None else int(n_bays)
    n = s.periodic_samples
    span = vehicle_span_bays(model)
    n_wheels = len(model.vehicle.wheels) if model.vehicle.wheels is not None else 1
    frequencies = (bays + span) * n // 2 + 1  # the doubling of the ring checks each longer one (periodic.py)
    memory = 16.0 * frequencies * n * 12 + 8.0 * 4 * (n_wheels * n) ** 2
    zone = 0
    if t.pad.model == "distributed":
        zone = 2 * (2 * math.ceil(0.5 * t.pad.width / (t.sleeper_spacing / n)) + 1)
        memory += 16.0 * frequencies * zone * zone * 4
    seconds = SECONDS_PER_PERIODIC_UNIT * frequencies * n * (1 + zone * zone / 64.0)
    return {"n_frequencies": frequencies, "pad_zone": zone, "memory": memory, "seconds": seconds}


def estimate(model) -> dict:
    """Sizes, peak memory [bytes] and time [s] of a run of a parsed model (module docstring)."""
    if model.solver.method == "periodic":
        return estimate_periodic(model)
    t, w, s, ev = model.track, model.wheel, model.solver, model.evaluation
    n_bays = t.n_bays
    rail_dofs = 2 * (n_bays * t.rail.elements_per_bay + 1)
    if t.sleeper.model == "beam":
        sleeper_dofs = n_bays * (2 * (5 * t.sleeper.elements_per_segment + 3) - 1)
    else:
        sleeper_dofs = n_bays
    n_dof = rail_dofs + sleeper_dofs
    n_wheels = len(model.vehicle.wheels) if model.vehicle.wheels is not None else 1
    duration = max((w.exit_bay - w.entry_bay) * t.sleeper_spacing / w.speed, 0.0)
    n_steps = math.ceil(duration / s.time_step) + 1 if s.time_step > 0 else 1
    n_sec = 4 * (ev.last_sleeper - ev.first_sleeper + 1) * (1 + int(model.vehicle.wheels is not None))
    modal = s.method == "modal"
    r = min(s.n_modes, n_dof) if modal else 0
    per_step = 8.0 * (30 + 12 * n_wheels + 3 * n_sec * n_wheels)  # path, histories, stresses (+ residual, static)
    memory = n_steps * per_step
    memory += 8.0 * n_dof * (256 + 60)  # flexibility batch columns, factorised stiffness
    if modal:
        memory += 16.0 * n_dof * (3 * r + 20)  # modal basis and the eigensolver's Krylov workspace
    if s.integrator == "lsoda" and modal:
        step_seconds = SECONDS_PER_STEP_MODE_LSODA * r
    elif modal:
        step_seconds = SECONDS_PER_STEP_MODE * r
    else:
        step_seconds = SECONDS_PER_STEP_DOF * n_dof
    seconds = n_steps * n_wheels * step_seconds + n_steps * max(r, 30) * n_sec * SECONDS_PER_STEP_MODE_SECTION
    if modal:
        seconds += SECONDS_PER_MODAL_UNIT * n_dof * r * (r + 20)
    return {"n_dof": n_dof, "n_mode_pairs": r, "n_steps": n_steps, "memory": memory, "seconds": seconds}


def _drivers(model, e) -> str:
    t, s = model.track, model.solver
    if s.method == "periodic":
        pads = f", a distributed pad zone of {e['pad_zone']} DOFs (track.pad.width)" if e["pad_zone"] else ""
        return (
            f"{e['n_frequencies']:.3g} frequencies (solver.periodic_bays = {s.periodic_bays} x "
            f"solver.periodic_samples = {s.periodic_samples} / 2), each with {s.periodic_samples} sub-Bloch "
            f"waves{pads}"
        )
    return (
        f"{e['n_dof']:.3g} DOFs (track.n_bays = {t.n_bays}, track.rail.elements_per_bay = "
        f"{t.rail.elements_per_bay}), {e['n_mode_pairs']:.3g} mode pairs (solver.n_modes = {s.n_modes}), "
        f"{e['n_steps']:.3g} time steps (solver.time_step = {s.time_step:g} s over the path wheel.entry_bay.."
        f"wheel.exit_bay)"
    )


def check_budget(model) -> dict:
    """Refuse a run that cannot fit in the machine's memory; warn when it will take over a minute."""
    from railtrack.errors import ModelError

    e = estimate(model)
    total, avail = machine_memory()
    if math.isfinite(total) and e["memory"] > total:
        raise ModelError(
            f"this run needs about {e['memory'] / 1e9:.3g} GB, more than the machine's {total / 1e9:.3g} GB: "
            f"{_drivers(model, e)}; reduce the largest of them"
        )
    if math.isfinite(avail) and e["memory"] > avail:
        warnings.warn(
            f"this run needs about {e['memory'] / 1e9:.3g} GB and only {avail / 1e9:.3g} GB are free now: "
            f"{_drivers(model, e)}",
            RailtrackCostWarning,
            stacklevel=3,
        )
    if e["seconds"] > WARN_SECONDS:
        warnings.warn(
            f"this run will take about {e['seconds']:.3g} s (estimate, unloaded machine): {_drivers(model, e)}",
            RailtrackCostWarning,
            stacklevel=3,
        )
    return {"budget_memory": e["memory"], "budget_seconds": e["seconds"]}


def periodic_ring_fits(model, n_bays: int) -> bool:
    """Whether a periodic steady state on ``n_bays`` Bloch phases fits in the memory free now (the ring's doubling
    stops before one that would not, and the ring-residue warning says what was left)."""
    avail = machine_memory()[1]
    return not math.isfinite(avail) or estimate_periodic(model, n_bays)["memory"] <= avail
