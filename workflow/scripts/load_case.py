"""One example load case from config/models/: NetCDF history and contact-force figure."""

from railtrack.dynamics.run import simulate
from railtrack.io.atomic import log_to
from railtrack.io.modelfile import read_model
from railtrack.io.netcdf import to_dataset, write_atomic
from railtrack.plotting.histories import contact_force_history

log_to(snakemake.log[0])
result = simulate(read_model(snakemake.input.model))
ds = to_dataset(result)
write_atomic(ds, snakemake.output.nc)
contact_force_history(ds, snakemake.output.png)
print("loss of contact at", result.info["contact_loss_intervals"])
