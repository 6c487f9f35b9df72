"""Best combination of levels with predicted and (confirmation run) simulated maxima."""

import pandas as pd

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
optimum = pd.read_csv(snakemake.input.optimum)
if snakemake.input.confirmation:
    sim = study.read_responses([snakemake.input.confirmation]).iloc[0]
    for r in study.STRESS_RESPONSES:
        col = f"predicted_{r}"
        if col in optimum:
            optimum[f"simulated_{r}"] = [sim[r] if c == "max_normalised" else float("nan") for c in optimum.criterion]
study.write_csv(optimum, snakemake.output[0], index=False)
print(optimum.to_string())
