from railtrack.study import confirmation as confirmation_study
from railtrack.study import discretisation as discretisation_study

# the discretisation uncertainty: a few design runs again with a wider mode band and a finer mesh
DISC = config["discretisation"]
try:
    discretisation_study.check_runs(DISC["runs"], DESIGN.factorial_runs)
except ModelError as _error:
    sys.exit(f"railtrack: config error: {_error}")
DISC_FILES = expand("results/discretisation/runs/{run}_{kind}.nc", run=DISC["runs"], kind=discretisation_study.KINDS)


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
    log:
        "logs/analyse.log",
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
        model=lambda w: discretisation_study.refined_model(
            MODELS[w.run], w.kind, DISC["mode_factor"], DISC["mesh_factor"]
        ),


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
    params:
        responses=lambda w: plain(config["analysis"]["responses"]),
    script:
        "../scripts/discretisation.py"


# the criteria of the optimum table: each stress of analysis.responses, then the combined criterion
CRITERIA = confirmation_study.criteria(config["analysis"]["responses"])
CONFIRM = config["analysis"]["confirm"]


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
    wildcard_constraints:
        criterion="|".join(CRITERIA),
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
        confirmation=expand("results/confirmation/{criterion}.nc", criterion=CRITERIA) if CONFIRM else [],
        effects="results/effects.csv",
        responses="results/responses.csv",
        design="results/design/design.csv",
        code=package_files("study/confirmation.py"),
    output:
        report("results/optimum.csv", category="Analysis", caption="../report/optimum.rst"),
    log:
        "logs/optimum.log",
    script:
        "../scripts/optimum.py"


PAPER_RESPONSES = "results/paper/results/responses.csv"
BEYOND_TABLES = ["results/corners/corner_search.csv", "results/followup/optimum.csv"]
BOGIE_RESPONSES = "results/bogie/results/responses.csv"
PAPER_HYBRID_RESPONSES = "results/paper_hybrid/results/responses.csv"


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
        code=package_files("study/findings.py"),
        # once `snakemake -c2 paper` has run, its responses join the page (and a newer paper run refreshes it)
        paper=lambda w: [PAPER_RESPONSES] if Path(PAPER_RESPONSES).exists() else [],
        bogie=lambda w: [BOGIE_RESPONSES] if Path(BOGIE_RESPONSES).exists() else [],
        paper_hybrid=lambda w: [PAPER_HYBRID_RESPONSES] if Path(PAPER_HYBRID_RESPONSES).exists() else [],
        # the corner search and the follow-up's box optimum join the page once run (opt-in targets)
        beyond=lambda w: [p for p in BEYOND_TABLES if Path(p).exists()],
    output:
        report("results/findings.md", category="Analysis", caption="../report/findings.rst"),
    log:
        "logs/findings.log",
    params:
        results="results",
        paper="results/paper/results",
        bogie="results/bogie/results",
        paper_hybrid="results/paper_hybrid/results",
    script:
        "../scripts/findings.py"


rule paper:
    """Opt-in: the paper's method (config/paper.yaml) as a study of its own under results/paper/,
    then the findings page with both."""
    input:
        code=SOLVER_CODE,
    output:
        "results/paper/results/responses.csv",
        "results/paper/results/findings.md",
    log:
        "logs/paper.log",
    threads: 2  # scaled down to --cores by Snakemake; the nested study gets -c{threads}
    params:
        snakemake=f"{sys.executable} -m snakemake",
    shell:
        "{params.snakemake} --snakefile {workflow.main_snakefile} --configfile {workflow.basedir}/config/paper.yaml "
        "--directory results/paper -c{threads} > {log} 2>&1"


rule paper_hybrid:
    """Opt-in: the paper's method with the seed's hybrid (config/paper.yaml + config/paper_hybrid.yaml: the
    residual terms in the stresses only, Hertz contact) under results/paper_hybrid/; the findings page compares
    it with the paper's method."""
    input:
        code=SOLVER_CODE,
    output:
        "results/paper_hybrid/results/responses.csv",
        "results/paper_hybrid/results/findings.md",
    log:
        "logs/paper_hybrid.log",
    threads: 2
    params:
        snakemake=f"{sys.executable} -m snakemake",
    shell:
        "{params.snakemake} --snakefile {workflow.main_snakefile} --configfile {workflow.basedir}/config/paper.yaml "
        "{workflow.basedir}/config/paper_hybrid.yaml --directory results/paper_hybrid -c{threads} > {log} 2>&1"


rule bogie:
    """Opt-in: the design under one M62 bogie (config/bogie.yaml: three wheels on the frame with its
    primary suspension) as a study of its own under results/bogie/, then the findings page with both."""
    input:
        code=SOLVER_CODE,
    output:
        "results/bogie/results/responses.csv",
        "results/bogie/results/findings.md",
    log:
        "logs/bogie.log",
    threads: 2  # scaled down to --cores by Snakemake; the nested study gets -c{threads}
    params:
        snakemake=f"{sys.executable} -m snakemake",
    shell:
        "{params.snakemake} --snakefile {workflow.main_snakefile} --configfile {workflow.basedir}/config/bogie.yaml "
        "--directory results/bogie -c{threads} > {log} 2>&1"
