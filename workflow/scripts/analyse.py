"""The runs' maxima in one table; effects, curvature check, empirical functions and best levels."""

import sys

import pandas as pd

from railtrack.errors import ModelError
from railtrack.io.atomic import log_to
from railtrack.io.tables import dump_json, write_csv
from railtrack.study.design_study import analyse_study, read_responses
from railtrack.study.models import build_design

log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
design = build_design(config)
try:
    responses = read_responses(snakemake.input.runs)  # every run file verified first (railtrack.io.verify)
except ModelError as exc:
    print(f"railtrack: analysis refused: {exc}")
    print(f"railtrack: analysis refused: {exc}", file=sys.__stderr__)
    sys.exit(1)
relative = None
if snakemake.input.uncertainty:  # each run's maximum +- the response's relative discretisation uncertainty
    u = pd.read_csv(snakemake.input.uncertainty, index_col="response")["relative_uncertainty"]
    relative = {r: float(v) for r, v in u.items()}
    for r, v in relative.items():
        responses[f"{r}_uncertainty"] = v * responses[r]
write_csv(responses, snakemake.output.responses)
# analysed as written, so that the analysis of a given responses.csv does not depend on how it was made
responses = pd.read_csv(snakemake.output.responses, index_col="run")
out = analyse_study(config, design, responses, relative)
write_csv(out["effects"], snakemake.output.effects, index=False)
write_csv(out["curvature"], snakemake.output.curvature, index=False)
write_csv(out["empirical"], snakemake.output.empirical, index=False)
write_csv(out["predicted_vs_simulated"], snakemake.output.predicted, index=False)
write_csv(out["optimum"], snakemake.output.optimum, index=False)
write_csv(out["box_optimum"], snakemake.output.box_optimum, index=False)
dump_json(out["functions"], snakemake.output.functions)
print(out["curvature"].to_string())
