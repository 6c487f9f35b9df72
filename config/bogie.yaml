# The design under one three-axle M62 bogie, as a study configfile merged on top of config/config.yaml:
#   snakemake -c2 bogie      -> results/bogie/ (a sub-study: this workflow as a module, workflow/rules/substudies.smk,
#                               with this file merged on top of the study's config)
# Three wheels 2.1 m apart (bogie wheelbase 4.2 m) on the frame with its primary suspension
# (M62 defaults and estimates: docs/vehicle.md), each with the base model's wheel mass and 99 kN. The track is
# longer than the single wheel's so that, at the smallest sleeper spacing (0.42 m: 4.2 m = 10 bays), the
# rear wheel starts on the track, the load ramp ends before the zone and every wheel crosses the zone.
base_model:
  vehicle:
    wheels: [{offset: 0.0}, {offset: 2.1}, {offset: 4.2}]
    bogie: {enabled: true}
  track:
    n_bays: 52              # leading wheel bays 10.5..45.5, load ramp to 26.5, zone 28-35, 6.5 bays beyond
  wheel: {entry_bay: 10.5, exit_bay: 45.5}
  solver: {n_modes: 168}    # the default's mode band (116 pairs on 36 bays) on 52 bays
  evaluation: {first_sleeper: 28, last_sleeper: 35}
