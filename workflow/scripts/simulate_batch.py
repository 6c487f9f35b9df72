"""Several track models through the solver in one process (the periodic runs, workflow/rules/periodic_batch.smk).

Each run is written as rule simulate writes it (railtrack.study.run_jobs.simulate_to_files); a run that fails
a guard or a model check fails the job, its run id and the reason in the log and on the console.
"""

from railtrack.io.atomic import log_to
from railtrack.study.run_jobs import simulate_to_files

log_to(snakemake.log[0])
models = snakemake.params.models
for run, nc, model_file in zip(snakemake.params.runs, snakemake.output.nc, snakemake.output.model):
    simulate_to_files(run, models[run], nc, model_file)
