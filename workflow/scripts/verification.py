"""The verification summary of the study for the report (railtrack.study.report.verification_summary)."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.report import verification_summary

log_to(snakemake.log[0])
inp = snakemake.input
table = verification_summary(
    pd.read_csv(inp.responses, index_col="run"),
    pd.read_csv(inp.aliases),
    pd.read_csv(inp.predicted),
    pd.read_csv(inp.curvature),
    pd.read_csv(inp.optimum),
    required_resolution=snakemake.params.resolution,
)
write_csv(table, snakemake.output[0], index=False)
print(table.to_string())
