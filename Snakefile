# railtrack: the paper's fractional-factorial track design study.
#   snakemake -c2                      the default study (config/config.yaml)
#   snakemake -c2 --configfile config/test/smoke.yaml   the CI smoke study
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")


# the default study; --configfile FILE is merged on top of it
configfile: str(Path(workflow.basedir) / "config" / "config.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/dataset.smk"
# opt-in targets beyond the paper (docs/workflow.md "Beyond the paper"): speed_sweep, alias_check, followup,
# solver_check, corner_search
include: "workflow/rules/speed_sweep.smk"
include: "workflow/rules/alias_check.smk"
# solver.method: periodic: the runs of the study, the sweep and the alias check in a few jobs each
include: "workflow/rules/periodic_batch.smk"
include: "workflow/rules/followup.smk"
include: "workflow/rules/solver_check.smk"
include: "workflow/rules/corners.smk"
# opt-in figures: load_cases (wheel flat, random profile), receptance (exact vs FE)
include: "workflow/rules/extras.smk"
# report pages: verification summary, findings
include: "workflow/rules/report.smk"
# opt-in sub-studies, this workflow as a module: paper, bogie (results/paper/, results/bogie/)
include: "workflow/rules/substudies.smk"
# opt-in: the periodic sub-study's conclusions against the default solver's (solver_comparison)
include: "workflow/rules/solver_comparison.smk"


rule all:
    """Target: the paper's study (docs/workflow.md "Targets"); its files are study_targets() in common.smk."""
    input:
        study_targets(),
