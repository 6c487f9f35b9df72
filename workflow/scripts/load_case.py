"""One example load case from config/models/: NetCDF history and contact-force figure."""

from railtrack import plots
from railtrack.atomic import log_to
from railtrack.interaction import simulate
from railtrack.modelfile import load_model
from railtrack.netcdf import to_dataset, write_atomic

log_to(snakemake.log[0])
result = simulate(load_model(snakemake.input.model))
ds = to_dataset(result)
write_atomic(ds, snakemake.output.nc)
plots.contact_force_history(ds, snakemake.output.png)
print("loss of contact at", result.info["contact_loss_intervals"])
