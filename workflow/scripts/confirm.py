"""Confirmation run of the best combination of levels."""

import pandas as pd

from railtrack import study
from railtrack.interaction import simulate
from railtrack.modelfile import dump_model
from railtrack.netcdf import to_dataset, write_atomic

study.log_to(snakemake.log[0])
config = snakemake.config
optimum = pd.read_csv(snakemake.input.optimum)
point = study.optimum_point(optimum, "max_normalised", list(config["factors"]))
model = study.model_at(config, point)
write_atomic(to_dataset(simulate(model)), snakemake.output.nc)
dump_model(model, snakemake.output.model)
print(point)
