# Pages of the report (`snakemake --report results/report.html`) beyond the figures and tables that the
# other rules mark with report(): the verification summary and the findings table.


rule verification:
    """Checks on the study's own results: resolution, fit of the empirical functions, confirmation run."""
    input:
        responses="results/responses.csv",
        aliases="results/design/aliases.csv",
        predicted="results/predicted_vs_simulated.csv",
        curvature="results/curvature.csv",
        optimum="results/optimum.csv",
        code=ANALYSIS_CODE + package_files("study/report.py"),
    output:
        report("results/verification.csv", category="Verification", caption="../report/verification.rst"),
    log:
        "logs/verification.log",
    conda:
        RAILTRACK_ENV
    params:
        resolution=config["design"].get("resolution"),
    script:
        "../scripts/verification.py"


rule findings_page:
    """The findings table (results/findings.md, rule findings) as a page of the report."""
    input:
        "results/findings.md",
        code=package_files("io/markdown.py"),
    output:
        report("results/report/findings.html", category="Findings", caption="../report/findings.rst"),
    log:
        "logs/findings_page.log",
    priority: 1
    conda:
        RAILTRACK_ENV
    params:
        title="railtrack findings",
    script:
        "../scripts/markdown_page.py"
