"""The refined runs (wider mode band, finer mesh) against the design's: relative uncertainty per response."""

from pathlib import Path

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.design_study import read_responses
from railtrack.study.discretisation import relative_uncertainty, uncertainty_table

log_to(snakemake.log[0])
base = read_responses(list(snakemake.input.base))
names = [r for r in snakemake.params.responses if r in base]
refined = {}
for p in snakemake.input.refined:
    run, kind = Path(p).stem.rsplit("_", 1)
    refined[(run, kind)] = read_responses([p]).iloc[0][names].to_dict()
table = uncertainty_table(base, refined, names)
write_csv(table, snakemake.output.table, index=False)
summary = relative_uncertainty(table)
write_csv(summary, snakemake.output.uncertainty, index=False)
print(table.to_string())
print(summary.to_string())
