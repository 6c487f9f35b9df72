"""Speed sweep table, wheel-track resonance per point and the figure."""

import pandas as pd

from railtrack.dynamics.resonance import wheel_track_resonance
from railtrack.io.atomic import log_to
from railtrack.io.modelfile import read_model
from railtrack.io.tables import write_csv
from railtrack.plotting.speed import speed_sweep
from railtrack.study.speed_sweep import speed_sweep_table

log_to(snakemake.log[0])
runs = snakemake.params.runs
paths = {run: snakemake.input[run] for run in runs}
resonances = {}
for point in dict.fromkeys(m["point"] for m in runs.values()):
    first = next(r for r, m in runs.items() if m["point"] == point)
    model = read_model(snakemake.input[f"{first}_model"])  # the model file of the point's first run
    resonances[point] = wheel_track_resonance(model)
table = speed_sweep_table(runs, paths, resonances)
res = pd.DataFrame([{"point": p, **r} for p, r in resonances.items()])
write_csv(table, snakemake.output.table, index=False)
write_csv(res, snakemake.output.resonance, index=False)
speed_sweep(table, res, snakemake.output.figure)
print(res.to_string())
print(table.to_string())
