"""A markdown file of the results as an HTML page of the report (railtrack.io.markdown.markdown_to_html)."""

from pathlib import Path

from railtrack.io.atomic import log_to, write_text
from railtrack.io.markdown import markdown_to_html

log_to(snakemake.log[0])
write_text(
    markdown_to_html(Path(snakemake.input[0]).read_text(encoding="utf-8"), title=snakemake.params.title),
    snakemake.output[0],
)
