wildcard_constraints:
    run="[A-Za-z0-9_]+",


rule simulate:
    """One wheel passage over one track model (its own parameters only, through params)."""
    input:
        code=SOLVER_CODE,
    output:
        nc="results/runs/{run}.nc",
        model="results/runs/{run}.yaml",
    log:
        "logs/simulate/{run}.log",
    benchmark:
        "logs/benchmarks/simulate/{run}.tsv"
    conda:
        RAILTRACK_ENV
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        model=run_model,
    script:
        "../scripts/simulate.py"
