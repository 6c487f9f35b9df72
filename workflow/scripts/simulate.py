"""One track model through the interaction solver: NetCDF history and its model file.

A run that fails a numerical guard (or any model check) fails its own job, the run id
and the reason in the log and on the console.
"""

from railtrack.io.atomic import log_to
from railtrack.study.run_jobs import simulate_to_files

log_to(snakemake.log[0])
simulate_to_files(snakemake.wildcards.run, snakemake.params.model, snakemake.output.nc, snakemake.output.model)
