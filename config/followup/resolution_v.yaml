# Resolution V follow-up of the study: the 64-run 2^(8-2) design G = ABCD, H = ABEF (defining
# relation I = ABCDG = ABEFH = CDEFGH, shortest word 5), in which every main effect and every
# two-factor interaction is clear of the others (aliased with 3fi and higher only). Same factors
# and base model as config/config.yaml.
#   snakemake -c2 --configfile config/followup/resolution_v.yaml
design:
  generators: ["G=ABCD", "H=ABEF"]
  center_points: 1
  resolution: 5
