# Opt-in target `speed_sweep`: selected design points over a list of speeds (issue 6).
#   snakemake -c2 speed_sweep      -> results/speed/sweep.csv, results/speed/sweep.png
# Each run is one solver job (rule simulate, its model through params). The centre point is known
# from the config; `best` and `worst` come from the study's results through the checkpoint
# speed_point, so asking for them runs the study first.

# package files of the opt-in targets (Snakemake does not see edits to the imported package)
BEYOND_CODE = [str(_PKG / f) for f in ("speed.py", "plots_beyond.py")]
SPEED_RUNS = study.speed_runs(config)  # run id "{point}_{kmh}" -> {point, speed_kmh}
_SPEED_STUDY_POINTS = [p for p in config["speed_sweep"]["points"] if p != "centre"]
_SPEED_STUDY_INPUT = {"best": "results/optimum.csv", "worst": "results/responses.csv"}


checkpoint speed_points:
    """Coded levels of the best and/or worst point of the study."""
    input:
        **{p: _SPEED_STUDY_INPUT[p] for p in _SPEED_STUDY_POINTS},
    output:
        "results/speed/points.json",
    params:
        design=lambda w: study._plain(config["design"]),
        factors=lambda w: study._plain(config["factors"]),
    log:
        "logs/speed/points.log",
    script:
        "../scripts/speed_point.py"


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


use rule simulate as simulate_speed with:
    output:
        nc="results/speed/runs/{run}.nc",
        model="results/speed/runs/{run}.yaml",
    params:
        model=speed_run_model,
    log:
        "logs/speed/{run}.log",


rule speed_sweep_table:
    input:
        unpack(speed_run_files),
        code=SOLVER_CODE + BEYOND_CODE,
    output:
        table=report("results/speed/sweep.csv", category="Beyond the paper", caption="../report/speed_sweep.rst"),
        figure=report("results/speed/sweep.png", category="Beyond the paper", caption="../report/speed_sweep.rst"),
        resonance="results/speed/resonance.csv",
    params:
        runs=lambda w: study._plain(SPEED_RUNS),
    log:
        "logs/speed/sweep.log",
    script:
        "../scripts/speed_sweep.py"


rule speed_sweep:
    """Target: the speed sweep table and figure."""
    input:
        "results/speed/sweep.csv",
        "results/speed/sweep.png",
