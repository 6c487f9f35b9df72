"""Full quadratic model per response on the follow-up runs, optimum in the box, figure."""

import pandas as pd

from railtrack.plotting.followup import followup
from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = {
    "factors": snakemake.params.factors,
    "analysis": snakemake.params.analysis,
    "followup": snakemake.params.followup,
}
table = pd.read_csv(snakemake.input.design, index_col="run")
responses = study.read_responses(snakemake.input.runs)
out = study.fit_followup(config, table, responses)
study.write_csv(responses, snakemake.output.responses)
study.write_csv(out["coefficients"], snakemake.output.coefficients, index=False)
study.write_csv(out["predicted_vs_simulated"], snakemake.output.predicted, index=False)
study.write_csv(out["optimum"], snakemake.output.optimum, index=False)
study.dump_json(out["functions"], snakemake.output.functions)
followup(table, out["predicted_vs_simulated"], out["functions"], out["optimum"], snakemake.output.figure)
print(out["coefficients"].to_string())
print(out["optimum"].to_string())
