# Opt-in target `followup`: three-level follow-up on the most important factors, full quadratic
# model per response, its optimum in the box [-1, 1]^k with a confirmation run.
#   snakemake -c2 followup         -> results/followup/{design,quadratic,optimum}.csv, quadratic.json, quadratic.png
# The design depends on the study's results (followup.factors: auto, followup.others: best), so it is
# a checkpoint; each follow-up run is one solver job with its model through params (input functions in
# common.smk).

_FU = config["followup"]
if _FU["factors"] != "auto":
    followup_study.followup_factors(config)  # letters checked when the workflow is read
_FU_INPUT = {}
if _FU["factors"] == "auto":
    _FU_INPUT["effects"] = "results/effects.csv"
if _FU["others"] == "best":
    _FU_INPUT["optimum"] = "results/optimum.csv"


checkpoint followup_design:
    input:
        **_FU_INPUT,
    output:
        design="results/followup/design.csv",
    log:
        "logs/followup/design.log",
    conda:
        RAILTRACK_ENV
    params:
        factors=lambda w: plain(config["factors"]),
        followup=lambda w: plain(config["followup"]),
    script:
        "../scripts/followup_design.py"


use rule simulate as simulate_followup with:
    output:
        nc="results/followup/runs/{run}.nc",
        model="results/followup/runs/{run}.yaml",
    log:
        "logs/followup/{run}.log",
    benchmark:
        "logs/benchmarks/followup/{run}.tsv"
    params:
        model=followup_model,


rule followup_fit:
    input:
        design="results/followup/design.csv",
        runs=followup_run_files,
        code=ANALYSIS_CODE + FOLLOWUP_CODE,
    output:
        coefficients=report(
            "results/followup/quadratic.csv", category="Beyond the paper", caption="../report/followup.rst"
        ),
        functions="results/followup/quadratic.json",
        predicted="results/followup/predicted_vs_simulated.csv",
        responses="results/followup/responses.csv",
        optimum="results/followup/optimum_predicted.csv",
        figure=report("results/followup/quadratic.png", category="Beyond the paper", caption="../report/followup.rst"),
    log:
        "logs/followup/fit.log",
    conda:
        RAILTRACK_ENV
    params:
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
        followup=lambda w: plain(config["followup"]),
    script:
        "../scripts/followup_fit.py"


use rule confirm as followup_confirm with:
    input:
        optimum="results/followup/optimum_predicted.csv",
        code=SOLVER_CODE,
    output:
        nc="results/followup/confirmation/optimum.nc",
        model="results/followup/confirmation/optimum.yaml",
    log:
        "logs/followup/confirm.log",
    benchmark:
        "logs/benchmarks/followup/confirm.tsv"


use rule optimum as followup_optimum with:
    input:
        optimum="results/followup/optimum_predicted.csv",
        confirmation="results/followup/confirmation/optimum.nc",
    output:
        "results/followup/optimum.csv",
    log:
        "logs/followup/optimum.log",


rule followup:
    """Target: the follow-up design, quadratic models and their confirmed optimum."""
    input:
        "results/followup/design.csv",
        "results/followup/quadratic.csv",
        "results/followup/quadratic.json",
        "results/followup/quadratic.png",
        "results/followup/optimum.csv",
