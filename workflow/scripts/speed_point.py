"""Coded levels of the study's best (optimum.csv) and/or worst (responses.csv) point."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import dump_json, plain
from railtrack.study.models import build_design
from railtrack.study.speed_sweep import study_point

log_to(snakemake.log[0])
design = build_design({"design": snakemake.params.design, "factors": snakemake.params.factors})
points = {}
if "best" in snakemake.input.keys():
    points["best"] = study_point("best", design, optimum=pd.read_csv(snakemake.input.best))
if "worst" in snakemake.input.keys():
    responses = pd.read_csv(snakemake.input.worst, index_col="run")
    points["worst"] = study_point("worst", design, responses=responses)
dump_json(plain(points), snakemake.output[0])
print(points)
