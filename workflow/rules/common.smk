# Helpers and constants shared by the rules (no other rule file defines any that is used elsewhere);
# config validation, the design, one model per run, the code inputs of each stage, the targets, the
# sub-studies and the input functions of the opt-in targets.
import copy
import sys
from pathlib import Path
from types import SimpleNamespace

from snakemake.utils import validate

try:  # the main snakemake process builds the runs' models with the package: say how to install it
    import railtrack
except ModuleNotFoundError:
    sys.exit(
        f"railtrack: the package is not installed in the Python that runs snakemake ({sys.executable}). "
        f'Install it with its test extras: python -m pip install -e "{workflow.basedir}[test]" (README, quick start)'
    )

# The sub-studies (paper, bogie) are this workflow again as Snakemake modules (substudies.smk): the
# lock handling and the warnings below belong to the main workflow only.
MAIN_STUDY = workflow.modifier.is_main_snakefile()
CONFIG_SCHEMA = "workflow/schemas/config.schema.yaml"

# The rules run the railtrack that is installed (pip install -e . in this checkout; the conda environment
# of workflow/envs/ with --sdm conda); one from elsewhere would not see edits to this checkout's src/
# (said before the study modules are imported: an older one may lack them).
_CHECKOUT_PKG = Path(workflow.basedir) / "src" / "railtrack"
if MAIN_STUDY and _CHECKOUT_PKG.is_dir() and Path(railtrack.__file__).parent.resolve() != _CHECKOUT_PKG.resolve():
    logger.warning(
        f"railtrack: the workflow runs railtrack {railtrack.__version__} from {Path(railtrack.__file__).parent}, "
        f"not this checkout's {_CHECKOUT_PKG}: edits there are not used. Install it: python -m pip install -e {workflow.basedir}"
    )

from railtrack.doe.errors import DesignError
from railtrack.errors import ModelError
from railtrack.io import studyconfig
from railtrack.io.tables import plain
from railtrack.runtime import code_fingerprint, slurm, snakemake_locks
from railtrack.study import alias_check as alias_study
from railtrack.study import config_checks
from railtrack.study import confirmation as confirmation_study
from railtrack.study import discretisation as discretisation_study
from railtrack.study import followup as followup_study
from railtrack.study import models as study_models
from railtrack.study import solver_check as solver_check_study
from railtrack.study import speed_sweep as sweep_study

# A killed run (SIGKILL, power loss) leaves its lock behind: remove it when its process is gone, so that
# a plain `snakemake -c2` resumes (rerun-incomplete in profiles/default reruns its unfinished jobs).
if MAIN_STUDY and workflow.is_main_process:
    _released = snakemake_locks.release_stale_locks()
    if _released:
        logger.warning(_released)
    if not any(Path(".snakemake/locks").glob("*.lock")):
        snakemake_locks.claim()


onstart:
    snakemake_locks.claim()  # this process holds the lock now
    if getattr(workflow.executor_plugin, "name", None) == "slurm":  # a plugin limitation: say it before waiting
        _problem = slurm.accounting_problem(getattr(workflow.executor_settings, "status_command", None))
        if _problem:
            sys.exit(f"railtrack: {_problem}")


try:  # a bad config stops with railtrack's message (the key, the value, what is allowed), no traceback
    if MAIN_STUDY:
        # Snakemake read the configfiles with YAML 1.1 (2.5e8 a string, repeated keys silently dropped) and hands
        # nested --config values over as strings: read them again with the model files' YAML 1.2 rule, in the
        # same order (the configfile directive's, --configfile's, then --config).
        _cli = [Path(f).resolve() for f in workflow.config_settings.configfiles]
        _directive = [Path(f).resolve() for f in workflow.configfiles if Path(f).resolve() not in _cli]
        config.clear()
        config.update(studyconfig.load_study_config([*_directive, *_cli], workflow.config_settings.config))
    study_models.check_config_sections(config)  # load_case retired; base_model by the model validator
    studyconfig.check_keys(config, studyconfig.read_config_file(Path(workflow.basedir) / CONFIG_SCHEMA))  # did you mean
    validate(config, f"../../{CONFIG_SCHEMA}")
    study_models.check_factors(config["factors"])
    config_checks.check_profile(config)  # the profile every run reads, named by its study key
    DESIGN = study_models.build_design(config)
    MODELS = study_models.run_models(config, DESIGN)  # plain, repr-stable dicts: one per run
    config_checks.check_late_options(config, MODELS)  # the opt-in targets' options, by the jobs' own guards
except (ModelError, DesignError) as _error:
    sys.exit(f"railtrack: config error: {_error}")
RUNS = list(MODELS)
CENTRE_RUN = DESIGN.centre_runs[0] if DESIGN.centre_runs else None


def package_files(*parts):
    """The code a stage depends on (subpackage names or module paths) as one fingerprint file whose mtime
    moves with the code (railtrack.runtime.code_fingerprint): Snakemake does not see edits to a package."""
    return [code_fingerprint.stage_fingerprint(*parts)]


# the solver: the model specification, the track, the dynamics, the NetCDF writer and the BLAS threads
SOLVER_CODE = package_files("study/run_jobs.py", "model", "track", "dynamics")
# the design study: the design, the analysis and the tables (study/models.py makes the runs' models)
ANALYSIS_CODE = package_files("doe", "study/models.py", "study/design_study.py", "io/tables.py")
PLOT_CODE = package_files("plotting/style.py", "plotting/histories.py", "plotting/effects.py")
# the opt-in targets, each its own module of railtrack.study and its figure
SPEED_SWEEP_CODE = package_files(
    "dynamics/resonance.py", "study/speed_sweep.py", "plotting/style.py", "plotting/speed.py"
)
ALIAS_CHECK_CODE = package_files("study/alias_check.py", "plotting/style.py", "plotting/alias_check.py")
FOLLOWUP_CODE = package_files("study/followup.py", "plotting/style.py", "plotting/followup.py")

# the centre run's passage (history_figures, drawn from that run alone) and the design's effects (figures)
HISTORY_FIGURES = (
    expand("results/figures/{name}.png", name=["stress_histories", "wheel_histories"]) if CENTRE_RUN else []
)
EFFECT_FIGURES = expand(
    "results/figures/{name}.png", name=["main_effects", "half_normal", "interaction", "predicted_vs_simulated"]
)
FIGURES = HISTORY_FIGURES + EFFECT_FIGURES


def run_model(wildcards):
    return MODELS[wildcards.run]


# all rules run the railtrack package in one environment: the installed one, or this conda
# environment with `--sdm conda` (docs/environment.md)
RAILTRACK_ENV = str(Path(workflow.basedir) / "workflow" / "envs" / "railtrack.yaml")

# Jobs of a second or so run in the main Snakemake process, not as cluster jobs waiting in the queue and the
# status poll: everything but the solver runs (and the opt-in targets' own short tables).
LOCAL_RULES = [
    "design",
    "analyse",
    "figures",
    "history_figures",
    "optimum",
    "box_optimum",
    "findings",
    "verification",
    "findings_page",
    "study_dataset",
    "discretisation",
    "corner_round",
    "corner_search_table",
]
workflow.localrules(*map(workflow.modifier.modify_rulename, LOCAL_RULES))  # paper_design etc. in a sub-study

# the discretisation uncertainty (analyse.smk): a few design runs again with a wider mode band and a finer mesh
DISC = config["discretisation"]
try:
    discretisation_study.check_runs(DISC["runs"], DESIGN.factorial_runs)
except ModelError as _error:
    sys.exit(f"railtrack: config error: {_error}")
DISC_FILES = expand("results/discretisation/runs/{run}_{kind}.nc", run=DISC["runs"], kind=discretisation_study.KINDS)
# the criteria of the optimum table: each stress of analysis.responses, then the combined criterion; one
# confirmation run each (analyse.smk: confirm)
CRITERIA = confirmation_study.criteria(config["analysis"]["responses"])
CONFIRM = config["analysis"]["confirm"]
CONFIRMATIONS = expand("results/confirmation/{criterion}.nc", criterion=CRITERIA) if CONFIRM else []
# the best point inside the box (analyse.smk: box_optimum): one run for the combined criterion, whose point may
# be interior; each stress's is its best corner, simulated by CONFIRMATIONS
BOX_CONFIRMATIONS = [f"results/confirmation/box/{confirmation_study.COMBINED}.nc"] if CONFIRM else []
BOX_TABLES = ["results/box_optimum.csv"] if CONFIRM and config["analysis"]["box_optimum"] else []


def study_targets():
    """The files of the default target `all`: the design, the tables, the figures, the report pages, the
    confirmation runs and the discretisation runs."""
    tables = ["responses", "effects", "curvature", "empirical", "optimum"]
    return [
        "results/design/design.csv",
        "results/design/aliases.csv",
        *[f"results/{name}.csv" for name in tables],
        "results/findings.md",
        "results/study.nc",
        *FIGURES,
        "results/verification.csv",
        "results/report/findings.html",
        *CONFIRMATIONS,  # every printed optimum simulated
        *BOX_TABLES,  # and the best point inside the box, with its run
        *DISC_FILES,  # the refined runs of the discretisation uncertainty
    ]


# ---- sub-studies (substudies.smk): this workflow again as a Snakemake module, with a configfile of
# config/ merged on top of this study's config; results/NAME/ and logs/NAME/ instead of results/, logs/
# (each sub-study's configfiles merged in order: paper_hybrid is the paper's study with the seed's hybrid)
SUBSTUDIES = {
    "paper": ["config/paper.yaml"],
    "bogie": ["config/bogie.yaml"],
    "paper_hybrid": ["config/paper.yaml", "config/paper_hybrid.yaml"],
    "periodic": ["config/periodic.yaml"],
}


def substudy_config(name):
    """This study's config with the sub-study's configfiles merged on top (checked like any configfile).

    A sub-study file's ``discretisation.runs`` are chosen for the default design (config/periodic.yaml:
    where the periodic solver's sigma_B converges slowest); with another design whose factorial runs do not
    include them, this study's own refined runs are kept, and the job log says so."""
    merged = copy.deepcopy(config)
    try:
        for path in SUBSTUDIES[name]:
            studyconfig.deep_update(merged, studyconfig.read_config_file(Path(workflow.basedir) / path))
        runs = merged["discretisation"]["runs"]
        factorial = study_models.build_design(merged).factorial_runs
        if any(r not in factorial for r in runs):
            print(
                f"railtrack: sub-study {name}: discretisation.runs {runs} of {', '.join(SUBSTUDIES[name])} are not "
                f"factorial runs of this design; its refined runs are this study's, {config['discretisation']['runs']}",
                file=sys.stderr,
            )
            merged["discretisation"]["runs"] = config["discretisation"]["runs"]
    except (ModelError, DesignError) as error:
        sys.exit(f"railtrack: config error: {error}")
    return merged


def substudy_results(name):
    """The results directory of a sub-study; None inside a sub-study (they do not nest)."""
    return f"results/{name}" if MAIN_STUDY else None


def substudy_responses(name):
    """The sub-study's responses once it has run (its results join the findings page), else nothing."""
    results = substudy_results(name)
    return [f"{results}/responses.csv"] if results and Path(results, "responses.csv").exists() else []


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


def direct_run_model(wildcards):
    """A design run's model with the direct Newmark solver (solver_check.smk)."""
    return solver_check_study.direct_model(MODELS[wildcards.run], config["solver_check"]["time_step"])


# ---- opt-in corner search (corners.smk): round n is a checkpoint naming the next batch of corners
CORNER_LETTERS = study_models.factor_letters(config)


def corner_round_input(wildcards):
    n = int(wildcards.round)
    if n == 0:
        return {
            "optimum": "results/analysis/optimum_predicted.csv",
            "responses": "results/responses.csv",
            "design": "results/design/design.csv",
            "confirmation": expand("results/confirmation/{criterion}.nc", criterion=CRITERIA),
        }
    previous = checkpoints.corner_round.get(round=str(n - 1)).output[0]
    import json

    with open(previous) as fh:
        to_run = json.load(fh)["to_run"]
    return {"previous": previous, "runs": [f"results/corners/runs/{c}.nc" for c in to_run]}


def corner_last_round(wildcards):
    import json

    n = 0
    while True:
        path = checkpoints.corner_round.get(round=str(n)).output[0]
        with open(path) as fh:
            if json.load(fh)["done"]:
                return path
        n += 1


# ---- solver.method: periodic (periodic_batch.smk): several runs per job
#: jobs per set of periodic runs (the study's, the speed sweep's, the alias check's): one per core of two
PERIODIC_BATCHES = 2


def periodic_batches(runs):
    """The run ids split into PERIODIC_BATCHES consecutive chunks (their order in the design or the sweep)."""
    runs = list(runs)
    n = min(PERIODIC_BATCHES, len(runs))
    return [runs[i * len(runs) // n : (i + 1) * len(runs) // n] for i in range(n)]


def batch_models(batch):
    """params of a batch: run id -> model, evaluated when the job is planned (after speed_points for a sweep)."""

    def models(wildcards):
        return {run: model_of(SimpleNamespace(run=run)) for run, _, model_of in batch}

    return models


def refined_run_model(run, kind):
    """The model of design run ``run`` refined by ``kind`` for the discretisation uncertainty (analyse.smk)."""
    return discretisation_study.refined_model(MODELS[run], kind, DISC["mode_factor"], DISC["mesh_factor"])
