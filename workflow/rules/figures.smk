rule figures:
    """The design's figures: main effects, half-normal plot, the largest interaction, predicted against simulated."""
    input:
        responses="results/responses.csv",
        effects="results/effects.csv",
        predicted="results/predicted_vs_simulated.csv",
        code=PLOT_CODE,
    output:
        [report(f, category="Figures", caption=f"../report/{Path(f).stem}.rst") for f in EFFECT_FIGURES],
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


if CENTRE_RUN:

    rule history_figures:
        """The stresses and the wheel over the centre run's passage: they need that run only, so they are drawn
        while the other runs and the analysis go on."""
        input:
            centre=f"results/runs/{CENTRE_RUN}.nc",
            code=package_files("plotting/style.py", "plotting/histories.py"),
        output:
            [report(f, category="Figures", caption=f"../report/{Path(f).stem}.rst") for f in HISTORY_FIGURES],
        log:
            "logs/history_figures.log",
        conda:
            RAILTRACK_ENV
        script:
            "../scripts/history_figures.py"
