rule design:
    input:
        code=ANALYSIS_CODE,
    output:
        design="results/design/design.csv",
        aliases="results/design/aliases.csv",
    log:
        "logs/design.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
    script:
        "../scripts/design.py"
