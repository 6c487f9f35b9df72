"""Full-factorial effects, the design's estimates against their aliased effects, the figure."""

import pandas as pd

from railtrack.plotting.alias_check import alias_check
from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
design = study.build_design(config)
full = study.full_design(config)
responses = pd.read_csv(snakemake.input.responses, index_col="run")
out = study.alias_check_tables(config, design, full, responses)
study.write_csv(out["comparison"], snakemake.output.table, index=False)
study.write_csv(out["effects"], snakemake.output.effects)
study.write_csv(out["members"], snakemake.output.members, index=False)
names = [r for r in study.STRESS_RESPONSES + ["contact_force"] if r in set(out["comparison"].response)]
alias_check(out["comparison"], out["members"], snakemake.output.figure, names)
c = out["comparison"]
print("largest |identity error|:", c.identity_error.abs().max())
print(
    c[c.kind == "2fi chain"][
        ["response", "term", "estimate", "two_factor_sum", "higher_order_sum", "largest_member"]
    ].to_string()
)
