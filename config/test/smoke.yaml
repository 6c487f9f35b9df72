# CI smoke study: the eight factors in a 16-run 2^(8-4) resolution IV design + centre run, on a short,
# coarsely meshed track. Runs the whole workflow in minutes (27 jobs at -c2; docs/workflow.md); not for conclusions.
design:
  generators: ["E=BCD", "F=ACD", "G=ABC", "H=ABD"]
  center_points: 1
  resolution: 4
base_model:
  track:
    n_bays: 12
    rail: {theory: timoshenko, elements_per_bay: 2}
    sleeper: {model: beam, elements_per_segment: 1}
  wheel: {entry_bay: 2.0, exit_bay: 9.0}
  solver: {method: modal, n_modes: 40, residual: true, integrator: exponential, time_step: 1.0e-4, start: rest}   # short track: no room for the load ramp
  # The 4-sleeper zone of a 12-bay track started at rest is not steady to the default 0.1 %: its transient
  # and end effects are 0.4-12 % of the maxima (the 17 runs, measured 2026-12-20). The smoke tolerance
  # flags a run only beyond that; the default study keeps 0.1 %.
  evaluation: {first_sleeper: 5, last_sleeper: 8, output_time_step: 5.0e-4, steady_tolerance: 0.15}
discretisation: {runs: [r06]}   # the discretisation uncertainty from one refined pair (the 16-run design)
