"""Maxima of the full-factorial runs (some read from the study's own runs) under the full run ids."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.design_study import read_responses

log_to(snakemake.log[0])
rows = [read_responses([p]) for p in snakemake.input]
table = pd.concat(rows)
table.index = pd.Index(list(snakemake.params.runs), name="run")  # a reused file carries the study's run id
write_csv(table, snakemake.output[0])
