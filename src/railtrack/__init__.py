"""railtrack: vertical dynamic interaction between a moving wheel-set mass and a
flexible railway track, and a fractional-factorial track design study.

Built from G. Bureika, R. Subačius, "Mathematical model of dynamic interaction
between wheel-set and rail track" (after J.C.O. Nielsen, Vehicle System Dynamics
23 (1994) 115-132). SI units throughout.

The front door (docs/extending.md)::

    import railtrack
    model = railtrack.read_model("config/models/centre_point.yaml")
    result = railtrack.simulate(model)
    print(railtrack.maxima(result))
    railtrack.write_run(result, "run.nc")

The names are imported on first use, so ``import railtrack`` (and the command line's start)
stays cheap.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: public name -> the module that defines it
_EXPORTS = {
    "simulate": "railtrack.dynamics.run",
    "read_model": "railtrack.io.modelfile",
    "parse_model": "railtrack.model.typed",
    "write_run": "railtrack.io.netcdf",
    "maxima": "railtrack.dynamics.stresses",
    "section_maxima": "railtrack.dynamics.stresses",
    "ModelError": "railtrack.errors",
}
__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'railtrack' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
