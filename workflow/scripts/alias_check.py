"""Full-factorial effects, the design's estimates against their aliased effects, the figure."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.model.responses import MAIN_RESPONSES
from railtrack.plotting.alias_check import alias_check
from railtrack.study.alias_check import alias_check_tables, full_design
from railtrack.study.models import build_design

log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
design = build_design(config)
full = full_design(config)
responses = pd.read_csv(snakemake.input.responses, index_col="run")
out = alias_check_tables(config, design, full, responses)
write_csv(out["comparison"], snakemake.output.table, index=False)
write_csv(out["effects"], snakemake.output.effects)
write_csv(out["members"], snakemake.output.members, index=False)
names = [r for r in MAIN_RESPONSES if r in set(out["comparison"].response)]
alias_check(out["comparison"], out["members"], snakemake.output.figure, names)
c = out["comparison"]
print("largest |identity error|:", c.identity_error.abs().max())
print(
    c[c.kind == "2fi chain"][
        ["response", "term", "estimate", "two_factor_sum", "higher_order_sum", "largest_member"]
    ].to_string()
)
