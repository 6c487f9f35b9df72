"""The corner search's outcome per criterion (and against the full 2^k when alias_check has run)."""

import json

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study import corner_search

log_to(snakemake.log[0])
with open(snakemake.input.last) as fh:
    state = json.load(fh)
full = None
if snakemake.input.full:
    full = pd.read_csv(snakemake.input.full[0], index_col="run")
    full = full.set_axis([snakemake.params.full_corners[r] for r in full.index])
table = corner_search.summary(state, full, n_prior=len(state["prior"]))
write_csv(table, snakemake.output[0], index=False)
print(table.to_string())
