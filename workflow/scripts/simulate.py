"""One track model through the interaction solver: NetCDF history and its model file.

A run that fails a numerical guard (or any model check) fails its own job, the run id
and the reason in the log and on the console.
"""

import sys

from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.errors import ModelError
from railtrack.io.atomic import log_to
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import write_run

log_to(snakemake.log[0])
model = snakemake.params.model
try:
    result = simulate(model)
except ModelError as exc:
    message = f"railtrack: run {snakemake.wildcards.run} failed: {exc}"
    print(message)
    print(message, file=sys.__stderr__)
    sys.exit(1)
write_run(result, snakemake.output.nc)
dump_model(model, snakemake.output.model)
print({k: v for k, v in result.info.items()})
print(maxima(result))
