"""The design's figures (the centre run's passage: history_figures.py)."""

from pathlib import Path

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.model.responses import STRESSES
from railtrack.plotting.effects import half_normal, interaction, main_effects, predicted_vs_simulated
from railtrack.study.models import build_design

log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
design = build_design(config)
responses = pd.read_csv(snakemake.input.responses, index_col="run")
effects = pd.read_csv(snakemake.input.effects)
names = [r for r in STRESSES if r in responses]
out = {Path(p).stem: p for p in snakemake.output}
coded = design.coded.loc[design.factorial_runs]
factor_names = {k: v["name"] for k, v in config["factors"].items()}
main_effects(coded, responses, names + ["contact_force"], out["main_effects"], factor_names)
half_normal(effects, names, out["half_normal"])
chains = effects[
    (effects.kind == "2fi chain") & effects.term.str.contains("=") & (effects.response == "sigma_sleeper_centre")
]
top = (
    chains.sort_values("abs_effect").iloc[-1]
    if len(chains)
    else effects[effects.kind == "2fi chain"].sort_values("abs_effect").iloc[-1]
)
interaction(coded, responses, top.response, top.term, out["interaction"])
predicted_vs_simulated(pd.read_csv(snakemake.input.predicted), out["predicted_vs_simulated"])
