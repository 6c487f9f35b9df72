"""Effects, curvature check, empirical functions and best levels."""

import pandas as pd

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
design = study.build_design(config)
responses = pd.read_csv(snakemake.input.responses, index_col="run")
out = study.analyse_study(config, design, responses)
study.write_csv(out["effects"], snakemake.output.effects, index=False)
study.write_csv(out["curvature"], snakemake.output.curvature, index=False)
study.write_csv(out["empirical"], snakemake.output.empirical, index=False)
study.write_csv(out["predicted_vs_simulated"], snakemake.output.predicted, index=False)
study.write_csv(out["optimum"], snakemake.output.optimum, index=False)
study.dump_json(out["functions"], snakemake.output.functions)
print(out["curvature"].to_string())
