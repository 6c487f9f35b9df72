"""The findings in docs/findings.md are the generated findings page, copied by a command, never typed by hand;
the README carries no findings of its own."""

import re
import subprocess
from pathlib import Path

import pytest

from railtrack.study.findings import FINDINGS_BEGIN, FINDINGS_END, main, page_with_findings

PAGE = "# What the default study finds\n\n## Centre run\n\n| response | maximum |\n|---|---|\n| σA | 2.8 |\n"


def test_block_is_replaced_and_headings_demoted():
    readme = f"# railtrack\n\n## Findings\n\n{FINDINGS_BEGIN}\nold numbers\n{FINDINGS_END}\n\n## Next\n"
    out = page_with_findings(readme, PAGE)
    assert "old numbers" not in out and "| σA | 2.8 |" in out
    assert "\n## What the default study finds\n" in out and "\n### Centre run\n" in out
    assert out.startswith("# railtrack\n\n## Findings\n") and out.endswith(f"{FINDINGS_END}\n\n## Next\n")
    assert page_with_findings(out, PAGE) == out  # idempotent


@pytest.mark.parametrize(
    "readme", ["no markers", f"{FINDINGS_END}\n{FINDINGS_BEGIN}", f"{FINDINGS_BEGIN}{FINDINGS_BEGIN}{FINDINGS_END}"]
)
def test_malformed_blocks_are_refused(readme):
    with pytest.raises(ValueError, match="once each"):
        page_with_findings(readme, PAGE)


def test_command_writes_the_page(tmp_path):
    readme, page = tmp_path / "findings_copy.md", tmp_path / "findings.md"
    readme.write_text(f"# Findings\n{FINDINGS_BEGIN}\n{FINDINGS_END}\n")
    page.write_text(PAGE)
    assert main([str(readme), str(page)]) == 0
    out = readme.read_text()
    assert "| σA | 2.8 |" in out and "\n## What the default study finds\n" in out  # demoted one level
    assert main([str(readme), str(page), "--demote", "3"]) == 0
    assert "\n#### What the default study finds\n" in readme.read_text()


ROOT = Path(__file__).parents[2]


def test_the_committed_findings_page_has_one_generated_block_and_its_provenance():
    text = (ROOT / "docs" / "findings.md").read_text()
    assert text.count(FINDINGS_BEGIN) == 1 and text.count(FINDINGS_END) == 1
    head, block = text.split(FINDINGS_BEGIN)
    assert "python -m railtrack.study.findings docs/findings.md" in head and "snakemake -c2" in head
    generated = block.split(FINDINGS_END)[0]
    assert "| response |" in generated and "σA" in generated  # the block holds the generated tables
    commit = re.search(r"generated at commit ([0-9a-f]{7,40})\b", head)
    assert commit, "docs/findings.md must name the commit its results came from"
    if (ROOT / ".git").exists():
        known = subprocess.run(
            ["git", "-C", str(ROOT), "cat-file", "-e", commit.group(1) + "^{commit}"], capture_output=True
        )
        assert known.returncode == 0, f"commit {commit.group(1)} is not in the repository's history"


def test_the_readme_carries_no_findings_and_links_the_page():
    text = (ROOT / "README.md").read_text()
    assert FINDINGS_BEGIN not in text and FINDINGS_END not in text
    assert "(docs/findings.md)" in text
    assert not re.search(r"\d\s*(MPa|kN)\b", text), "numbers of results belong in a generated page"
