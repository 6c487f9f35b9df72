# The default study on a 45-bay track with the evaluated zone moved to sleepers 18..28
# (bench_workflow.py --configfile benchmarks/config_45_bays.yaml): the cost of a longer run-in.
base_model:
  track:
    n_bays: 45
  wheel:
    entry_bay: 2.0
    exit_bay: 42.0
  evaluation:
    first_sleeper: 18
    last_sleeper: 28
