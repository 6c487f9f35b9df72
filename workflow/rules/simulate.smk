wildcard_constraints:
    run="[A-Za-z0-9_]+",


rule simulate:
    """One wheel passage over one track model (its own parameters only, through params)."""
    output:
        nc="results/runs/{run}.nc",
        model="results/runs/{run}.yaml",
    params:
        model=run_model,
    input:
        code=SOLVER_CODE,
    log:
        "logs/simulate/{run}.log",
    benchmark:
        "logs/benchmarks/simulate/{run}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/simulate.py"


rule responses:
    input:
        expand("results/runs/{run}.nc", run=RUNS),
    output:
        "results/responses.csv",
    log:
        "logs/responses.log",
    script:
        "../scripts/responses.py"
