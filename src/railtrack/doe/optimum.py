"""Best combination of factor levels from empirical functions.

The empirical functions are multilinear in the coded factors (main effects
and products of distinct factors), so over the box ``[-1, 1]^k`` each of them
attains its minimum at a vertex: enumerating the ``2^k`` level combinations is
exact.  The *maximum* of several such functions (the combined criterion) is
not multilinear and may have its minimum inside the box; for ``region="box"``
that case goes to the one box optimiser of the package,
:func:`railtrack.doe.response_surface.optimise` (a grid that contains every
vertex, then a bounded local polish: never worse than the best vertex).
"""

from __future__ import annotations

from itertools import product
from typing import Mapping

import numpy as np
import pandas as pd

from .empirical import EmpiricalFunction

__all__ = ["best_levels"]

_MAX_FACTORS = 16


def _vertices(k: int) -> np.ndarray:
    # lexicographic, -1 before +1, first factor most significant
    return np.array(list(product((-1.0, 1.0), repeat=k)))


def _free(functions: list[EmpiricalFunction], factors: list[str]) -> str:
    used = set()
    for f in functions:
        used |= set(f.used_factors)
    return "".join(f for f in factors if f not in used)


def best_levels(
    functions: Mapping[str, EmpiricalFunction],
    criterion: str = "each",
    normalise_by: Mapping[str, float] | None = None,
    region: str = "vertices",
) -> pd.DataFrame:
    """Level combinations minimising each response and/or a combined criterion.

    Parameters
    ----------
    functions : dict of str to EmpiricalFunction
        Response name -> empirical function (all over the same factors).
    criterion : {"each", "max_normalised"}, optional
        ``"each"``: one row per response, minimising that response.
        ``"max_normalised"``: the rows of ``"each"`` plus a row
        ``"max_normalised"`` minimising ``max_i y_i(x) / n_i``.
    normalise_by : dict of str to float, optional
        Normaliser ``n_i`` per response, typically the centre-run value
        (:meth:`Analysis.centre_values`).  Default: each function's value at
        the centre (its intercept).  Must be positive.
    region : {"vertices", "box"}, optional
        ``"vertices"``: the ``2^k`` combinations of coded levels ±1.
        ``"box"``: the continuous box ``[-1, 1]^k``; identical to vertices
        for a single multilinear function, may be interior for the
        combined criterion.

    Returns
    -------
    pandas.DataFrame
        Index ``criterion``; columns ``objective`` (minimised value),
        the coded level of every factor, ``predicted_<response>`` for every
        response at that point, ``free_factors`` (factors no function uses:
        their level is arbitrary and reported by the tie-break), ``region``
        and ``method``.  Ties are broken by taking the first vertex in
        lexicographic order (factor order, -1 before +1).

    Raises
    ------
    ValueError
        For an unknown criterion/region, no functions, differing factors,
        more than 16 factors, or a non-positive normaliser.
    """
    if criterion not in ("each", "max_normalised"):
        raise ValueError(f"criterion must be 'each' or 'max_normalised', got {criterion!r}")
    if region not in ("vertices", "box"):
        raise ValueError(f"region must be 'vertices' or 'box', got {region!r}")
    if not functions:
        raise ValueError("no empirical functions given")
    names = list(functions)
    fns = [functions[n] for n in names]
    factors = list(fns[0].factors)
    for n, f in zip(names, fns):
        if list(f.factors) != factors:
            raise ValueError(f"function {n!r} has factors {''.join(f.factors)}, expected {''.join(factors)}")
    k = len(factors)
    if k > _MAX_FACTORS:
        raise ValueError(f"{k} factors: vertex enumeration is limited to {_MAX_FACTORS}")
    V = _vertices(k)
    P = np.column_stack([f.predict_array(V) for f in fns])
    rows = []

    def row(label, x, objective, method, free):
        x = np.asarray(x, dtype=float)
        r = {"criterion": label, "objective": float(objective)}
        r.update({f: float(v) for f, v in zip(factors, x)})
        preds = [float(f.predict_array(x[None, :])[0]) for f in fns]
        r.update({f"predicted_{n}": p for n, p in zip(names, preds)})
        r.update({"free_factors": free, "region": region, "method": method})
        return r

    vertex_method = (
        "vertex enumeration (exact: a multilinear function attains its minimum over the box at a vertex)"
        if region == "box"
        else "vertex enumeration"
    )
    for j, n in enumerate(names):
        i = int(np.argmin(P[:, j]))  # first minimum -> deterministic tie-break
        rows.append(row(n, V[i], P[i, j], vertex_method, _free([fns[j]], factors)))

    if criterion == "max_normalised":
        norm = {}
        for n, f in zip(names, fns):
            v = (normalise_by or {}).get(n, f.intercept)
            v = float(v)
            if not np.isfinite(v) or v <= 0:
                raise ValueError(
                    f"normaliser of {n!r} must be positive and finite, got {v}; "
                    "pass magnitudes (e.g. the centre-run value)"
                )
            norm[n] = v
        nv = np.array([norm[n] for n in names])
        C = (P / nv).max(axis=1)
        i = int(np.argmin(C))
        x_best, c_best = V[i].copy(), float(C[i])
        free = _free(fns, factors)
        method = "vertex enumeration"
        if region == "box":
            x_best, c_best, method = _box_minimax(functions, norm, factors, x_best, c_best)
            for f in free:  # arbitrary levels: keep the vertex tie-break value
                x_best[factors.index(f)] = V[i][factors.index(f)]
        rows.append(row("max_normalised", x_best, c_best, method, free))
        for r in rows:
            for n in names:
                r[f"normalised_{n}"] = r[f"predicted_{n}"] / norm[n]
    df = pd.DataFrame(rows).set_index("criterion")
    return df


def _box_minimax(functions, norm, factors, x0, c0):
    """Minimise ``max_i f_i(x) / n_i`` over ``[-1, 1]^k`` with the box optimiser of the follow-up.

    The grid has at least two points per factor (the vertices), as many as keep it within
    :data:`~railtrack.doe.response_surface.MAX_GRID_POINTS` (odd, so that the centre is on it, up to 21).
    """
    from .response_surface import max_grid, optimise

    k = len(factors)
    grid = max(2, min(21, max_grid(k)))
    if grid > 2 and grid % 2 == 0:
        grid -= 1
    row = optimise(functions, factors, criterion="max_normalised", normalise_by=norm, grid=grid).loc["max_normalised"]
    if row["objective"] > c0:  # cannot happen (the grid holds every vertex): keep the vertex then
        return x0, c0, "vertex enumeration (the box search did not improve)"
    x = np.array([float(row[f]) for f in factors])
    # the polish stops a hair inside a bound it sits on: such a factor is at its level (a corner in it)
    x = np.where(np.abs(np.abs(x) - 1) < 1e-6, np.sign(x), x)
    return x, float(row["objective"]), f"{row['method']} (railtrack.doe.optimise)"
