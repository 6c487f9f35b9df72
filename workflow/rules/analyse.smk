rule analyse:
    """The runs' maxima in one table, then effects, curvature check, empirical functions and best levels
    (one job: it is on the chain after the last run)."""
    input:
        runs=expand("results/runs/{run}.nc", run=RUNS),
        uncertainty="results/discretisation/uncertainty.csv" if DISC["runs"] else [],
        code=ANALYSIS_CODE + package_files("study/discretisation.py"),
    output:
        responses="results/responses.csv",
        effects=report("results/effects.csv", category="Analysis", caption="../report/effects.rst"),
        curvature="results/curvature.csv",
        empirical="results/empirical.csv",
        functions="results/empirical.json",
        predicted="results/predicted_vs_simulated.csv",
        optimum="results/analysis/optimum_predicted.csv",
        box_optimum="results/analysis/box_optimum_predicted.csv",
    log:
        "logs/analyse.log",
    # the chain to the findings (analyse.smk, report.smk) before the leaves (figures, study_dataset, verification)
    priority: 1
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
    script:
        "../scripts/analyse.py"


use rule simulate as simulate_refined with:
    output:
        nc="results/discretisation/runs/{run}_{kind}.nc",
        model="results/discretisation/runs/{run}_{kind}.yaml",
    log:
        "logs/discretisation/{run}_{kind}.log",
    benchmark:
        "logs/benchmarks/discretisation/{run}_{kind}.tsv"
    wildcard_constraints:
        kind="|".join(discretisation_study.KINDS),
    params:
        model=lambda w: refined_run_model(w.run, w.kind),


rule discretisation:
    """The refined runs against the design's: each response's relative discretisation uncertainty."""
    input:
        base=expand("results/runs/{run}.nc", run=DISC["runs"]),
        refined=DISC_FILES,
        code=package_files("study/discretisation.py"),
    output:
        table="results/discretisation/refined_runs.csv",
        uncertainty=report(
            "results/discretisation/uncertainty.csv", category="Analysis", caption="../report/discretisation.rst"
        ),
    log:
        "logs/discretisation/uncertainty.log",
    priority: 1
    conda:
        RAILTRACK_ENV
    params:
        responses=lambda w: plain(config["analysis"]["responses"]),
    script:
        "../scripts/discretisation.py"


rule confirm:
    """The best combination of levels of one criterion through the solver (one job per criterion, in
    parallel)."""
    input:
        optimum="results/analysis/optimum_predicted.csv",
        code=SOLVER_CODE,
    output:
        nc="results/confirmation/{criterion}.nc",
        model="results/confirmation/{criterion}.yaml",
    log:
        "logs/confirm/{criterion}.log",
    benchmark:
        "logs/benchmarks/confirm/{criterion}.tsv"
    wildcard_constraints:
        criterion="|".join(CRITERIA),
    conda:
        RAILTRACK_ENV
    params:
        factors=lambda w: plain(config["factors"]),
        base_model=lambda w: plain(config["base_model"]),
    script:
        "../scripts/confirm.py"


rule optimum:
    """Each criterion's prediction beside its confirmation run: difference in % and in Lenth margins,
    verdict, whether the levels are a run of the fraction."""
    input:
        optimum="results/analysis/optimum_predicted.csv",
        confirmation=CONFIRMATIONS,
        effects="results/effects.csv",
        responses="results/responses.csv",
        design="results/design/design.csv",
        code=package_files("study/confirmation.py"),
    output:
        report("results/optimum.csv", category="Analysis", caption="../report/optimum.rst"),
    log:
        "logs/optimum.log",
    priority: 1
    conda:
        RAILTRACK_ENV
    script:
        "../scripts/optimum.py"


use rule confirm as confirm_box with:
    input:
        optimum="results/analysis/box_optimum_predicted.csv",
        code=SOLVER_CODE,
    output:
        nc="results/confirmation/box/{criterion}.nc",
        model="results/confirmation/box/{criterion}.yaml",
    log:
        "logs/confirm/box_{criterion}.log",
    benchmark:
        "logs/benchmarks/confirm/box_{criterion}.tsv"


rule box_optimum:
    """The best point inside the box [-1, 1]^k of the empirical functions beside a run at it: the combined
    criterion's own run (its point may be interior), each stress's best corner (a multilinear function's
    minimum over the box is at a vertex) from that corner's confirmation run."""
    input:
        optimum="results/analysis/box_optimum_predicted.csv",
        confirmation=BOX_CONFIRMATIONS,
        corners="results/optimum.csv",
        effects="results/effects.csv",
        responses="results/responses.csv",
        design="results/design/design.csv",
        curvature="results/curvature.csv",
        code=package_files("study/confirmation.py"),
    output:
        report("results/box_optimum.csv", category="Analysis", caption="../report/box_optimum.rst"),
    log:
        "logs/box_optimum.log",
    priority: 1
    conda:
        RAILTRACK_ENV
    script:
        "../scripts/optimum.py"


# the corner search and the follow-up's box optimum join the default's page once run (opt-in targets)
BEYOND_TABLES = [
    "results/corners/corner_search.csv",
    "results/followup/optimum.csv",
    "results/alias_check/alias_check.csv",  # the full 2^k (alias_check): its best corners and the aliases
    "results/solver_comparison.md",  # snakemake -c2 solver_comparison (the periodic sub-study)
]


rule findings:
    """results/findings.md: centre maxima, largest effects, curvature, best levels, steadiness flags;
    with the paper's method beside the default when `snakemake -c2 paper` has run."""
    input:
        "results/design/design.csv",
        "results/responses.csv",
        "results/effects.csv",
        "results/curvature.csv",
        "results/optimum.csv",
        "results/discretisation/uncertainty.csv" if DISC["runs"] else [],
        BOX_TABLES,
        code=package_files("study/findings.py"),
        # once `snakemake -c2 paper` has run, its responses join the page (and a newer paper run refreshes it)
        paper=lambda w: substudy_responses("paper"),
        bogie=lambda w: substudy_responses("bogie"),
        paper_hybrid=lambda w: substudy_responses("paper_hybrid"),
        # both, with a centre run: the figure of x_a/x_stat (substudies.smk: paper_hybrid_figure)
        hybrid_figure=lambda w: (
            ["results/figures/paper_hybrid_wheel.png"]
            if CENTRE_RUN and substudy_responses("paper") and substudy_responses("paper_hybrid")
            else []
        ),
        beyond=lambda w: [p for p in BEYOND_TABLES if MAIN_STUDY and Path(p).exists()],
    output:
        report("results/findings.md", category="Analysis", caption="../report/findings.rst"),
    log:
        "logs/findings.log",
    priority: 1
    conda:
        RAILTRACK_ENV
    params:
        results=lambda w, output: str(Path(output[0]).parent),  # results/, or results/paper/ in a sub-study
        paper=substudy_results("paper"),
        bogie=substudy_results("bogie"),
        paper_hybrid=substudy_results("paper_hybrid"),
    script:
        "../scripts/findings.py"
