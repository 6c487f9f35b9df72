# solver.method: periodic (config/periodic.yaml): the runs of the study, the speed sweep and the alias check in
# a few jobs. A periodic run costs about 0.05 s inside the solver and about 0.6 s as a job of its own (a Python
# process, Snakemake's script preamble, the railtrack imports): PERIODIC_BATCHES jobs per set of runs, each
# simulating its share of the runs in one process and writing each run's own {run}.nc and {run}.yaml where the
# rules simulate, simulate_refined, simulate_speed, simulate_full, confirm and confirm_box write them. The study's
# batches carry the discretisation's refined runs too (they need nothing but the config), and one job runs
# every confirmation once the analysis has named the optima. A changed run model reruns its batch (the models
# are the batch's params). The batch rules name their outputs without wildcards, so Snakemake prefers them to
# the one-run rules for those files. With any other solver nothing here is defined: one job per run.
# PERIODIC_BATCHES, periodic_batches, batch_models and refined_run_model are in common.smk.
_PERIODIC = bool(RUNS) and all(MODELS[r]["solver"]["method"] == "periodic" for r in RUNS)
# (rule name, its runs as (run id, results directory, model function), log directory, extra inputs)
_PERIODIC_SETS = []
if _PERIODIC:
    _PERIODIC_SETS = [
        (
            "simulate_periodic",
            [(r, "results/runs", run_model) for r in RUNS]
            + [
                (f"{r}_{kind}", "results/discretisation/runs", lambda w, r=r, kind=kind: refined_run_model(r, kind))
                for r in DISC["runs"]
                for kind in discretisation_study.KINDS
            ],
            "logs/simulate",
            [],
        ),
        (
            "simulate_speed_periodic",
            [(r, "results/speed/runs", speed_run_model) for r in SPEED_RUNS],
            "logs/speed",
            ["results/speed/points.json"] if SPEED_STUDY_POINTS else [],
        ),
        (
            "simulate_full_periodic",
            [(r, "results/full/runs", full_run_model) for r, src in FULL_SOURCES.items() if not src],
            "logs/full",
            [],
        ),
    ]

for _name, _runs, _logs, _extra in _PERIODIC_SETS:
    for _i, _batch in enumerate(periodic_batches(_runs)):

        rule:
            name:
                f"{_name}_{_i + 1}"
            input:
                code=SOLVER_CODE,
                extra=_extra,
            output:
                nc=[f"{d}/{r}.nc" for r, d, _ in _batch],
                model=[f"{d}/{r}.yaml" for r, d, _ in _batch],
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
                runs=[r for r, _, _ in _batch],
                models=batch_models(_batch),
            script:
                "../scripts/simulate_batch.py"


if _PERIODIC and CONFIRM:

    rule confirm_periodic:
        """Every confirmation run of the study (rules confirm and confirm_box) in one job: the best combination
        of levels of each criterion, and the combined criterion's best point inside the box."""
        input:
            optimum="results/analysis/optimum_predicted.csv",
            box_optimum="results/analysis/box_optimum_predicted.csv",
            code=SOLVER_CODE,
        output:
            nc=[*CONFIRMATIONS, *BOX_CONFIRMATIONS],
            model=[str(Path(p).with_suffix(".yaml")) for p in [*CONFIRMATIONS, *BOX_CONFIRMATIONS]],
        log:
            "logs/confirm/periodic.log",
        benchmark:
            "logs/benchmarks/confirm/periodic.tsv"
        # before figures and study_dataset, which become ready with it: the optimum tables and the findings wait
        # for it, nothing waits for those two
        priority: 1
        conda:
            RAILTRACK_ENV
        resources:
            mem_mb=1000,
            runtime=10,
        params:
            # (criterion, the optimum table naming its levels) per run, in the order of the outputs
            runs=[(c, "optimum") for c in CRITERIA] + [(confirmation_study.COMBINED, "box_optimum")],
            factors=lambda w: plain(config["factors"]),
            base_model=lambda w: plain(config["base_model"]),
        script:
            "../scripts/confirm_batch.py"
