# Helpers and constants shared by the rules (no other rule file defines any that is used elsewhere);
# config validation, the design, one model per run, the code inputs of each stage and the input
# functions of the opt-in targets.
import os
import sys
from pathlib import Path

from snakemake.utils import validate

# The workflow runs the railtrack of its own checkout (src/), whichever railtrack is installed, if any
# (another checkout, an older release, none); the job scripts, separate processes, get it by PYTHONPATH.
_SRC = str(Path(workflow.basedir) / "src")
sys.path.insert(0, _SRC)
if _SRC not in os.environ.get("PYTHONPATH", "").split(os.pathsep):
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (_SRC, os.environ.get("PYTHONPATH")) if p)

import railtrack
from railtrack.doe.errors import DesignError
from railtrack.errors import ModelError
from railtrack.io.tables import plain
from railtrack.runtime import snakemake_locks
from railtrack.study import alias_check as alias_study
from railtrack.study import followup as followup_study
from railtrack.study import models as study_models
from railtrack.study import solver_check as solver_check_study
from railtrack.study import speed_sweep as sweep_study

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


try:  # a bad config stops with railtrack's message (the key, the value, what is allowed), no traceback
    for _configfile in workflow.configfiles:  # Snakemake's loader keeps the last of repeated keys: refuse them
        study_models.check_config_file(_configfile)
    study_models.check_config_sections(config)  # load_case retired; base_model by the model validator
    validate(config, "../schemas/config.schema.yaml")
    study_models.check_factors(config["factors"])
    DESIGN = study_models.build_design(config)
    MODELS = study_models.run_models(config, DESIGN)  # plain, repr-stable dicts: one per run
except (ModelError, DesignError) as _error:
    sys.exit(f"railtrack: config error: {_error}")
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
# the design study: the design, the analysis and the tables (study/models.py makes the runs' models)
ANALYSIS_CODE = package_files("doe", "study/models.py", "study/design_study.py", "io/tables.py")
PLOT_CODE = package_files("plotting/style.py", "plotting/histories.py", "plotting/effects.py")
# the opt-in targets, each its own module of railtrack.study and its figure
SPEED_SWEEP_CODE = package_files(
    "dynamics/resonance.py", "study/speed_sweep.py", "plotting/style.py", "plotting/speed.py"
)
ALIAS_CHECK_CODE = package_files("study/alias_check.py", "plotting/style.py", "plotting/alias_check.py")
FOLLOWUP_CODE = package_files("study/followup.py", "plotting/style.py", "plotting/followup.py")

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


# ---- opt-in targets: speed sweep (speed_sweep.smk), alias check (alias_check.smk), follow-up (followup.smk)
SPEED_RUNS = sweep_study.speed_runs(config)  # run id "{point}_{kmh}" -> {point, speed_kmh}
SPEED_STUDY_POINTS = [p for p in config["speed_sweep"]["points"] if p != "centre"]


def speed_point_levels(point):
    if point == "centre":
        return {}
    import json

    with open(checkpoints.speed_points.get().output[0]) as fh:
        return json.load(fh)[point]


def speed_run_model(wildcards):
    meta = SPEED_RUNS[wildcards.run]
    return sweep_study.speed_point_model(config, speed_point_levels(meta["point"]), meta["speed_kmh"])


def speed_run_files(wildcards):
    if SPEED_STUDY_POINTS:
        checkpoints.speed_points.get()  # the study first; then the runs' models are known
    files = {run: f"results/speed/runs/{run}.nc" for run in SPEED_RUNS}
    files.update({f"{run}_model": f"results/speed/runs/{run}.yaml" for run in SPEED_RUNS})  # each run's model
    return files


def followup_table():
    import pandas as pd

    return pd.read_csv(checkpoints.followup_design.get().output.design, index_col="run")


def followup_model(wildcards):
    row = followup_table().loc[wildcards.run]
    return study_models.model_at(config, {f: float(row[f]) for f in config["factors"]})


def followup_run_files(wildcards):
    return [f"results/followup/runs/{run}.nc" for run in followup_table().index]


FULL_DESIGN = alias_study.full_design(config)
FULL_SOURCES = alias_study.full_run_sources(FULL_DESIGN, DESIGN, config["alias_check"]["reuse_study_runs"])
FULL_FILES = {
    run: f"results/runs/{src}.nc" if src else f"results/full/runs/{run}.nc" for run, src in FULL_SOURCES.items()
}


def full_run_model(wildcards):
    return study_models.model_at(config, FULL_DESIGN.coded.loc[wildcards.run].to_dict())
