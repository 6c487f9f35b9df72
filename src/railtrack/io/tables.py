"""Tables and JSON out: atomic CSV/JSON writers and repr-stable plain values.

Snakemake compares a job's ``params`` by ``repr()`` to decide whether it must rerun, so
values handed to it (models, config sections) go through :func:`plain` first: builtin
types only, dict keys sorted.
"""

from __future__ import annotations

import json

import numpy as np

from railtrack.io.atomic import atomic_path, write_text


def plain(obj):
    """Builtin types only (numpy scalars converted), dict keys sorted: a repr-stable copy."""
    if isinstance(obj, dict):
        return {str(k): plain(obj[k]) for k in sorted(obj)}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj)
    return obj


def dump_json(obj, path):
    """Write JSON atomically (keys sorted, numpy numbers as floats)."""
    write_text(json.dumps(obj, indent=2, sort_keys=True, default=float), path)


def write_csv(df, path, **kwargs):
    """Write a DataFrame as CSV atomically (``kwargs`` go to :meth:`pandas.DataFrame.to_csv`)."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, **kwargs)
