rule analyse:
    input:
        responses="results/responses.csv",
        code=ANALYSIS_CODE,
    output:
        effects=report("results/effects.csv", category="Analysis", caption="../report/effects.rst"),
        curvature="results/curvature.csv",
        empirical="results/empirical.csv",
        functions="results/empirical.json",
        predicted="results/predicted_vs_simulated.csv",
        optimum="results/analysis/optimum_predicted.csv",
    params:
        design=lambda w: study._plain(config["design"]),
        factors=lambda w: study._plain(config["factors"]),
        analysis=lambda w: study._plain(config["analysis"]),
    log:
        "logs/analyse.log",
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
    script:
        "../scripts/optimum.py"
