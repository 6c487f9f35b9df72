"""Modules imported on their first use.

scipy costs about half a second of every process that imports it; the time-domain solvers and the
finite-track assembly need it, the periodic steady state does not. Binding ``sp = lazy_module("scipy.sparse")``
at module level keeps the code as it reads with ``import scipy.sparse as sp`` while a process that never
touches ``sp`` never imports scipy (``railtrack simulate`` of a periodic run).
"""

from __future__ import annotations

import importlib

__all__ = ["lazy_module"]


class _LazyModule:
    def __init__(self, name: str):
        self._name = name
        self._module = None

    def __getattr__(self, attr):  # called only for what the instance itself lacks: the module's names
        if self._module is None:
            self._module = importlib.import_module(self._name)
        return getattr(self._module, attr)

    def __repr__(self):
        return f"<lazy module {self._name!r}{'' if self._module is None else ' (imported)'}>"


def lazy_module(name: str):
    """A stand-in for ``importlib.import_module(name)`` that imports it at the first attribute access."""
    return _LazyModule(name)
