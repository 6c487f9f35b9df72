# Fold-over of the study's 2^(8-3)_IV design on factor F (k_centre): its 32 runs r01..r32 (the same
# models: nothing reruns) plus 32 runs with the sign of F reversed. The fold-over on one factor
# clears all 2fis with that factor: here AC=BF, AF=BC, CD=FG, CG=DF split (CD=FG holds the paper's
# foundation interaction k_centre x k_end) and AB=DG, AD=BG, AG=BD stay aliased. `fold_over: full`
# reverses every sign instead, which for a resolution IV design keeps all its length-4 words, so
# all seven 2fi chains stay aliased (it only separates mains from 3fis, which IV already does).
#   snakemake -c2 --configfile config/followup/fold_over.yaml
design:
  generators: ["F=ABC", "G=ABD", "H=BCDE"]
  center_points: 1
  resolution: 4
  fold_over: F
