"""Linear conversion between coded (-1..+1) and physical factor values.

``x = low + (x_coded + 1) / 2 (high - low)`` and its inverse
``x_coded = 2 (x - low) / (high - low) - 1``, so low <-> -1, high <-> +1, centre <-> 0;
the coded level -1 gives ``low`` exactly. :func:`physical_level` and :func:`coded_level` are
the scalar forms (the study's factor levels use them), :func:`to_physical` and
:func:`to_coded` apply them to tables.
"""

from __future__ import annotations

from typing import Mapping

import pandas as pd

from .errors import DesignError

__all__ = ["physical_level", "coded_level", "to_physical", "to_coded"]


def physical_level(coded, low, high):
    """Physical value at a coded level: ``low + (coded + 1) / 2 (high - low)``."""
    return low + (coded + 1.0) / 2.0 * (high - low)


def coded_level(x, low, high):
    """Coded level of a physical value (inverse of :func:`physical_level`)."""
    return 2.0 * (x - low) / (high - low) - 1.0


def _check(levels: Mapping[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
    out = {}
    for f, lv in levels.items():
        try:
            low, high = (float(v) for v in lv)
        except (TypeError, ValueError):
            raise DesignError(f"levels[{f!r}] must be a (low, high) pair of numbers, got {lv!r}") from None
        if low == high:
            raise DesignError(f"levels[{f!r}]: low and high are equal ({low}); they must differ")
        out[f] = (low, high)
    return out


def _apply(data, levels, fn):
    lv = _check(levels)
    if isinstance(data, pd.DataFrame):
        out = data.astype({c: float for c in data.columns if c in lv}).copy()
        for c in data.columns:
            if c in lv:
                out[c] = fn(data[c].astype(float), *lv[c])
        return out
    if isinstance(data, pd.Series):
        out = data.copy().astype(object)
        for c in data.index:
            if c in lv:
                out[c] = float(fn(float(data[c]), *lv[c]))
        try:
            return out.astype(float)
        except (TypeError, ValueError):
            return out
    if isinstance(data, Mapping):
        return {c: (float(fn(float(v), *lv[c])) if c in lv else v) for c, v in data.items()}
    raise DesignError(f"expected a DataFrame, Series or dict, got {type(data).__name__}")


def to_physical(coded, levels: Mapping[str, tuple[float, float]]):
    """Coded values -> physical values.

    Parameters
    ----------
    coded : pandas.DataFrame, pandas.Series or dict
        Coded values, columns/keys are factor letters.
    levels : dict of str to (float, float)
        Factor letter -> (low, high) physical levels.  Columns not in
        ``levels`` are passed through unchanged.

    Returns
    -------
    Same type as ``coded``
        :func:`physical_level` of each value.
    """
    return _apply(coded, levels, physical_level)


def to_coded(physical, levels: Mapping[str, tuple[float, float]]):
    """Physical values -> coded values (inverse of :func:`to_physical`).

    Parameters
    ----------
    physical : pandas.DataFrame, pandas.Series or dict
        Physical values, columns/keys are factor letters.
    levels : dict of str to (float, float)
        Factor letter -> (low, high).

    Returns
    -------
    Same type as ``physical``
        :func:`coded_level` of each value.
    """
    return _apply(physical, levels, coded_level)
