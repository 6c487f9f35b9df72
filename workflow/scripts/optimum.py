"""Best combination of levels with predicted and (confirmation run) simulated maxima."""

import pandas as pd

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.model.responses import STRESSES
from railtrack.study.design_study import read_responses

log_to(snakemake.log[0])
optimum = pd.read_csv(snakemake.input.optimum)
if snakemake.input.confirmation:
    sim = read_responses([snakemake.input.confirmation]).iloc[0]
    for r in STRESSES:
        col = f"predicted_{r}"
        if col in optimum:
            optimum[f"simulated_{r}"] = [sim[r] if c == "max_normalised" else float("nan") for c in optimum.criterion]
write_csv(optimum, snakemake.output[0], index=False)
print(optimum.to_string())
