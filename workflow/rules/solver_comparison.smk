# Opt-in target `solver_comparison`: the periodic study's conclusions beside the default solver's.
#   snakemake -c2 solver_comparison  -> results/solver_comparison.md, results/solver_comparison.csv
# Runs the default study and the periodic sub-study (substudies.smk, results/periodic/) first; the section is
# railtrack.study.solver_comparison.solver_comparison (main effects: sign and decision of each, the largest
# difference; centre maxima, effects and best levels of both).

if MAIN_STUDY:

    rule solver_comparison:
        """Target: the periodic study's conclusions against the default solver's (Markdown section and CSV)."""
        input:
            default=["results/effects.csv", "results/responses.csv", "results/curvature.csv", "results/optimum.csv"],
            periodic=[
                "results/periodic/effects.csv",
                "results/periodic/responses.csv",
                "results/periodic/curvature.csv",
                "results/periodic/optimum.csv",
            ],
            code=package_files("study/solver_comparison.py", "study/findings.py"),
        output:
            markdown="results/solver_comparison.md",
            table="results/solver_comparison.csv",
        log:
            "logs/solver_comparison.log",
        conda:
            RAILTRACK_ENV
        script:
            "../scripts/solver_comparison.py"
