"""Opt-in target ``speed_sweep``: selected points of the design over a list of speeds.

Each point (``centre``, or the study's ``best`` and ``worst`` runs) is run at every speed of
``speed_sweep.speeds_kmh``; the table sets the maxima beside the sleeper-passing frequency and
the wheel-track resonance of :func:`railtrack.dynamics.resonance.wheel_track_resonance`.
Rules: ``workflow/rules/speed_sweep.smk``.

Time step: the exponential integrator propagates the track modes exactly, so the step
only has to resolve the variation of the contact force along the rail; a sweep keeps
the distance travelled per step (and per stored sample) of the study's own runs,
``dt(v) = dt_study v_study / v``, capped at ``max_time_step`` so that the contact
dynamics are still resolved at low speed (check in the report of the sweep).
"""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd

from railtrack.doe import FactorialDesign
from railtrack.errors import ModelError
from railtrack.io.tables import plain
from railtrack.model.parameters import validate_model
from railtrack.model.responses import RESPONSES, STRESSES
from railtrack.study.models import model_at, optimum_point

#: speeds of a sweep closer than this are one speed repeated [km/h]
SPEED_RESOLUTION_KMH = 0.01


def speed_label(kmh: float) -> str:
    """File-name label of a speed: ``10 -> "10"``, ``62.5 -> "62p5"``."""
    text = f"{float(kmh):g}"
    if "e" in text:
        raise ValueError(f"speed {kmh!r} km/h cannot be labelled")
    return text.replace(".", "p")


def speed_model(model: dict, kmh: float, constant_step_length: bool = True, max_time_step: float = 5.0e-4) -> dict:
    """The model at another wheel speed.

    Parameters
    ----------
    model : dict
        Validated model at the reference speed (its ``wheel.speed``), the speed its
        ``solver.time_step`` and ``evaluation.output_time_step`` were chosen for.
    kmh : float
        New speed [km/h].
    constant_step_length : bool, optional
        Scale both steps by ``reference speed / new speed`` (same distance per step), the
        solver step capped at ``max_time_step``; otherwise keep them.
    max_time_step : float, optional
        Largest solver time step [s] at low speed.

    Returns
    -------
    dict
        A new validated model.
    """
    if not kmh > 0:
        raise ValueError(f"speed must be positive, got {kmh!r} km/h")
    m = copy.deepcopy(model)
    reference_kmh = float(m["wheel"]["speed"]) * 3.6
    m["wheel"]["speed"] = float(kmh) / 3.6
    if constant_step_length:
        scale = reference_kmh / float(kmh)
        dt = min(float(max_time_step), m["solver"]["time_step"] * scale)
        m["solver"]["time_step"] = dt
        m["evaluation"]["output_time_step"] = max(dt, m["evaluation"]["output_time_step"] * scale)
    return validate_model(m)


def study_point(
    point: str, design: FactorialDesign, optimum: pd.DataFrame | None = None, responses: pd.DataFrame | None = None
) -> dict:
    """Coded levels of a named point of the study: ``centre``, ``best`` or ``worst``.

    ``best``: the combined-criterion row (``max_normalised``) of ``optimum.csv``.
    ``worst``: the factorial run with the largest ``max_i sigma_i / sigma_i(centre)`` over
    the three stresses (factorial mean as normaliser without a centre run).
    """
    letters = list(design.factors)
    if point == "centre":
        return dict.fromkeys(letters, 0.0)
    if point == "best":
        if optimum is None:
            raise ValueError("the best point needs results/optimum.csv")
        return optimum_point(optimum, "max_normalised", letters)
    if point == "worst":
        if responses is None:
            raise ValueError("the worst point needs results/responses.csv")
        names = [r for r in STRESSES if r in responses]
        fact = responses.loc[design.factorial_runs, names]
        centre = responses.loc[design.centre_runs, names].mean() if design.centre_runs else fact.mean()
        run = (fact / centre).max(axis=1).idxmax()
        return {k: float(v) for k, v in design.coded.loc[run, letters].items()}
    raise ValueError(f"unknown point {point!r}: centre, best or worst")


def speed_runs(config: dict) -> dict:
    """Run id ``{point}_{speed label}`` -> ``{"point", "speed_kmh"}`` of the speed sweep."""
    sw = config["speed_sweep"]
    speeds = sorted(float(v) for v in sw["speeds_kmh"])
    for a, b in zip(speeds, speeds[1:]):
        if b - a <= SPEED_RESOLUTION_KMH or speed_label(a) == speed_label(b):
            raise ModelError(
                f"speed_sweep.speeds_kmh: {a:g} and {b:g} km/h are the same or nearly the same speed "
                f"(closer than {SPEED_RESOLUTION_KMH:g} km/h); list each speed once"
            )
    out = {}
    for point in sw["points"]:
        for kmh in sw["speeds_kmh"]:
            out[f"{point}_{speed_label(kmh)}"] = {"point": point, "speed_kmh": float(kmh)}
    return out


def speed_point_model(config: dict, coded: dict, kmh: float) -> dict:
    """Plain validated model at a coded point and speed (time step rule of ``speed_sweep``)."""
    sw = config["speed_sweep"]
    m = speed_model(
        model_at(config, coded),
        kmh,
        constant_step_length=sw["constant_step_length"],
        max_time_step=sw["max_time_step"],
    )
    return plain(m)


def read_sweep_maxima(path) -> dict:
    """Maxima, their normalised values (max / static) and the minimum contact force of one run.

    Read through netCDF4 by the file's check (the scalar variables and two attributes only; xarray's open
    costs more than the whole periodic run), the file opened once.
    """
    from railtrack.io.verify import read_verified

    run = read_verified(path)  # checksums, possible values, and the model of the run's .yaml beside it
    values, attrs = run.values, run.attrs

    def value(name):  # as stored (the check reads with netCDF4's masking: the data under the mask)
        return float(np.ma.getdata(values[name]))

    row = {}
    for name, r in RESPONSES.items():
        if r.maximum in values:
            row[name] = value(r.maximum)
            var_attrs = run.var_attrs[r.maximum]
            row[f"{name}_normalised"] = float(var_attrs["normalised"]) if "normalised" in var_attrs else np.nan
    row["min_contact_force"] = value("min_contact_force") if "min_contact_force" in values else np.nan
    row["time_step"] = float(attrs["info_time_step"]) if "info_time_step" in attrs else np.nan
    row["solve_time"] = float(attrs["info_solve_time"]) if "info_solve_time" in attrs else np.nan
    return row


def speed_sweep_table(runs: dict, paths: dict, resonances: dict) -> pd.DataFrame:
    """``sweep.csv``: one row per point and speed with maxima, v/S and the resonance.

    ``runs``: run id -> {point, speed_kmh}; ``paths``: run id -> NetCDF path;
    ``resonances``: point -> :func:`railtrack.dynamics.resonance.wheel_track_resonance`.
    """
    rows = []
    for run, meta in runs.items():
        res = resonances[meta["point"]]
        v = meta["speed_kmh"] / 3.6
        row = {
            "run": run,
            "point": meta["point"],
            "speed_kmh": meta["speed_kmh"],
            "sleeper_passing_hz": v / res["sleeper_spacing"],
        }
        row.update(read_sweep_maxima(paths[run]))
        row.update(
            {
                k: res[k]
                for k in (
                    "sleeper_spacing",
                    "f_res_sleeper_hz",
                    "f_res_midspan_hz",
                    "critical_speed_sleeper_kmh",
                    "critical_speed_midspan_kmh",
                )
            }
        )
        row["passing_over_resonance"] = row["sleeper_passing_hz"] / res["f_res_sleeper_hz"]
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["point", "speed_kmh"]).reset_index(drop=True)
