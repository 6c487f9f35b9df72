# Opt-in target `speed_sweep`: selected design points over a list of speeds.
#   snakemake -c2 speed_sweep      -> results/speed/sweep.csv, results/speed/sweep.png
# Each run is one solver job (rule simulate, its model through params). The centre point is known
# from the config; `best` and `worst` come from the study's results through the checkpoint
# speed_point, so asking for them runs the study first.

# The runs (SPEED_RUNS, SPEED_STUDY_POINTS) and the input functions are in common.smk.
_SPEED_STUDY_INPUT = {"best": "results/optimum.csv", "worst": "results/responses.csv"}


checkpoint speed_points:
    """Coded levels of the best and/or worst point of the study."""
    input:
        **{p: _SPEED_STUDY_INPUT[p] for p in SPEED_STUDY_POINTS},
    output:
        "results/speed/points.json",
    log:
        "logs/speed/points.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
    script:
        "../scripts/speed_point.py"


use rule simulate as simulate_speed with:
    output:
        nc="results/speed/runs/{run}.nc",
        model="results/speed/runs/{run}.yaml",
    log:
        "logs/speed/{run}.log",
    benchmark:
        "logs/benchmarks/speed/{run}.tsv"
    params:
        model=speed_run_model,


rule speed_sweep_table:
    input:
        unpack(speed_run_files),
        code=SOLVER_CODE + SPEED_SWEEP_CODE,
    output:
        table=report("results/speed/sweep.csv", category="Beyond the paper", caption="../report/speed_sweep.rst"),
        figure=report("results/speed/sweep.png", category="Beyond the paper", caption="../report/speed_sweep.rst"),
        resonance="results/speed/resonance.csv",
    log:
        "logs/speed/sweep.log",
    conda:
        RAILTRACK_ENV
    params:
        runs=lambda w: plain(SPEED_RUNS),
    script:
        "../scripts/speed_sweep.py"


rule speed_sweep:
    """Target: the speed sweep table and figure."""
    input:
        "results/speed/sweep.csv",
        "results/speed/sweep.png",
