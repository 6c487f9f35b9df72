"""Empirical (response-surface) functions in coded units.

``y_hat(x) = b0 + sum_j b_j x_j + sum_chains b_c x_u x_v`` where ``x`` are
coded factor values (low = -1, high = +1), ``b0`` is the mean of the factorial
runs and every coefficient is half the corresponding effect.  A 2fi chain
(e.g. ``AB=CF=DG``) estimates only the *sum* of its aliased interactions; its
coefficient is attributed to one representative product (by default the
first-listed 2fi, here ``x_A x_B``) unless another representative is chosen.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import pandas as pd

from .coding import to_coded

__all__ = ["EmpiricalFunction"]

_TOL = 1e-12


@dataclass
class EmpiricalFunction:
    """A fitted multilinear function of the coded factors.

    Attributes
    ----------
    response : str
        Name of the response.
    intercept : float
        Mean of the factorial runs (prediction at the design centre).
    coefficients : dict of str to float
        Term label (``"A"``, ``"AB=CF=DG"``) -> coefficient (effect / 2) of the
        product of the representative's factors.
    representatives : dict of str to str
        Term label -> word whose product is evaluated (``"A"``, ``"AB"``).
    factors : tuple of str
        All factor letters of the design (the coordinates of a point).
    """

    response: str
    intercept: float
    coefficients: dict[str, float]
    representatives: dict[str, str]
    factors: tuple[str, ...]
    note: str = field(
        default="coded units: low = -1, centre = 0, high = +1; "
        "a chain coefficient is attributed to its representative 2fi"
    )

    def __post_init__(self):
        self.factors = tuple(self.factors)
        self.intercept = float(self.intercept)
        self.coefficients = {k: float(v) for k, v in self.coefficients.items()}
        self.representatives = {k: self.representatives.get(k, k.split("=")[0]) for k in self.coefficients}
        for term, rep in self.representatives.items():
            bad = [c for c in rep if c not in self.factors]
            if bad or not rep:
                raise ValueError(
                    f"representative {rep!r} of term {term!r} uses letters "
                    f"not among the factors {''.join(self.factors)}"
                )

    # ---------------------------------------------------------------- helpers
    @property
    def used_factors(self) -> list[str]:
        """Factors appearing in a term with non-zero coefficient."""
        used = {c for t, rep in self.representatives.items() if self.coefficients[t] != 0 for c in rep}
        return [f for f in self.factors if f in used]

    def _frame(self, point) -> tuple[pd.DataFrame, bool]:
        if isinstance(point, pd.DataFrame):
            df, single = point, False
        elif isinstance(point, pd.Series):
            df, single = point.to_frame().T, True
        elif isinstance(point, Mapping):
            df, single = pd.DataFrame([dict(point)]), True
        else:
            raise TypeError("point must be a dict, pandas Series or DataFrame of coded values")
        missing = [f for f in self.used_factors if f not in df.columns]
        if missing:
            raise ValueError(
                f"point lacks coded value(s) for factor(s) {', '.join(missing)} "
                f"used by the empirical function of {self.response!r}"
            )
        return df, single

    def _eval_frame(self, df: pd.DataFrame) -> np.ndarray:
        y = np.full(len(df), self.intercept, dtype=float)
        for term, coef in self.coefficients.items():
            if coef == 0:
                continue
            prod = np.ones(len(df))
            for ch in self.representatives[term]:
                prod = prod * df[ch].to_numpy(dtype=float)
            y = y + coef * prod
        return y

    # ---------------------------------------------------------------- API
    def __call__(self, coded_point):
        """Predicted response at coded point(s).

        Parameters
        ----------
        coded_point : dict, pandas.Series or pandas.DataFrame
            Coded factor values (factor letters as keys/columns).  Factors the
            function does not use may be omitted.

        Returns
        -------
        float or pandas.Series
            A float for a single point, a Series (same index) for a DataFrame.
        """
        df, single = self._frame(coded_point)
        y = self._eval_frame(df)
        if single:
            return float(y[0])
        return pd.Series(y, index=df.index, name=self.response)

    def predict_array(self, x: np.ndarray) -> np.ndarray:
        """Vectorised prediction for an ``(n, k)`` array in factor order."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        return self._eval_frame(pd.DataFrame(x, columns=list(self.factors)))

    def extrapolation_flags(self, point):
        """Per-factor flags ``|x| > 1`` (outside the examined region).

        Parameters
        ----------
        point : dict, pandas.Series or pandas.DataFrame
            Coded values.

        Returns
        -------
        dict of str to bool, or pandas.DataFrame of bool
        """
        df, single = self._frame(point)
        cols = [f for f in self.factors if f in df.columns]
        flags = df[cols].astype(float).abs() > 1 + _TOL
        if single:
            return {c: bool(flags[c].iloc[0]) for c in cols}
        return flags

    def extrapolating(self, point):
        """True where any factor lies outside ``[-1, 1]``.

        Parameters
        ----------
        point : dict, pandas.Series or pandas.DataFrame
            Coded values.

        Returns
        -------
        bool or pandas.Series of bool
        """
        flags = self.extrapolation_flags(point)
        if isinstance(flags, dict):
            return any(flags.values())
        return flags.any(axis=1)

    def evaluate(self, points) -> pd.DataFrame:
        """Predictions with extrapolation flags.

        Parameters
        ----------
        points : dict, pandas.Series or pandas.DataFrame
            Coded values.

        Returns
        -------
        pandas.DataFrame
            Columns ``predicted``, ``extrapolating`` (bool) and
            ``extrapolated_factors`` (letters outside [-1, 1]).
        """
        df, _ = self._frame(points)
        flags = self.extrapolation_flags(df)
        return pd.DataFrame(
            {
                "predicted": self._eval_frame(df),
                "extrapolating": flags.any(axis=1).to_numpy(),
                "extrapolated_factors": ["".join(c for c in flags.columns if row[c]) for _, row in flags.iterrows()],
            },
            index=df.index,
        )

    def predict_physical(self, point, levels: Mapping[str, tuple[float, float]]):
        """Predict at physical value(s): converted to coded units first.

        Parameters
        ----------
        point : dict, pandas.Series or pandas.DataFrame
            Physical factor values keyed by factor letter.
        levels : dict of str to (float, float)
            Factor letter -> (low, high) physical levels.

        Returns
        -------
        float or pandas.Series
        """
        return self(to_coded(point, levels))

    def formula(self, digits: int = 4) -> str:
        """Readable formula, e.g. ``"y = 10 + 3*A - 2*B + 0.8*A*B"``."""
        parts = [f"{self.intercept:.{digits}g}"]
        for term, coef in self.coefficients.items():
            rep = "*".join(self.representatives[term])
            parts.append(f"{'-' if coef < 0 else '+'} {abs(coef):.{digits}g}*{rep}")
        return f"{self.response} = " + " ".join(parts)

    def to_dict(self) -> dict:
        """JSON-serialisable description (see :meth:`from_dict`)."""
        return {
            "response": str(self.response),
            "intercept": float(self.intercept),
            "coefficients": {str(k): float(v) for k, v in self.coefficients.items()},
            "representatives": {str(k): str(v) for k, v in self.representatives.items()},
            "factors": list(self.factors),
            "units": "coded",
            "note": self.note,
        }

    @classmethod
    def from_dict(cls, data: Mapping) -> "EmpiricalFunction":
        """Inverse of :meth:`to_dict`."""
        return cls(
            response=data["response"],
            intercept=data["intercept"],
            coefficients=dict(data["coefficients"]),
            representatives=dict(data.get("representatives", {})),
            factors=tuple(data["factors"]),
        )

    def to_frame(self) -> pd.DataFrame:
        """Table of terms: ``term``, ``representative``, ``coefficient``.

        The first row is the intercept (term ``"mean"``).
        """
        rows = [{"term": "mean", "representative": "I", "coefficient": self.intercept}]
        rows += [
            {"term": t, "representative": self.representatives[t], "coefficient": c}
            for t, c in self.coefficients.items()
        ]
        return pd.DataFrame(rows)
