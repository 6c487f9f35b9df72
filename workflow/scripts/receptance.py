"""Exact vs finite-element receptance of the centre-point track."""

from railtrack.io.atomic import log_to
from railtrack.model.typed import parse_model
from railtrack.plotting.receptance import plot_receptance_comparison

log_to(snakemake.log[0])
plot_receptance_comparison(parse_model(snakemake.params.model), snakemake.output[0], f_max=3000)
