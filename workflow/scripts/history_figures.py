"""The stresses and the wheel over the centre run's passage (the paper's Fig. 2 and 3)."""

from pathlib import Path

import xarray as xr

from railtrack.io.atomic import log_to
from railtrack.io.verify import verify_run
from railtrack.plotting.histories import stress_histories, wheel_histories

log_to(snakemake.log[0])
out = {Path(p).stem: p for p in snakemake.output}
verify_run(snakemake.input.centre)
with xr.open_dataset(snakemake.input.centre) as ds:
    ds.load()
stress_histories(ds, out["stress_histories"])
wheel_histories(ds, out["wheel_histories"])
