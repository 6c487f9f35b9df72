"""Maxima of every run in one table."""

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.design_study import read_responses

log_to(snakemake.log[0])
write_csv(read_responses(snakemake.input), snakemake.output[0])
