"""Second-order response surfaces: three-level and central-composite designs, full
quadratic least-squares fits and their optimum over the box ``[-1, 1]^k``.

A two-level design estimates main effects and interactions but only one curvature
contrast (factorial mean against the centre runs), aliased with the sum of all pure
quadratic terms.  A follow-up on the ``k`` most important factors that puts each of
them on three levels separates the pure quadratic terms:

* :func:`central_composite` — ``2^k`` factorial corners, ``2k`` axial points at
  ``±alpha`` on each axis, centre runs; ``alpha = 1`` (face-centred) keeps every
  level inside ``[-1, 1]``, i.e. inside the examined ranges of the factors.
* :func:`three_level` — the ``3^k`` full factorial on ``{-1, 0, 1}``.

:func:`fit_quadratic` fits the full second-order model

    y = b0 + sum_i b_i x_i + sum_{i<j} b_ij x_i x_j + sum_i b_ii x_i^2

by least squares; the fitted function is an
:class:`~railtrack.doe.empirical.EmpiricalFunction` whose pure quadratic terms are
labelled ``"A^2"`` with representative ``"AA"`` (the product x_A x_A), so it is
evaluated, stored and read back like the empirical functions of the two-level study.
:func:`optimise` finds the minimum of each function and of the combined criterion
``max_i y_i / n_i`` over the box (grid search, then a bounded local polish).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations, product
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .empirical import EmpiricalFunction
from .errors import DesignError

__all__ = [
    "central_composite",
    "three_level",
    "quadratic_terms",
    "model_matrix",
    "QuadraticFit",
    "fit_quadratic",
    "canonical_analysis",
    "optimise",
]


def _letters(factors) -> list[str]:
    factors = list(factors)
    if not factors:
        raise DesignError("a response-surface design needs at least one factor")
    if len(set(factors)) != len(factors):
        raise DesignError(f"repeated factor letters in {factors}")
    return factors


def _frame(rows, factors, kinds, prefix):
    width = max(2, len(str(len(rows))))
    idx = pd.Index([f"{prefix}{i + 1:0{width}d}" for i in range(len(rows))], name="run")
    df = pd.DataFrame(np.asarray(rows, dtype=float).reshape(len(rows), len(factors)), columns=factors, index=idx)
    df.insert(0, "kind", kinds)
    return df


def central_composite(
    factors: Sequence[str], alpha: float = 1.0, center_points: int = 1, prefix: str = "q"
) -> pd.DataFrame:
    """Central composite design in coded units.

    Parameters
    ----------
    factors : sequence of str
        Factor letters (``k`` of them).
    alpha : float, optional
        Axial distance; 1 (default) is the face-centred design (three levels
        -1, 0, 1 per factor).
    center_points : int, optional
        Number of centre runs (a deterministic simulation needs one).
    prefix : str, optional
        Run-id prefix (``"q01"``, ...).

    Returns
    -------
    pandas.DataFrame
        ``2^k + 2k + center_points`` rows indexed by run id: a ``kind`` column
        (``"factorial"``, ``"axial"``, ``"centre"``) and one coded column per
        factor.  Factorial corners in Yates order (first factor fastest), then
        the axial pairs (``-alpha`` before ``+alpha``, factor by factor), then
        the centre runs.
    """
    factors = _letters(factors)
    if not alpha > 0:
        raise DesignError(f"axial distance alpha must be positive, got {alpha!r}")
    if int(center_points) != center_points or center_points < 0:
        raise DesignError(f"center_points must be a non-negative integer, got {center_points!r}")
    k = len(factors)
    rows, kinds = [], []
    for i in range(2**k):
        rows.append([1.0 if (i >> j) & 1 else -1.0 for j in range(k)])
        kinds.append("factorial")
    for j in range(k):
        for s in (-1.0, 1.0):
            x = [0.0] * k
            x[j] = s * float(alpha)
            rows.append(x)
            kinds.append("axial")
    for _ in range(int(center_points)):
        rows.append([0.0] * k)
        kinds.append("centre")
    return _frame(rows, factors, kinds, prefix)


def three_level(factors: Sequence[str], prefix: str = "q") -> pd.DataFrame:
    """The ``3^k`` full factorial on coded levels ``-1, 0, 1``.

    Returns
    -------
    pandas.DataFrame
        ``3^k`` rows (first factor fastest), a ``kind`` column (``"factorial"``
        for the ``2^k`` corners, ``"centre"`` for the centre, ``"three_level"``
        otherwise) and one coded column per factor.
    """
    factors = _letters(factors)
    k = len(factors)
    rows = [list(reversed(p)) for p in product((-1.0, 0.0, 1.0), repeat=k)]
    kinds = [
        "centre" if all(v == 0 for v in r) else "factorial" if all(v != 0 for v in r) else "three_level" for r in rows
    ]
    return _frame(rows, factors, kinds, prefix)


def quadratic_terms(factors: Sequence[str]) -> list[tuple[str, str]]:
    """Terms of the full quadratic model: ``(label, representative)`` pairs.

    Linear ``("A", "A")``, then the 2fis ``("AB", "AB")`` in factor order, then
    the pure quadratics ``("A^2", "AA")``; the intercept is not listed.
    """
    factors = _letters(factors)
    terms = [(f, f) for f in factors]
    terms += [(a + b, a + b) for a, b in combinations(factors, 2)]
    terms += [(f + "^2", f + f) for f in factors]
    return terms


def model_matrix(coded, factors: Sequence[str]) -> np.ndarray:
    """Columns ``[1, x_i..., x_i x_j..., x_i^2...]`` of the full quadratic model.

    Parameters
    ----------
    coded : pandas.DataFrame or array_like
        Coded points; a DataFrame must have a column per factor, an array has
        the factors as columns in order.
    factors : sequence of str
        Factor letters.
    """
    factors = _letters(factors)
    if isinstance(coded, pd.DataFrame):
        X = coded[factors].to_numpy(dtype=float)
    else:
        X = np.atleast_2d(np.asarray(coded, dtype=float))
    pos = {f: i for i, f in enumerate(factors)}
    cols = [np.ones(len(X))]
    for _, rep in quadratic_terms(factors):
        c = np.ones(len(X))
        for ch in rep:
            c = c * X[:, pos[ch]]
        cols.append(c)
    return np.column_stack(cols)


@dataclass
class QuadraticFit:
    """Least-squares fit of the full quadratic model to one response.

    Attributes
    ----------
    function : EmpiricalFunction
        The fitted surface (coded units; pure quadratic terms ``"A^2"`` = ``b_AA x_A^2``).
    terms : list of (str, str)
        ``(label, representative)`` of every non-intercept term.
    coefficients : numpy.ndarray
        Intercept first, then the terms in order.
    fitted, residuals : pandas.Series
        At the design points (``residual = simulated - fitted``).
    r2, r2_adj, rmse : float
        Coefficient of determination, its adjusted value (NaN without residual
        degrees of freedom) and the root-mean-square residual.
    dof : int
        Residual degrees of freedom ``n - p``.
    """

    function: EmpiricalFunction
    terms: list[tuple[str, str]]
    coefficients: np.ndarray
    fitted: pd.Series
    residuals: pd.Series
    r2: float
    r2_adj: float
    rmse: float
    dof: int
    factors: tuple[str, ...] = field(default=())

    @property
    def response(self) -> str:
        return self.function.response

    def to_frame(self) -> pd.DataFrame:
        """``term``, ``representative``, ``kind`` (intercept/linear/2fi/quadratic), ``coefficient``."""
        rows = [
            {"term": "mean", "representative": "I", "kind": "intercept", "coefficient": float(self.coefficients[0])}
        ]
        for (label, rep), c in zip(self.terms, self.coefficients[1:]):
            kind = "linear" if len(rep) == 1 else "quadratic" if rep[0] == rep[1] else "2fi"
            rows.append({"term": label, "representative": rep, "kind": kind, "coefficient": float(c)})
        return pd.DataFrame(rows)

    def summary(self) -> dict:
        """Fit statistics as a dict (JSON-ready)."""
        return {
            "r2": float(self.r2),
            "r2_adj": float(self.r2_adj),
            "rmse": float(self.rmse),
            "residual_dof": int(self.dof),
            "max_abs_residual": float(np.max(np.abs(self.residuals))) if len(self.residuals) else 0.0,
        }


def fit_quadratic(
    coded: pd.DataFrame,
    y,
    factors: Sequence[str],
    response: str = "y",
    all_factors: Sequence[str] | None = None,
    note: str | None = None,
) -> QuadraticFit:
    """Full quadratic model by least squares.

    Parameters
    ----------
    coded : pandas.DataFrame
        Design points (one column per factor; other columns ignored), indexed by run.
    y : pandas.Series or array_like
        Response at the points (a Series is aligned on the index).
    factors : sequence of str
        Factors of the model.
    response : str, optional
        Name of the response.
    all_factors : sequence of str, optional
        Coordinates of the returned function (default ``factors``); factors not
        in ``factors`` do not enter it (they were held fixed).
    note : str, optional
        Note stored with the function.

    Returns
    -------
    QuadraticFit

    Raises
    ------
    DesignError
        If the design cannot estimate every term (fewer distinct points than
        terms, or only two levels of a factor).
    """
    factors = _letters(factors)
    if isinstance(y, pd.Series):
        y = y.loc[coded.index]
    y = np.asarray(y, dtype=float)
    if y.shape != (len(coded),):
        raise DesignError(f"{len(coded)} design points but {y.size} response values")
    if not np.all(np.isfinite(y)):
        raise DesignError(f"response {response!r} has missing values")
    X = model_matrix(coded, factors)
    n, p = X.shape
    rank = np.linalg.matrix_rank(X)
    if rank < p:
        raise DesignError(
            f"the design ({n} runs) cannot estimate the {p} terms of the full "
            f"quadratic model in {''.join(factors)} (rank {rank}); use a "
            "three-level or central-composite design"
        )
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    fitted = X @ beta
    resid = y - fitted
    ss_res = float(resid @ resid)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    dof = n - p
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
    r2_adj = 1.0 - (ss_res / dof) / (ss_tot / (n - 1)) if dof > 0 and ss_tot > 0 else float("nan")
    terms = quadratic_terms(factors)
    fn = EmpiricalFunction(
        response=str(response),
        intercept=float(beta[0]),
        coefficients={label: float(c) for (label, _), c in zip(terms, beta[1:])},
        representatives={label: rep for label, rep in terms},
        factors=tuple(all_factors) if all_factors is not None else tuple(factors),
        note=note or "coded units; full quadratic response surface: a term 'A^2' is b * x_A^2",
    )
    idx = coded.index
    return QuadraticFit(
        function=fn,
        terms=terms,
        coefficients=beta,
        fitted=pd.Series(fitted, index=idx, name=response),
        residuals=pd.Series(resid, index=idx, name=response),
        r2=float(r2),
        r2_adj=float(r2_adj),
        rmse=float(np.sqrt(ss_res / n)),
        dof=int(dof),
        factors=tuple(factors),
    )


def canonical_analysis(fn: EmpiricalFunction, factors: Sequence[str]) -> dict:
    """Stationary point and curvature of a quadratic ``b0 + b.x + x^T B x``.

    Returns
    -------
    dict
        ``stationary_point`` (coded, ``None`` if ``B`` is singular),
        ``inside_box`` (all ``|x| <= 1``), ``eigenvalues`` of ``B`` and ``nature``
        (``"minimum"``, ``"maximum"``, ``"saddle"`` or ``"flat"``).
    """
    factors = list(factors)
    k = len(factors)
    pos = {f: i for i, f in enumerate(factors)}
    b = np.zeros(k)
    B = np.zeros((k, k))
    for term, c in fn.coefficients.items():
        rep = fn.representatives[term]
        if any(ch not in pos for ch in rep):
            continue
        if len(rep) == 1:
            b[pos[rep]] += c
        elif len(rep) == 2:
            i, j = pos[rep[0]], pos[rep[1]]
            if i == j:
                B[i, i] += c
            else:
                B[i, j] += c / 2
                B[j, i] += c / 2
    ev = np.linalg.eigvalsh(B)
    scale = max(np.abs(ev).max(), np.abs(b).max(), 1e-300)
    tol = 1e-9 * scale
    if np.all(np.abs(ev) <= tol):
        nature = "flat"
    elif np.all(ev > tol):
        nature = "minimum"
    elif np.all(ev < -tol):
        nature = "maximum"
    else:
        nature = "saddle"
    try:
        xs = np.linalg.solve(2 * B, -b) if np.all(np.abs(ev) > tol) else None
    except np.linalg.LinAlgError:
        xs = None
    out = {
        "factors": factors,
        "eigenvalues": [float(v) for v in ev],
        "nature": nature,
        "stationary_point": None if xs is None else {f: float(v) for f, v in zip(factors, xs)},
        "inside_box": bool(xs is not None and np.all(np.abs(xs) <= 1 + 1e-12)),
    }
    if xs is not None:
        out["value_at_stationary_point"] = float(fn(dict(zip(factors, xs))))
    return out


#: most points of the grid search of :func:`optimise` (grid^k; each is one prediction of every function)
MAX_GRID_POINTS = 5_000_000


def max_grid(k: int) -> int:
    """Most grid points per factor :func:`optimise` takes for ``k`` factors (``grid^k <= MAX_GRID_POINTS``)."""
    grid = int(MAX_GRID_POINTS ** (1.0 / k) + 1e-9)
    return grid + 1 if (grid + 1) ** k <= MAX_GRID_POINTS else grid


def _compiled(fn: EmpiricalFunction, factors: Sequence[str]):
    """``fn`` as a function of an ``(n, k)`` array in ``factors`` order: the local polish evaluates it
    one point at a time, where building a DataFrame per call cost 4 ms (a minute for the 8-factor box)."""
    col = {f: i for i, f in enumerate(factors)}
    missing = [f for f in fn.used_factors if f not in col]
    if missing:
        raise ValueError(f"the function of {fn.response!r} uses {''.join(missing)}, not among the factors searched")
    terms = [(float(c), [col[ch] for ch in fn.representatives[t]]) for t, c in fn.coefficients.items() if c != 0]

    def evaluate(x):
        y = np.full(len(x), float(fn.intercept))
        for c, idx in terms:
            y = y + c * np.prod(x[:, idx], axis=1)
        return y

    return evaluate


def optimise(
    functions: Mapping[str, EmpiricalFunction],
    factors: Sequence[str],
    criterion: str = "max_normalised",
    normalise_by: Mapping[str, float] | None = None,
    grid: int = 21,
    fixed: Mapping[str, float] | None = None,
) -> pd.DataFrame:
    """Minimum of each function and of ``max_i y_i(x) / n_i`` over the box ``[-1, 1]^k``.

    Parameters
    ----------
    functions : dict of str to EmpiricalFunction
        Response name -> fitted function (any smooth function of the coded factors).
    factors : sequence of str
        The ``k`` factors searched over.
    criterion : {"each", "max_normalised"}, optional
        ``"each"``: one row per response; ``"max_normalised"``: also the combined row.
    normalise_by : dict of str to float, optional
        Positive normaliser per response (default: the function at the centre).
    grid : int, optional
        Grid points per factor of the global search (odd keeps the centre).
    fixed : dict of str to float, optional
        Coded levels of the other factors (reported in the table; the functions
        must not use them).

    Returns
    -------
    pandas.DataFrame
        Index ``criterion``; ``objective``, the coded level of every factor (searched
        and fixed), ``predicted_<r>`` and ``normalised_<r>`` per response,
        ``on_boundary`` (searched factors at ±1), ``region`` and ``method``.
    """
    if criterion not in ("each", "max_normalised"):
        raise ValueError(f"criterion must be 'each' or 'max_normalised', got {criterion!r}")
    if not functions:
        raise ValueError("no functions given")
    factors = _letters(factors)
    k = len(factors)
    if grid < 2 or grid**k > MAX_GRID_POINTS:
        raise ValueError(
            f"grid of {grid} points per factor is too small or too large for {k} factors "
            f"(2 .. {max_grid(k)}: at most {MAX_GRID_POINTS:g} points in all)"
        )
    names = list(functions)
    fns = [functions[n] for n in names]
    fixed = {f: float(v) for f, v in (fixed or {}).items()}

    compiled = [_compiled(f, factors) for f in fns]

    def predict(x):
        x = np.atleast_2d(np.asarray(x, dtype=float))
        return np.column_stack([f(x) for f in compiled])

    axes = np.linspace(-1.0, 1.0, grid)
    G = np.array(list(product(axes, repeat=k)))
    P = predict(G)
    norm = {}
    for n, f in zip(names, fns):
        v = float((normalise_by or {}).get(n, f(dict.fromkeys(factors, 0.0))))
        if not np.isfinite(v) or v <= 0:
            raise ValueError(f"normaliser of {n!r} must be positive and finite, got {v}")
        norm[n] = v
    nv = np.array([norm[n] for n in names])
    from scipy import optimize  # lazy: scipy.optimize costs ~1 s to import

    bounds = [(-1.0, 1.0)] * k

    def polish_single(j, x0):
        res = optimize.minimize(lambda x: float(predict(x)[0, j]), x0, method="L-BFGS-B", bounds=bounds)
        return np.clip(res.x, -1, 1)

    def combined(x):
        return float((predict(x)[0] / nv).max())

    def polish_combined(x0):
        t0 = combined(x0)
        cons = {"type": "ineq", "fun": lambda z: z[k] - predict(z[:k])[0] / nv}
        res = optimize.minimize(
            lambda z: z[k],
            np.append(x0, t0),
            method="SLSQP",
            bounds=bounds + [(None, None)],
            constraints=[cons],
            options={"maxiter": 300, "ftol": 1e-14},
        )
        return np.clip(res.x[:k], -1, 1)

    rows = []
    method = f"grid {grid}^{k} + bounded local polish"

    def row(label, x, objective):
        p = predict(x)[0]
        r = {"criterion": label, "objective": float(objective)}
        r.update({f: float(v) for f, v in zip(factors, x)})
        r.update(fixed)
        r.update({f"predicted_{n}": float(v) for n, v in zip(names, p)})
        r.update({f"normalised_{n}": float(v) / norm[n] for n, v in zip(names, p)})
        r["on_boundary"] = "".join(f for f, v in zip(factors, x) if abs(abs(v) - 1) < 1e-6)
        r.update({"region": "box", "method": method})
        return r

    for j, n in enumerate(names):
        i = int(np.argmin(P[:, j]))
        best = G[i]
        x = polish_single(j, best)
        if predict(x)[0, j] > P[i, j]:
            x = best
        rows.append(row(n, x, predict(x)[0, j]))
    if criterion == "max_normalised":
        C = (P / nv).max(axis=1)
        order = np.argsort(C, kind="stable")[:5]
        x_best, c_best = G[order[0]], float(C[order[0]])
        for i in order:
            x = polish_combined(G[i])
            c = combined(x)
            if c < c_best - 1e-15:
                x_best, c_best = x, c
        rows.append(row("max_normalised", x_best, c_best))
    return pd.DataFrame(rows).set_index("criterion")
