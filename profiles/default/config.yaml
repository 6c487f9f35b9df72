# Default workflow profile: Snakemake 9 reads profiles/default/ next to the Snakefile on every run
# (skip it with --workflow-profile none). Command-line options override these per key.
cores: 2
printshellcmds: true
# resume after Ctrl-C, SIGKILL or a crash: rerun the jobs whose outputs were left incomplete
rerun-incomplete: true
# greedy job selection: the ILP scheduler costs time at every step and gains nothing for independent runs
scheduler: greedy
