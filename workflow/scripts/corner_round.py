"""One round of the corner search: the last batch's maxima in, the next batch's corners out (JSON)."""

import json
from pathlib import Path

import pandas as pd

from railtrack.io.atomic import log_to, write_text
from railtrack.model.responses import STRESSES
from railtrack.study import corner_search
from railtrack.study.confirmation import centre_values, corner_id
from railtrack.study.design_study import read_responses

log_to(snakemake.log[0])
inp = snakemake.input
if hasattr(inp, "previous"):
    with open(inp.previous) as fh:
        state = json.load(fh)
    runs = read_responses(list(inp.runs)) if len(inp.runs) else pd.DataFrame()
    names = list(state["normalise_by"])
    state = corner_search.search_round(
        state, {c: row[names].to_dict() for c, row in runs.iterrows()}, {Path(p).stem: p for p in inp.runs}
    )
else:  # round 0: the design's factorial runs and the confirmation runs are known corners
    predicted = pd.read_csv(inp.optimum).set_index("criterion")
    letters = [c for c in predicted.columns if len(c) == 1 and c.isupper()]
    names = [r for r in STRESSES if f"predicted_{r}" in predicted]
    design = pd.read_csv(inp.design, index_col="run")
    responses = pd.read_csv(inp.responses, index_col="run")
    values, files = {}, {}
    for run, row in design[design["kind"] == "factorial"].iterrows():
        c = corner_id(row[letters].to_dict(), letters)
        values[c], files[c] = responses.loc[run, names].to_dict(), f"results/runs/{run}.nc"
    confirmations = read_responses(list(inp.confirmation))
    start = {}
    for crit, row in confirmations.iterrows():
        c = corner_id(predicted.loc[crit, letters].to_dict(), letters)
        start[crit] = c
        values.setdefault(c, row[names].to_dict())
        files.setdefault(c, f"results/confirmation/{crit}.nc")
    state = corner_search.start_state(
        letters,
        snakemake.params.criteria,
        start,
        values,
        files,
        centre_values(responses, design[letters], names),
        snakemake.params.max_rounds,
    )
    state["prior"] = sorted(values)  # corners known before the search ran any
    state = corner_search.search_round(state, {}, {})
write_text(json.dumps(state, indent=1, sort_keys=True), snakemake.output[0])
print(f"round {state['round']}: {len(state['to_run'])} corners to run: {state['to_run']}")
