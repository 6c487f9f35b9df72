"""results/study.nc from the study's tables (railtrack.io.study_netcdf)."""

from railtrack.io.atomic import log_to
from railtrack.io.study_netcdf import write_study

log_to(snakemake.log[0])
inp = snakemake.input
print(write_study(inp.design, inp.responses, inp.effects, snakemake.params.factors, snakemake.output[0]))
