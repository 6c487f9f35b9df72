rule figures:
    input:
        centre=f"results/runs/{CENTRE_RUN}.nc" if CENTRE_RUN else [],
        responses="results/responses.csv",
        effects="results/effects.csv",
        predicted="results/predicted_vs_simulated.csv",
        code=PLOT_CODE,
    output:
        [report(f, category="Figures", caption=f"../report/{Path(f).stem}.rst") for f in FIGURES],
    log:
        "logs/figures.log",
    conda:
        RAILTRACK_ENV
    params:
        design=lambda w: plain(config["design"]),
        factors=lambda w: plain(config["factors"]),
        analysis=lambda w: plain(config["analysis"]),
    script:
        "../scripts/figures.py"
