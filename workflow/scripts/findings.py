"""The findings page (results/findings.md) from the study's tables; the paper's method and the M62 bogie beside it if run."""

from railtrack.io.atomic import log_to
from railtrack.study import findings

log_to(snakemake.log[0])
print(
    findings.write_findings(
        snakemake.params.results,
        snakemake.output[0],
        snakemake.params.paper,
        snakemake.params.bogie,
        snakemake.params.paper_hybrid,
    )
)
