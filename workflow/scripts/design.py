"""Design table and alias structure of the study."""

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.design_study import alias_table, design_table
from railtrack.study.models import build_design

log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors}
design = build_design(config)
write_csv(design_table(config, design), snakemake.output.design)
write_csv(alias_table(design), snakemake.output.aliases, index=False)
print(design.summary() if hasattr(design, "summary") else design.name)
