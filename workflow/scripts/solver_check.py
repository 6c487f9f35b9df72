"""The design's runs with the modal and the direct solver: maxima and conclusions side by side."""

from railtrack.io.atomic import log_to
from railtrack.io.tables import write_csv
from railtrack.study.design_study import read_responses
from railtrack.study.models import build_design
from railtrack.study.solver_check import compare_conclusions, compare_maxima

log_to(snakemake.log[0])
config = {"design": snakemake.params.design, "factors": snakemake.params.factors, "analysis": snakemake.params.analysis}
modal, direct = read_responses(snakemake.input.modal), read_responses(snakemake.input.direct)
names = [r for r in config["analysis"]["responses"] if r in direct]
maxima = compare_maxima(modal, direct, names, snakemake.params.centre_run, snakemake.params.tolerance)
out = compare_conclusions(config, build_design(config), modal, direct, maxima)
write_csv(maxima, snakemake.output.maxima, index=False)
write_csv(out["conclusions"], snakemake.output.conclusions, index=False)
write_csv(out["best_levels"], snakemake.output.best_levels, index=False)
print(out["conclusions"].to_string())
print(out["best_levels"].to_string())
