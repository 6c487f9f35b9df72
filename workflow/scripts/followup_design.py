"""The follow-up design: chosen factors on three levels (CCD or 3^k), the others fixed."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.followup import followup_factors, followup_table

log_to(snakemake.log[0])
config = {"factors": snakemake.params.factors, "followup": snakemake.params.followup}
effects = pd.read_csv(snakemake.input.effects) if "effects" in snakemake.input.keys() else None
optimum = pd.read_csv(snakemake.input.optimum) if "optimum" in snakemake.input.keys() else None
factors = followup_factors(config, effects)
table = followup_table(config, factors, optimum)
write_csv(table, snakemake.output.design)
print(factors)
print(table.to_string())
