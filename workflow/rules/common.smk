# Helpers shared by the rules: config validation, the design and one model per run.
from pathlib import Path

from snakemake.utils import validate

import railtrack
from railtrack import study

validate(config, "../schemas/config.schema.yaml")
study.check_factors(config["factors"])
DESIGN = study.build_design(config)
MODELS = study.run_models(config, DESIGN)  # plain, repr-stable dicts: one per run
RUNS = list(MODELS)
CENTRE_RUN = DESIGN.centre_runs[0] if DESIGN.centre_runs else None

_PKG = Path(railtrack.__file__).parent
# Snakemake does not see edits to the imported package: list the files each stage depends on.
SOLVER_CODE = sorted(str(_PKG / f) for f in (
    "beam.py", "contact.py", "interaction.py", "modal.py", "netcdf.py", "parameters.py",
    "sections.py", "stresses.py", "threads.py", "track.py", "data/sections.yaml"))
ANALYSIS_CODE = sorted(str(p) for p in (_PKG / "doe").glob("*.py")) + [str(_PKG / "study.py")]
PLOT_CODE = [str(_PKG / "plots.py")]

FIGURE_NAMES = ["stress_histories", "wheel_histories", "main_effects", "half_normal",
                "interaction", "predicted_vs_simulated"]
if CENTRE_RUN is None:
    FIGURE_NAMES = FIGURE_NAMES[2:]
FIGURES = expand("results/figures/{name}.png", name=FIGURE_NAMES)


def run_model(wildcards):
    return MODELS[wildcards.run]
