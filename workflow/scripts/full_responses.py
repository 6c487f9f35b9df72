"""Maxima of the full-factorial runs (some read from the study's own runs) under the full run ids."""

import pandas as pd

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
rows = [study.read_responses([p]) for p in snakemake.input]
table = pd.concat(rows)
table.index = pd.Index(list(snakemake.params.runs), name="run")  # a reused file carries the study's run id
study.write_csv(table, snakemake.output[0])
