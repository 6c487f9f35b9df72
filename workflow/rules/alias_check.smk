# Opt-in target `alias_check`: the full 2^k factorial against the design's estimates.
#   snakemake -c2 alias_check      -> results/alias_check/alias_check.csv, .png
# The design's factorial runs are points of the full factorial: with alias_check.reuse_study_runs
# their results/runs files stand in for those full-factorial runs (identical models, no rerun).

# The full design, its runs' files and models (FULL_DESIGN, FULL_FILES, full_run_model) are in common.smk.


use rule simulate as simulate_full with:
    output:
        nc="results/full/runs/{run}.nc",
        model="results/full/runs/{run}.yaml",
    log:
        "logs/full/{run}.log",
    benchmark:
        "logs/benchmarks/full/{run}.tsv"
    params:
        model=full_run_model,


rule full_responses:
    input:
        list(FULL_FILES.values()),
    output:
        "results/full/responses.csv",
    log:
        "logs/full/responses.log",
    conda:
        RAILTRACK_ENV
    params:
        runs=list(FULL_FILES),
    script:
        "../scripts/full_responses.py"


rule alias_check_tables:
    input:
        responses="results/full/responses.csv",
        code=ANALYSIS_CODE + ALIAS_CHECK_CODE,
    output:
        table=report(
            "results/alias_check/alias_check.csv", category="Beyond the paper", caption="../report/alias_check.rst"
        ),
        effects="results/alias_check/full_effects.csv",
        members="results/alias_check/alias_members.csv",
        figure=report(
            "results/alias_check/alias_check.png", category="Beyond the paper", caption="../report/alias_check.rst"
        ),
    log:
        "logs/alias_check.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
    script:
        "../scripts/alias_check.py"


rule alias_check:
    """Target: the alias-check table and figure."""
    input:
        "results/alias_check/alias_check.csv",
        "results/alias_check/alias_check.png",
