"""Every confirmation run of the study in one process (solver.method: periodic, rule confirm_periodic).

Each run is the model rule confirm (or confirm_box) would run, written as rule simulate writes a run
(railtrack.study.run_jobs.simulate_to_files).
"""

from railtrack.io.atomic import log_to
from railtrack.study.models import confirmation_model
from railtrack.study.run_jobs import simulate_to_files

log_to(snakemake.log[0])
config = {"factors": snakemake.params.factors, "base_model": snakemake.params.base_model}
for (criterion, table), nc, model_file in zip(snakemake.params.runs, snakemake.output.nc, snakemake.output.model):
    model, point = confirmation_model(config, snakemake.input[table], criterion)
    print(criterion, table, point)
    simulate_to_files(f"{table}:{criterion}", model, nc, model_file)
