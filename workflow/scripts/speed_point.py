"""Coded levels of the study's best (optimum.csv) and/or worst (responses.csv) point."""

import pandas as pd

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
design = study.build_design({"design": snakemake.params.design, "factors": snakemake.params.factors})
points = {}
if "best" in snakemake.input.keys():
    points["best"] = study.study_point("best", design, optimum=pd.read_csv(snakemake.input.best))
if "worst" in snakemake.input.keys():
    responses = pd.read_csv(snakemake.input.worst, index_col="run")
    points["worst"] = study.study_point("worst", design, responses=responses)
study.dump_json(study._plain(points), snakemake.output[0])
print(points)
