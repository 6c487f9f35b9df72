# The paper's method as a study configfile, merged on top of config/config.yaml:
#   snakemake -c2 paper      -> results/paper/ (a sub-study: this workflow as a module, workflow/rules/substudies.smk,
#                               with this file merged on top of the study's config)
# 25 complex mode pairs with the residual terms, the rigid wheel-rail contact (eqs 5-6, on the
# Timoshenko rail: displacement form), the variable-step Adams integrator (LSODA), the paper's
# 25-bay geometry with the wheel starting loaded and at rest two bays from the clamped end and the
# evaluated zone at sleepers 8-18 (six bays of run-in: the start-up transient is in the maxima).
base_model:
  track:
    n_bays: 25
  wheel: {contact: rigid, entry_bay: 2.0, exit_bay: 22.0}
  solver: {method: modal, n_modes: 25, residual: true, integrator: lsoda, start: rest, rtol: 1.0e-6, atol: 1.0e-12}
  evaluation: {first_sleeper: 8, last_sleeper: 18}
# The paper's method is fixed by the paper (25 pairs, its mesh): this sub-study runs no refined runs (the
# default study measures the model's discretisation uncertainty; a refined paper run is another method). Its
# best levels are printed on the findings page, so they keep their confirmation runs (analysis.confirm).
discretisation: {runs: []}
