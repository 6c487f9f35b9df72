"""The periodic study's conclusions against the default solver's (railtrack.study.solver_comparison)."""

from pathlib import Path

from railtrack.io.atomic import log_to
from railtrack.study.solver_comparison import write_solver_comparison

log_to(snakemake.log[0])
default = Path(snakemake.input.default[0]).parent
periodic = Path(snakemake.input.periodic[0]).parent
print(write_solver_comparison(default, periodic, snakemake.output.markdown, snakemake.output.table))
