rule design:
    output:
        design="results/design/design.csv",
        aliases="results/design/aliases.csv",
    params:
        design=lambda w: study._plain(config["design"]),
        factors=lambda w: study._plain(config["factors"]),
    input:
        code=ANALYSIS_CODE,
    log:
        "logs/design.log",
    script:
        "../scripts/design.py"
