"""Each criterion's best combination of levels: predicted beside its confirmation run (optimum.csv); the
best point inside the box beside a run at it (box_optimum.csv, rule box_optimum)."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.confirmation import COMBINED, box_optimum, centre_values, confirmed_optimum
from railtrack.study.design_study import read_responses

log_to(snakemake.log[0])
predicted = pd.read_csv(snakemake.input.optimum)
letters = [c for c in predicted.columns if len(c) == 1 and c.isupper()]
names = [c.removeprefix("predicted_") for c in predicted.columns if c.startswith("predicted_")]
conf = snakemake.input.confirmation
files = [conf] if isinstance(conf, str) else list(conf)
sims = read_responses(files) if files else pd.DataFrame()
# a run file is named after its criterion; the follow-up's single run (optimum.nc) is the combined criterion
simulated = {(stem if stem in set(predicted.criterion) else COMBINED): row for stem, row in sims.iterrows()}
if hasattr(snakemake.input, "design"):  # the design study: margins from its effects, its runs, its centre
    design = pd.read_csv(snakemake.input.design, index_col="run")[letters]
    effects = pd.read_csv(snakemake.input.effects)
    norm = centre_values(pd.read_csv(snakemake.input.responses, index_col="run"), design, names)
else:  # the follow-up (its own quadratic fit): no Lenth margins; the normalisers its table used
    design, effects = pd.DataFrame(columns=letters), None
    row = predicted.set_index("criterion").loc[COMBINED]
    norm = {r: float(row[f"predicted_{r}"] / row[f"normalised_{r}"]) for r in names}
if hasattr(snakemake.input, "corners"):  # the box: the stresses' corners simulated by their confirmation runs
    corners, curvature = pd.read_csv(snakemake.input.corners), pd.read_csv(snakemake.input.curvature)
    table = box_optimum(predicted, corners, simulated, effects, design, letters, norm, curvature)
else:
    table = confirmed_optimum(predicted, simulated, effects, design, letters, norm)
write_csv(table, snakemake.output[0], index=False)
print(table.to_string())
