# solver.method: periodic (config/periodic.yaml): the runs of the study, the speed sweep and the alias check in
# a few jobs. A periodic run costs about 0.05 s inside the solver and about 0.6 s as a job of its own (a Python
# process, Snakemake's script preamble, the railtrack imports): PERIODIC_BATCHES jobs per set of runs, each
# simulating its share of the runs in one process and writing each run's own {run}.nc and {run}.yaml where the
# rules simulate, simulate_speed and simulate_full write them. A changed run model reruns its batch (the models
# are the batch's params). The batch rules name their outputs without wildcards, so Snakemake prefers them to
# the one-run rules for those files. With any other solver nothing here is defined: one job per run.
from types import SimpleNamespace

#: jobs per set of periodic runs (the study's, the speed sweep's, the alias check's): one per core of two
PERIODIC_BATCHES = 2


def periodic_batches(runs):
    """The run ids split into PERIODIC_BATCHES consecutive chunks (their order in the design or the sweep)."""
    runs = list(runs)
    n = min(PERIODIC_BATCHES, len(runs))
    return [runs[i * len(runs) // n : (i + 1) * len(runs) // n] for i in range(n)]


def _batch_models(model_of, batch):
    """params of a batch: run id -> model, evaluated when the job is planned (after speed_points for a sweep)."""

    def models(wildcards):
        return {run: model_of(SimpleNamespace(run=run)) for run in batch}

    return models


_PERIODIC_SETS = []  # (rule name, run ids, results directory, log directory, model function, extra inputs)
if RUNS and all(MODELS[r]["solver"]["method"] == "periodic" for r in RUNS):
    _PERIODIC_SETS = [
        ("simulate_periodic", RUNS, "results/runs", "logs/simulate", run_model, []),
        (
            "simulate_speed_periodic",
            list(SPEED_RUNS),
            "results/speed/runs",
            "logs/speed",
            speed_run_model,
            ["results/speed/points.json"] if SPEED_STUDY_POINTS else [],
        ),
        (
            "simulate_full_periodic",
            [r for r, src in FULL_SOURCES.items() if not src],
            "results/full/runs",
            "logs/full",
            full_run_model,
            [],
        ),
    ]

for _name, _runs, _results, _logs, _model_of, _extra in _PERIODIC_SETS:
    for _i, _batch in enumerate(periodic_batches(_runs)):

        rule:
            name:
                f"{_name}_{_i + 1}"
            input:
                code=SOLVER_CODE,
                extra=_extra,
            output:
                nc=[f"{_results}/{r}.nc" for r in _batch],
                model=[f"{_results}/{r}.yaml" for r in _batch],
            log:
                f"{_logs}/periodic_{_i + 1}.log",
            benchmark:
                f"{_logs.replace('logs/', 'logs/benchmarks/')}/periodic_{_i + 1}.tsv"
            conda:
                RAILTRACK_ENV
            resources:
                mem_mb=1000,
                runtime=10,
            params:
                runs=_batch,
                models=_batch_models(_model_of, _batch),
            script:
                "../scripts/simulate_batch.py"
