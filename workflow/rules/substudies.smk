# Opt-in sub-studies: the study again with a configfile of config/ merged on top of this study's config,
# as Snakemake modules of this same workflow. Every run of a sub-study is a job of this DAG (a dry run shows
# them; on SLURM each is its own job); the report shows their figures and tables.
#   snakemake -c2 paper     the paper's method (config/paper.yaml)   -> results/paper/, logs/paper/
#   snakemake -c2 bogie     one M62 bogie (config/bogie.yaml)        -> results/bogie/, logs/bogie/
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

    rule paper:
        """Target: the paper's method (config/paper.yaml) as a study of its own under results/paper/."""
        input:
            rules.paper_all.input,

    rule bogie:
        """Target: the design under one M62 bogie (config/bogie.yaml: three wheels on the frame with its
        primary suspension) as a study of its own under results/bogie/."""
        input:
            rules.bogie_all.input,
