# Helpers shared by the rules: config validation, the design and one model per run.
import sys
from pathlib import Path

from snakemake.utils import validate

import railtrack
from railtrack.runtime import snakemake_locks
from railtrack.study import design_study as study

# A killed run (SIGKILL, power loss) leaves its lock behind: remove it when its process is gone, so that
# a plain `snakemake -c2` resumes (rerun-incomplete in profiles/default reruns its unfinished jobs).
if workflow.is_main_process:
    _released = snakemake_locks.release_stale_locks()
    if _released:
        logger.warning(_released)
    if not any(Path(".snakemake/locks").glob("*.lock")):
        snakemake_locks.claim()


onstart:
    snakemake_locks.claim()  # this process holds the lock now


for _configfile in workflow.configfiles:  # Snakemake's loader keeps the last of repeated keys: refuse them
    study.check_config_file(_configfile)
validate(config, "../schemas/config.schema.yaml")
study.check_factors(config["factors"])
DESIGN = study.build_design(config)
MODELS = study.run_models(config, DESIGN)  # plain, repr-stable dicts: one per run
RUNS = list(MODELS)
CENTRE_RUN = DESIGN.centre_runs[0] if DESIGN.centre_runs else None

_PKG = Path(railtrack.__file__).parent


def package_files(*parts):
    """Files of the package's layers (subpackage names or module paths): Snakemake does not see edits
    to an imported package, so each stage lists the code it depends on."""
    out = []
    for part in parts:
        path = _PKG / part
        out += sorted(str(p) for p in path.rglob("*") if p.suffix in {".py", ".yaml"}) if path.is_dir() else [str(path)]
    return out


# the solver: the model specification, the track, the dynamics, the NetCDF writer and the BLAS threads
SOLVER_CODE = package_files("model", "track", "dynamics", "io/netcdf.py", "runtime/threads.py")
ANALYSIS_CODE = package_files("doe", "study/design_study.py")
PLOT_CODE = package_files("plotting/style.py", "plotting/histories.py", "plotting/effects.py")

FIGURE_NAMES = [
    "stress_histories",
    "wheel_histories",
    "main_effects",
    "half_normal",
    "interaction",
    "predicted_vs_simulated",
]
if CENTRE_RUN is None:
    FIGURE_NAMES = FIGURE_NAMES[2:]
FIGURES = expand("results/figures/{name}.png", name=FIGURE_NAMES)


def run_model(wildcards):
    return MODELS[wildcards.run]


# ---- opt-in targets: speed sweep (speed.smk) and follow-up (followup.smk) ----------------------------
# package files of the opt-in targets (Snakemake does not see edits to the imported package)
BEYOND_CODE = package_files("dynamics/resonance.py", "plotting/style.py", "plotting/speed.py", "plotting/alias_check.py", "plotting/followup.py")
SPEED_RUNS = study.speed_runs(config)  # run id "{point}_{kmh}" -> {point, speed_kmh}
_SPEED_STUDY_POINTS = [p for p in config["speed_sweep"]["points"] if p != "centre"]


def speed_point_levels(point):
    if point == "centre":
        return {}
    import json

    with open(checkpoints.speed_points.get().output[0]) as fh:
        return json.load(fh)[point]


def speed_run_model(wildcards):
    meta = SPEED_RUNS[wildcards.run]
    return study.speed_point_model(config, speed_point_levels(meta["point"]), meta["speed_kmh"])


def speed_run_files(wildcards):
    if _SPEED_STUDY_POINTS:
        checkpoints.speed_points.get()  # the study first; then the runs' models are known
    return {run: f"results/speed/runs/{run}.nc" for run in SPEED_RUNS}


def followup_table():
    import pandas as pd

    return pd.read_csv(checkpoints.followup_design.get().output.design, index_col="run")


def followup_model(wildcards):
    row = followup_table().loc[wildcards.run]
    return study.model_at(config, {f: float(row[f]) for f in config["factors"]})


def followup_run_files(wildcards):
    return [f"results/followup/runs/{run}.nc" for run in followup_table().index]
