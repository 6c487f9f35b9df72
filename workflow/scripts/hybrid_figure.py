"""x_a/x_stat and F/F0 of the centre run: the paper's method against the seed's hybrid."""

import xarray as xr

from railtrack.io.atomic import log_to
from railtrack.plotting.hybrid import hybrid_wheel_histories

log_to(snakemake.log[0])
with xr.open_dataset(snakemake.input.paper) as paper, xr.open_dataset(snakemake.input.hybrid) as hybrid:
    hybrid_wheel_histories(
        {"paper's method (residual terms in the interaction)": paper, "seed's hybrid (Hertz contact)": hybrid},
        snakemake.output[0],
    )
