"""Confirmation run of one criterion's best combination of levels (the combined criterion by default)."""

from railtrack.dynamics.run import simulate
from railtrack.io.atomic import log_to
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import write_run
from railtrack.study.confirmation import COMBINED
from railtrack.study.models import confirmation_model

log_to(snakemake.log[0])
config = {"factors": snakemake.params.factors, "base_model": snakemake.params.base_model}
criterion = dict(snakemake.wildcards).get("criterion", COMBINED)
model, point = confirmation_model(config, snakemake.input.optimum, criterion)
write_run(simulate(model), snakemake.output.nc)
dump_model(model, snakemake.output.model)
print(criterion, point)
