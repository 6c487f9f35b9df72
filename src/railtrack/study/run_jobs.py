"""A workflow run job: one model through the solver into its NetCDF file and its model file.

The rules ``simulate`` (one run per job) and the periodic batches (``workflow/rules/periodic_batch.smk``,
several runs per job) write each run the same way.
"""

from __future__ import annotations

import sys

from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.errors import ModelError
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import write_run

__all__ = ["simulate_to_files"]


def simulate_to_files(run: str, model: dict, nc, model_file) -> None:
    """Simulate ``model`` and write ``nc`` (the run's NetCDF file), then ``model_file`` (its model).

    A run that fails a numerical guard or a model check ends the process with status 1, its run id and
    the reason printed to the log (stdout) and to the console (the process's stderr).
    """

    try:
        result = simulate(model)
    except ModelError as exc:
        message = f"railtrack: run {run} failed: {exc}"
        print(message)
        print(message, file=sys.__stderr__)
        sys.exit(1)
    write_run(result, nc)
    dump_model(model, model_file)
    print(run, {k: v for k, v in result.info.items()})
    print(run, maxima(result))
