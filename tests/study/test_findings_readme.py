"""The README's findings block is the generated findings page, copied by a command, never typed by hand."""

from pathlib import Path

import pytest

from railtrack.study.findings import README_BEGIN, README_END, main, readme_with_findings

PAGE = "# What the default study finds\n\n## Centre run\n\n| response | maximum |\n|---|---|\n| σA | 2.8 |\n"


def test_block_is_replaced_and_headings_demoted():
    readme = f"# railtrack\n\n## Findings\n\n{README_BEGIN}\nold numbers\n{README_END}\n\n## Next\n"
    out = readme_with_findings(readme, PAGE)
    assert "old numbers" not in out and "| σA | 2.8 |" in out
    assert "\n## What the default study finds\n" in out and "\n### Centre run\n" in out
    assert out.startswith("# railtrack\n\n## Findings\n") and out.endswith(f"{README_END}\n\n## Next\n")
    assert readme_with_findings(out, PAGE) == out  # idempotent


@pytest.mark.parametrize(
    "readme", ["no markers", f"{README_END}\n{README_BEGIN}", f"{README_BEGIN}{README_BEGIN}{README_END}"]
)
def test_malformed_blocks_are_refused(readme):
    with pytest.raises(ValueError, match="once each"):
        readme_with_findings(readme, PAGE)


def test_command_writes_the_readme(tmp_path):
    readme, page = tmp_path / "README.md", tmp_path / "findings.md"
    readme.write_text(f"x\n{README_BEGIN}\n{README_END}\n")
    page.write_text(PAGE)
    assert main([str(readme), str(page)]) == 0
    assert "| σA | 2.8 |" in readme.read_text()


def test_the_project_readme_has_one_generated_block():
    text = (Path(__file__).parents[2] / "README.md").read_text()
    assert text.count(README_BEGIN) == 1 and text.count(README_END) == 1
