"""The discretisation uncertainty of each response, and which significance decisions it leaves open.

A few design runs, where the discretisation error is largest, are run twice more: with a wider mode
band (``solver.n_modes`` x ``mode_factor``) and with a finer mesh (rail elements per bay and sleeper
elements per segment x ``mesh_factor``). The relative uncertainty of a response is the largest, over
those runs, of the two changes added in quadrature; each run's maximum carries ± that fraction of
itself. An effect is a contrast of N factorial runs (weights ±2/N): with the runs' uncertainties taken
as independent, the effect's is ``u_e = (2/N) sqrt(sum_i u_i^2)``. A term whose significance decision
(``|effect|`` against Lenth's margin) flips within ``±u_e`` is **undecided**.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd

from railtrack.errors import ModelError
from railtrack.io.tables import plain

KINDS = ("modes", "mesh")


def check_runs(runs, design_runs) -> None:
    """``discretisation.runs`` must name factorial runs of the design."""
    bad = [r for r in runs if r not in design_runs]
    if bad:
        raise ModelError(
            f"discretisation.runs = {list(runs)!r}: {bad} not factorial runs of the design (allowed: {sorted(design_runs)})"
        )


def refined_model(model: dict, kind: str, mode_factor: float, mesh_factor: int) -> dict:
    """``model`` with a wider mode band (``kind="modes"``) or a finer mesh (``kind="mesh"``), validated.

    The periodic steady state has neither modes nor a mesh (its members are exact): there ``modes`` widens
    the band its samples resolve (``solver.periodic_samples`` x ``mode_factor``, rounded up to even) and
    ``mesh`` refines the Brillouin-zone sampling (``solver.periodic_bays`` x ``mesh_factor``), its two
    discretisation parameters. Refining keys it does not read would report an uncertainty of zero.
    """
    from railtrack.model.typed import parse_model

    m = copy.deepcopy(model)
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    if m.get("solver", {}).get("method") == "periodic":
        s = parse_model(m).solver
        if kind == "modes":
            m["solver"]["periodic_samples"] = 2 * math.ceil(s.periodic_samples * mode_factor / 2)
        else:
            m["solver"]["periodic_bays"] = s.periodic_bays * int(mesh_factor)
        return plain(parse_model(m).to_dict())
    if kind == "modes":
        s = m["solver"]
        if s.get("max_frequency"):
            s["max_frequency"] = float(s["max_frequency"]) * mode_factor
        else:
            s["n_modes"] = int(math.ceil(int(s["n_modes"]) * mode_factor))
    elif kind == "mesh":
        m["track"]["rail"]["elements_per_bay"] = int(m["track"]["rail"]["elements_per_bay"]) * int(mesh_factor)
        m["track"]["sleeper"]["elements_per_segment"] = int(m["track"]["sleeper"]["elements_per_segment"]) * int(
            mesh_factor
        )
    else:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return plain(parse_model(m).to_dict())


def uncertainty_table(base: pd.DataFrame, refined: dict, names) -> pd.DataFrame:
    """Per response and refined run: the base and refined maxima, their relative change.

    ``base``: maxima of the design runs (index run); ``refined``: ``{(run, kind): {response: max}}``.
    """
    rows = []
    for (run, kind), vals in sorted(refined.items()):
        for r in names:
            b, v = float(base.loc[run, r]), float(vals[r])
            rows.append({"response": r, "run": run, "kind": kind, "base": b, "refined": v, "relative": (v - b) / b})
    return pd.DataFrame(rows)


def relative_uncertainty(table: pd.DataFrame) -> pd.DataFrame:
    """Per response: the largest, over the refined runs, of the mode-band and mesh changes in quadrature."""
    rows = []
    for r, g in table.groupby("response", sort=False):
        per_run = g.pivot(index="run", columns="kind", values="relative").fillna(0.0)
        total = np.sqrt((per_run**2).sum(axis=1))
        worst = str(total.idxmax())
        rows.append(
            {
                "response": r,
                "relative_uncertainty": float(total.max()),
                "run": worst,
                **{f"{k}_change": float(per_run.loc[worst, k]) if k in per_run else np.nan for k in KINDS},
                "largest_modes_change": float(per_run["modes"].abs().max()) if "modes" in per_run else np.nan,
                "largest_mesh_change": float(per_run["mesh"].abs().max()) if "mesh" in per_run else np.nan,
            }
        )
    return pd.DataFrame(rows)


def decide(effects: pd.DataFrame, responses: pd.DataFrame, factorial_runs, relative: dict, rule: str) -> pd.DataFrame:
    """``effects`` with ``discretisation_uncertainty`` (of each effect, SI) and ``decision``:
    significant / not significant / undecided (the decision flips within ± the uncertainty)."""
    out = effects.copy()
    n = len(factorial_runs)
    u_eff = {}
    for r, u in relative.items():
        y = responses.loc[list(factorial_runs), r].to_numpy(dtype=float)
        u_eff[r] = 2.0 / n * float(np.sqrt(np.sum((u * y) ** 2)))
    limit_col = f"lenth_{rule}"
    unc, dec = [], []
    for _, row in out.iterrows():
        u = u_eff.get(row["response"], np.nan)
        unc.append(u if row["kind"] != "mean" else np.nan)
        if row["kind"] == "mean":
            dec.append("")
            continue
        e, lim = abs(float(row["effect"])), float(row[limit_col])
        sig = bool(row[f"significant_{rule}"])
        if not np.isfinite(u):
            dec.append("significant" if sig else "not significant")
        elif e - u > lim:
            dec.append("significant")
        elif e + u <= lim:
            dec.append("not significant")
        else:
            dec.append("undecided")
    out["discretisation_uncertainty"] = unc
    out["decision"] = dec
    return out
