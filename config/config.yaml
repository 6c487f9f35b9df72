# The paper's study: eight track factors at two levels, 2^(8-3) resolution IV design plus one
# centre run, under one wheel of a 2M62 locomotive at 100 km/h. SI units; sources in
# docs/data-sources.md. Every key is described in workflow/schemas/config.schema.yaml.

design:
  generators: ["F=ABC", "G=ABD", "H=BCDE"]   # Montgomery's 2^(8-3)_IV (minimum aberration 8-3.1)
  center_points: 1
  resolution: 4                                # refuse a design of lower resolution
  fold_over: null    # null | full | letter(s): run the fold-over (design + mirror image, 64 runs) instead

factors:
  A: {name: A_sleeper, key: track.sleeper.mean_area, low: 0.035, high: 0.046,
      source: "Sh1 sleeper mean cross-section 0.0405 m^2 (270 kg, 2.7 m, 2450 kg/m^3) +-15 %"}
  B: {name: S, key: track.sleeper_spacing, low: 0.42, high: 0.58,
      source: "paper S = 0.420 m as low level; centre 0.50 m gives the paper's 12.5 m for 25 bays"}
  C: {name: A_rail, key: track.rail.section, low: R65, high: R75,
      source: "paper: the two Lithuanian rails R65 (GOST 8161-75) and R75 (GOST 16210-77)"}
  D: {name: k_pad, key: track.pad.stiffness, low: 1.0e+8, high: 3.0e+8,
      source: "ordinary to stiff pads (EPDM 85, TPE 140, EVA 300 kN/mm)"}
  E: {name: c_pad, key: track.pad.damping, low: 2.0e+4, high: 6.0e+4,
      source: "spans common model values 28-75 kN s/m"}
  F: {name: k_centre, key: track.ballast.stiffness_centre, low: 1.0e+7, high: 4.0e+7,
      source: "weak to nearly full centre support, N/m per m of sleeper"}
  G: {name: k_end, key: track.ballast.stiffness_end, low: 4.0e+7, high: 8.0e+7,
      source: "ballast bed modulus 0.15-0.3 N/mm^3 x sleeper width, N/m per m"}
  H: {name: c_ball, key: track.ballast.damping, low: 2.5e+4, high: 1.0e+5,
      source: "47-59 kN s/m per half sleeper spread over 1.35 m, bracketed; N s/m per m"}

base_model:                 # the model of every run before the factors are set, SI units. Every key left
                            # out takes its model default, which exists once, in the model specification
                            # (`railtrack describe`, docs/model-keys.md): one wheel of a 2M62 locomotive
                            # (wheel.*) at 100 km/h with Hertz contact, the 36-bay track (load ramp of 16
                            # bays from bay 2, zone sleepers 20-27), the Sh1 sleeper, the exponential
                            # modal integrator. Several wheels and a bogie: a vehicle section
                            # (config/bogie.yaml, docs/vehicle.md).
  solver: {n_modes: 116}    # the 36-bay track's modes up to about 590 Hz

analysis:
  responses: [sigma_rail_seat, sigma_sleeper_centre, sigma_rail, contact_force, wheel_displacement]
  significance: me          # Lenth margin of error (me) or simultaneous margin (sme)
  empirical_terms: significant
  confirm: true             # run each criterion's best combination through the solver
  box_optimum: true         # and the best point inside the box [-1, 1]^8 (one run more: results/box_optimum.csv)

discretisation:             # refined runs: each response's discretisation uncertainty (effects.csv: decision); the
                            # paper sub-studies run none (config/paper.yaml: the paper's method is fixed by the
                            # paper), the bogie keeps them (its own design study, the same model's discretisation)
  runs: [r06, r28]          # design runs where it is largest (soft centre, stiff end; docs/findings.md); [] = none
  mode_factor: 1.5          # wider mode band: solver.n_modes (or max_frequency) x this
  mesh_factor: 2            # finer mesh: rail elements per bay and sleeper elements per segment x this

# ---- opt-in targets beyond the paper (docs/workflow.md "Beyond the paper"); `snakemake -c2` alone ignores them
speed_sweep:                # snakemake -c2 speed_sweep -> results/speed/sweep.csv, sweep.png
  speeds_kmh: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160]
  points: [centre]          # centre | best | worst (best/worst run the study first)
  constant_step_length: true  # time step x (base_model.wheel.speed / speed): the study's distance per step
  max_time_step: 5.0e-4     # s, cap of the scaled step at low speed (converged: see docs/workflow.md)
alias_check:                # snakemake -c2 alias_check -> results/alias_check/alias_check.csv, .png (2^8 = 256 runs)
  reuse_study_runs: true    # the design's own runs stand in for the full-factorial points they share
corner_search:              # snakemake -c2 corner_search -> results/corners/corner_search.csv (best corner per criterion)
  max_rounds: 20            # rounds of parallel runs before the search stops with an error
solver_check:               # snakemake -c2 solver_check -> results/solver_check/ (every design run with the direct solver)
  time_step: 2.5e-5         # s, of the direct runs (converged to 0.1 % on the smallest sigma_sleeper_centre)
  tolerance: 0.005          # |modal - direct| / |direct| accepted for a run's maximum
followup:                   # snakemake -c2 followup -> results/followup/ (quadratic model, optimum)
  factors: auto             # auto (largest |main effect| / mean over the stresses) or letters, e.g. [B, C, F]
  n_factors: 3              # factors chosen by auto
  kind: ccd                 # ccd: face-centred central composite (2^k + 2k + 1 runs) | three_level: 3^k
  center_points: 1
  others: best              # best (results/optimum.csv) | centre: level of the factors not followed up
  grid: 21                  # grid points per factor of the optimum search in [-1, 1]^k
