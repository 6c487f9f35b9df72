# The paper's method as a study configfile, merged on top of config/config.yaml:
#   snakemake -c2 paper                                                  -> results/paper/results/
#   snakemake -c2 --configfile config/paper.yaml --directory results/paper   (the same by hand)
# 25 complex mode pairs; the seed's hybrid: the interaction integrated from the kept modes only (its
# section 6: x_a/x_stat oscillates below 1) and the residual terms in the stresses (section 7),
# solver.residual_interaction: false; the rigid wheel-rail contact in the acceleration form of eq. 6,
# which needs the Euler-Bernoulli rail (on the Timoshenko rail it misses the force jumps at the pads'
# slope kinks and is refused); the variable-step Adams integrator (LSODA), the paper's
# 25-bay geometry with the wheel starting loaded and at rest two bays from the clamped end and the
# evaluated zone at sleepers 8-18 (six bays of run-in: the start-up transient is in the maxima).
base_model:
  track:
    n_bays: 25
    rail: {theory: euler-bernoulli}
  wheel: {contact: rigid, entry_bay: 2.0, exit_bay: 22.0}
  solver: {method: modal, n_modes: 25, residual: true, residual_interaction: false, integrator: lsoda, start: rest,
           rtol: 1.0e-6, atol: 1.0e-12}
  evaluation: {first_sleeper: 8, last_sleeper: 18}
discretisation: {runs: []}   # the comparison of methods, not the default study's uncertainty (saves 4 LSODA runs)
