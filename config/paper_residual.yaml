# The paper's method without the seed's hybrid, merged on top of config/paper.yaml: the residual terms
# in the interaction too (solver.residual_interaction: true), everything else as config/paper.yaml.
#   snakemake -c2 paper_residual                                         -> results/paper_residual/results/
base_model:
  solver: {residual_interaction: true}
