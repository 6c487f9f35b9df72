# Pages of the report (`snakemake --report results/report.html`) beyond the figures and tables that the
# other rules mark with report(): the verification summary and, when a rule writes it, the findings table.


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
    params:
        resolution=config["design"].get("resolution"),
    script:
        "../scripts/verification.py"


# The findings table: any rule that writes results/findings.md (a markdown table generated from
# results/) gets it shown as a page of the report. This file is included after the other rule files,
# so that rule is known here.
FINDINGS_MD = "results/findings.md"
HAS_FINDINGS = any(FINDINGS_MD in map(str, r.output) for r in workflow.rules)
REPORT_PAGES = ["results/verification.csv"] + (["results/report/findings.html"] if HAS_FINDINGS else [])

if HAS_FINDINGS:

    rule findings_page:
        input:
            FINDINGS_MD,
            code=package_files("io/markdown.py"),
        output:
            report("results/report/findings.html", category="Findings", caption="../report/findings.rst"),
        log:
            "logs/findings_page.log",
        params:
            title="railtrack findings",
        script:
            "../scripts/markdown_page.py"
