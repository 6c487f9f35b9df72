"""Full quadratic model per response on the follow-up runs, optimum in the box, figure."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import dump_json, write_csv
from railtrack.plotting.followup import followup
from railtrack.study.design_study import read_responses
from railtrack.study.followup import fit_followup

log_to(snakemake.log[0])
config = {
    "factors": snakemake.params.factors,
    "analysis": snakemake.params.analysis,
    "followup": snakemake.params.followup,
}
table = pd.read_csv(snakemake.input.design, index_col="run")
responses = read_responses(snakemake.input.runs)
out = fit_followup(config, table, responses)
write_csv(responses, snakemake.output.responses)
write_csv(out["coefficients"], snakemake.output.coefficients, index=False)
write_csv(out["predicted_vs_simulated"], snakemake.output.predicted, index=False)
write_csv(out["optimum"], snakemake.output.optimum, index=False)
dump_json(out["functions"], snakemake.output.functions)
followup(table, out["predicted_vs_simulated"], out["functions"], snakemake.output.figure)
print(out["coefficients"].to_string())
print(out["optimum"].to_string())
