# Default workflow profile: Snakemake 9 reads profiles/default/ next to the Snakefile on every run
# (skip it with --workflow-profile none). Command-line options override these per key.
cores: 2
# no printshellcmds: every rule runs a script, which Snakemake would print as "Shell command: None"
# resume after Ctrl-C, SIGKILL or a crash: rerun the jobs whose outputs were left incomplete
rerun-incomplete: true
# greedy job selection: the ILP scheduler costs time at every step and gains nothing for independent runs
scheduler: greedy
# consider at most 16 of the ready jobs per scheduling round (at random): Snakemake 9 re-runs its
# scheduler about once a second per finished job, and each round looks up every ready job's inputs,
# so with the 224 ready runs of the alias check its own process took 40 s of CPU from the solver jobs
# (24-29 s with this setting; the alias check 169 -> 149-159 s). It only picks among more ready jobs
# than the cores can take: the order of the runs changes, their results do not. As a workflow profile
# it also applies under --profile profiles/slurm: there it submits at most 16 jobs per round (rounds
# come at least once a second), so 200 queued jobs are all submitted within about 15 s.
scheduler-subsample: 16
