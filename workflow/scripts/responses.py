"""Maxima of every run in one table."""

from railtrack.study import design_study as study

study.log_to(snakemake.log[0])
study.write_csv(study.read_responses(snakemake.input), snakemake.output[0])
