"""Confirmation run of the best combination of levels."""

import pandas as pd

from railtrack.dynamics.interaction import simulate
from railtrack.io.modelfile import dump_model
from railtrack.io.netcdf import to_dataset, write_atomic
from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = snakemake.config
optimum = pd.read_csv(snakemake.input.optimum)
point = study.optimum_point(optimum, "max_normalised", list(config["factors"]))
model = study.model_at(config, point)
write_atomic(to_dataset(simulate(model)), snakemake.output.nc)
dump_model(model, snakemake.output.model)
print(point)
