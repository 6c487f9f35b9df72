# The seed's hybrid on top of config/paper.yaml: the interaction from the kept modes only (the seed's
# section 6: x_a/x_stat oscillates below 1), the residual terms in the stresses (section 7).
#   snakemake -c2 paper_hybrid   -> results/paper_hybrid/, logs/paper_hybrid/ (a sub-study, workflow/rules/substudies.smk)
# With the rigid contact the hybrid is the acceleration form of eq. 6, which grows without bound at
# corners of the design (7 of 33 runs of the paper's design on the Euler-Bernoulli rail, maxima up to
# 1e23 Pa) and is refused; the hybrid runs with the Hertz contact instead (stable there: r07 and r19
# give sigma_A 3.79 and 4.22 MPa, x_a/x_stat 0.43-0.51 and 0.63-0.67).
base_model:
  wheel: {contact: hertz}
  solver: {residual_interaction: false}
