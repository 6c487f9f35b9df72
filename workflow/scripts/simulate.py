"""One track model through the interaction solver: NetCDF history and its model file."""
from railtrack.atomic import log_to
from railtrack.interaction import simulate
from railtrack.modelfile import dump_model
from railtrack.netcdf import write_run
from railtrack.stresses import maxima

log_to(snakemake.log[0])
model = snakemake.params.model
result = simulate(model)
write_run(result, snakemake.output.nc)
dump_model(model, snakemake.output.model)
print({k: v for k, v in result.info.items()})
print(maxima(result))
