# The paper's study: eight track factors at two levels, 2^(8-3) resolution IV design plus one
# centre run, under one wheel of a 2M62 locomotive at 100 km/h. SI units; sources in
# docs/data-sources.md. This file states only what the study chooses; every key it leaves out (the analysis
# settings, the opt-in targets speed_sweep, alias_check, corner_search, solver_check, followup) takes its
# default, declared once in src/railtrack/study/config_keys.py and listed in docs/config-keys.md.

design:
  generators: ["F=ABC", "G=ABD", "H=BCDE"]   # Montgomery's 2^(8-3)_IV (minimum aberration 8-3.1)
  center_points: 1
  resolution: 4                                # refuse a design of lower resolution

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

discretisation:             # refined runs: each response's discretisation uncertainty (effects.csv: decision); the
                            # paper sub-studies run none (config/paper.yaml: the paper's method is fixed by the
                            # paper), the bogie keeps them (its own design study, the same model's discretisation)
  runs: [r06, r28]          # design runs where it is largest (soft centre, stiff end; docs/findings.md); [] = none
