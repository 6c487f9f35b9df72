# The default study with the periodic steady state (docs/periodic.md): every run is the steady response
# of the infinite periodic version of the default track, no mode band, no mesh, no run-in.
#   snakemake -c2 --configfile config/periodic.yaml                 the study
#   snakemake -c2 --configfile config/periodic.yaml speed_sweep     10-400 km/h (wheel-on-track resonance, 2nd harmonic)
#   snakemake -c2 --configfile config/periodic.yaml alias_check     the full 2^8 factorial
# Merged on top of config/config.yaml: the design, the factors and the analysis are the default study's.
base_model:
  solver: {method: periodic}   # the modal keys (n_modes) and the track's ends and ramp do not enter

discretisation:
  # the periodic runs' discretisation is the band of their samples (solver.periodic_samples: sigma_B converges
  # slowly, docs/periodic.md) and the Bloch phases; their largest sigma_B changes are at r17 and r23, not where
  # the time domain's mode band and mesh matter most (r06, r28). 64 -> 256 samples and 32 -> 64 phases there.
  # (as the sub-study `snakemake -c2 periodic` of a study with another design: that study's own runs)
  runs: [r17, r23]
  mode_factor: 4

speed_sweep:
  # every 5 km/h from 10 to 400 km/h; the time-step rule of the time-domain sweep does not apply
  speeds_kmh: [10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100, 105, 110, 115, 120,
               125, 130, 135, 140, 145, 150, 155, 160, 165, 170, 175, 180, 185, 190, 195, 200, 205, 210, 215, 220,
               225, 230, 235, 240, 245, 250, 255, 260, 265, 270, 275, 280, 285, 290, 295, 300, 305, 310, 315, 320,
               325, 330, 335, 340, 345, 350, 355, 360, 365, 370, 375, 380, 385, 390, 395, 400]
  constant_step_length: false
