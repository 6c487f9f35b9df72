"""Confirmation run of one criterion's best combination of levels (the combined criterion by default)."""

import pandas as pd

from railtrack.dynamics.run import simulate
from railtrack.io.atomic import log_to
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import write_run
from railtrack.study.confirmation import COMBINED
from railtrack.study.models import factor_letters, model_at, optimum_point

log_to(snakemake.log[0])
config = {"factors": snakemake.params.factors, "base_model": snakemake.params.base_model}
criterion = dict(snakemake.wildcards).get("criterion", COMBINED)
optimum = pd.read_csv(snakemake.input.optimum)
point = optimum_point(optimum, criterion, factor_letters(config))
model = model_at(config, point)
write_run(simulate(model), snakemake.output.nc)
dump_model(model, snakemake.output.model)
print(criterion, point)
