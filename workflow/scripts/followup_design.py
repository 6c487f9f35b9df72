"""The follow-up design: chosen factors on three levels (CCD or 3^k), the others fixed."""

import pandas as pd

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = {"factors": snakemake.params.factors, "followup": snakemake.params.followup}
effects = pd.read_csv(snakemake.input.effects) if "effects" in snakemake.input.keys() else None
optimum = pd.read_csv(snakemake.input.optimum) if "optimum" in snakemake.input.keys() else None
factors = study.followup_factors(config, effects)
table = study.followup_table(config, factors, optimum)
study.write_csv(table, snakemake.output.design)
print(factors)
print(table.to_string())
