# Opt-in sub-studies: the study again with a configfile of config/ merged on top of this study's config,
# as Snakemake modules of this same workflow. Every run of a sub-study is a job of this DAG (a dry run shows
# them; on SLURM each is its own job); the report shows their figures and tables.
#   snakemake -c2 paper     the paper's method (config/paper.yaml)   -> results/paper/, logs/paper/
#   snakemake -c2 bogie     one M62 bogie (config/bogie.yaml)        -> results/bogie/, logs/bogie/
#   snakemake -c2 periodic  the periodic steady state (config/periodic.yaml) -> results/periodic/, logs/periodic/
#   snakemake -c2 paper_hybrid   the paper's method with the seed's hybrid (config/paper.yaml, then
#                                config/paper_hybrid.yaml) -> results/paper_hybrid/, logs/paper_hybrid/
# Once a sub-study has run, the next `snakemake -c2` puts its responses beside the default's on the
# findings page (substudy_responses in common.smk). Inside a sub-study, MAIN_STUDY is False: sub-studies
# do not nest.

if MAIN_STUDY:

    module paper:
        snakefile:
            str(Path(workflow.basedir) / "Snakefile")
        config:
            substudy_config("paper")
        replace_prefix:
            {"results/": "results/paper/", "logs/": "logs/paper/"}

    use rule * from paper as paper_*

    module bogie:
        snakefile:
            str(Path(workflow.basedir) / "Snakefile")
        config:
            substudy_config("bogie")
        replace_prefix:
            {"results/": "results/bogie/", "logs/": "logs/bogie/"}

    use rule * from bogie as bogie_*

    module paper_hybrid:
        snakefile:
            str(Path(workflow.basedir) / "Snakefile")
        config:
            substudy_config("paper_hybrid")
        replace_prefix:
            {"results/": "results/paper_hybrid/", "logs/": "logs/paper_hybrid/"}

    use rule * from paper_hybrid as paper_hybrid_*

    module periodic:
        snakefile:
            str(Path(workflow.basedir) / "Snakefile")
        config:
            substudy_config("periodic")
        replace_prefix:
            {"results/": "results/periodic/", "logs/": "logs/periodic/"}

    use rule * from periodic as periodic_*

    rule paper:
        """Target: the paper's method (config/paper.yaml) as a study of its own under results/paper/."""
        input:
            rules.paper_all.input,

    rule bogie:
        """Target: the design under one M62 bogie (config/bogie.yaml: three wheels on the frame with its
        primary suspension) as a study of its own under results/bogie/."""
        input:
            rules.bogie_all.input,

    rule periodic:
        """Target: the design with the periodic steady state (config/periodic.yaml) under results/periodic/;
        `snakemake -c2 solver_comparison` sets its conclusions beside the default's."""
        input:
            rules.periodic_all.input,

    rule paper_hybrid:
        """Target: the paper's method with the seed's hybrid (config/paper.yaml + config/paper_hybrid.yaml:
        the residual terms in the stresses only, Hertz contact) under results/paper_hybrid/; the next
        `snakemake -c2` compares it with the paper's method on the findings page."""
        input:
            rules.paper_hybrid_all.input,

    rule paper_hybrid_figure:
        """x_a/x_stat and F/F0 of the centre run, the paper's method against the seed's hybrid (the seed's
        section 6); on the findings page once both sub-studies have run."""
        input:
            paper=f"results/paper/runs/{CENTRE_RUN}.nc",
            hybrid=f"results/paper_hybrid/runs/{CENTRE_RUN}.nc",
            code=package_files("plotting/hybrid.py", "plotting/style.py"),
        output:
            report(
                "results/figures/paper_hybrid_wheel.png", category="Sub-studies", caption="../report/paper_hybrid.rst"
            ),
        log:
            "logs/paper_hybrid_figure.log",
        conda:
            RAILTRACK_ENV
        script:
            "../scripts/hybrid_figure.py"
