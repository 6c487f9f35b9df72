"""Design table and alias structure of the study."""

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors}
design = study.build_design(config)
study.write_csv(study.design_table(config, design), snakemake.output.design)
study.write_csv(study.alias_table(design), snakemake.output.aliases, index=False)
print(design.summary() if hasattr(design, "summary") else design.name)
