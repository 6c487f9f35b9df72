# Opt-in target `solver_check`: every run of the design again with the direct Newmark solver; each run's
# maxima and the study's conclusions (effects, significance, best levels) against the modal runs'.
#   snakemake -c2 solver_check     -> results/solver_check/maxima.csv, conclusions.csv, best_levels.csv

# The direct solver's models (direct_run_model) are in common.smk.


use rule simulate as simulate_direct with:
    output:
        nc="results/solver_check/runs/{run}.nc",
        model="results/solver_check/runs/{run}.yaml",
    log:
        "logs/solver_check/{run}.log",
    benchmark:
        "logs/benchmarks/solver_check/{run}.tsv"
    params:
        model=direct_run_model,


rule solver_check_tables:
    input:
        modal=expand("results/runs/{run}.nc", run=RUNS),
        direct=expand("results/solver_check/runs/{run}.nc", run=RUNS),
        code=ANALYSIS_CODE + package_files("study/solver_check.py"),
    output:
        maxima="results/solver_check/maxima.csv",
        conclusions=report(
            "results/solver_check/conclusions.csv", category="Beyond the paper", caption="../report/solver_check.rst"
        ),
        best_levels="results/solver_check/best_levels.csv",
    log:
        "logs/solver_check.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
        tolerance=config["solver_check"]["tolerance"],
        centre_run=CENTRE_RUN,
    script:
        "../scripts/solver_check.py"


rule solver_check:
    """Target: the modal solver against the direct one on the design's runs."""
    input:
        "results/solver_check/maxima.csv",
        "results/solver_check/conclusions.csv",
        "results/solver_check/best_levels.csv",
