# Opt-in figures beyond the study:
#   snakemake -c2 load_cases   the example load cases of config/models/ (wheel flat, random profile):
#                              results/load_cases/{case}.nc and .png (contact force, lost contact shaded)
#   snakemake -c2 receptance   exact (dynamic stiffness) vs finite-element rail receptance of the
#                              centre-point track, 0-3 kHz: results/figures/receptance.png
LOAD_CASES = ["wheel_flat", "random_irregularity"]


rule load_case:
    input:
        model=str(Path(workflow.basedir) / "config" / "models" / "{case}.yaml"),
        code=SOLVER_CODE,
    output:
        nc="results/load_cases/{case}.nc",
        png=report("results/load_cases/{case}.png", category="Load cases", caption="../report/load_case.rst"),
    log:
        "logs/load_cases/{case}.log",
    wildcard_constraints:
        case="|".join(LOAD_CASES),
    conda:
        RAILTRACK_ENV
    script:
        "../scripts/load_case.py"


rule load_cases:
    input:
        expand("results/load_cases/{case}.png", case=LOAD_CASES),


rule receptance:
    input:
        code=package_files(
            "track", "dynamics/exact.py", "dynamics/modal.py", "plotting/style.py", "plotting/receptance.py"
        ),
    output:
        report("results/figures/receptance.png", category="Track", caption="../report/receptance.rst"),
    log:
        "logs/receptance.log",
    conda:
        RAILTRACK_ENV
    params:
        model=lambda w: study_models.model_at(config, {}),
    script:
        "../scripts/receptance.py"
