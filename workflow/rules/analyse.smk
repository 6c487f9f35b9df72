rule analyse:
    """The runs' maxima in one table, then effects, curvature check, empirical functions and best levels
    (one job: it is on the chain after the last run)."""
    input:
        runs=expand("results/runs/{run}.nc", run=RUNS),
        code=ANALYSIS_CODE,
    output:
        responses="results/responses.csv",
        effects=report("results/effects.csv", category="Analysis", caption="../report/effects.rst"),
        curvature="results/curvature.csv",
        empirical="results/empirical.csv",
        functions="results/empirical.json",
        predicted="results/predicted_vs_simulated.csv",
        optimum="results/analysis/optimum_predicted.csv",
    log:
        "logs/analyse.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
    script:
        "../scripts/analyse.py"


rule confirm:
    """The best combination of levels (combined criterion) through the solver."""
    input:
        optimum="results/analysis/optimum_predicted.csv",
        code=SOLVER_CODE,
    output:
        nc="results/confirmation/optimum.nc",
        model="results/confirmation/optimum.yaml",
    log:
        "logs/confirm.log",
    conda:
        RAILTRACK_ENV
    params:
        factors=lambda w: plain(config["factors"]),
        base_model=lambda w: plain(config["base_model"]),
    script:
        "../scripts/confirm.py"


rule optimum:
    input:
        optimum="results/analysis/optimum_predicted.csv",
        confirmation="results/confirmation/optimum.nc" if config.get("analysis", {}).get("confirm", True) else [],
    output:
        report("results/optimum.csv", category="Analysis", caption="../report/optimum.rst"),
    log:
        "logs/optimum.log",
    conda:
        RAILTRACK_ENV
    script:
        "../scripts/optimum.py"


rule findings:
    """results/findings.md: centre maxima, largest effects, curvature, best levels, steadiness flags;
    with the paper's method beside the default when `snakemake -c2 paper` has run."""
    input:
        "results/design/design.csv",
        "results/responses.csv",
        "results/effects.csv",
        "results/curvature.csv",
        "results/optimum.csv",
        code=package_files("study/findings.py"),
        # once `snakemake -c2 paper` has run, its responses join the page (and a newer paper run refreshes it)
        paper=lambda w: substudy_responses("paper"),
        bogie=lambda w: substudy_responses("bogie"),
    output:
        report("results/findings.md", category="Analysis", caption="../report/findings.rst"),
    log:
        "logs/findings.log",
    conda:
        RAILTRACK_ENV
    params:
        results=lambda w, output: str(Path(output[0]).parent),  # results/, or results/paper/ in a sub-study
        paper=substudy_results("paper"),
        bogie=substudy_results("bogie"),
    script:
        "../scripts/findings.py"
