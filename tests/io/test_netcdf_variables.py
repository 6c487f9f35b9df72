"""docs/netcdf-variables.md is what the NetCDF writer writes, and the registry's responses are in it."""

from __future__ import annotations

from pathlib import Path

import pytest

from railtrack.io.variables import variables_markdown
from railtrack.model.responses import RESPONSES

PAGE = Path(__file__).resolve().parents[2] / "docs" / "netcdf-variables.md"


@pytest.fixture(scope="module")
def page():
    return variables_markdown()


def test_committed_page_is_up_to_date(page):
    assert PAGE.read_text(encoding="utf-8") == page, (
        "docs/netcdf-variables.md is stale: run `python -m railtrack.io.variables docs/netcdf-variables.md`"
    )


def _rows(page):
    rows = {}
    for line in page.splitlines():
        if line.startswith("| `"):
            cells = [c.strip() for c in line.strip("|").split(" | ")]
            rows[cells[0].strip("`")] = cells
    return rows


@pytest.mark.verifies(
    section="model",
    claim="docs/netcdf-variables.md lists what the writer writes, and every response history and maximum with its registry unit",
    reference="identity (files written and read back)",
    tolerance="exact",
)
def test_every_response_history_and_maximum_is_listed_with_its_registry_unit(page):
    rows = _rows(page)
    for r in RESPONSES.values():
        name, dims, unit, long_name, *_ = rows[r.variable]
        assert unit == r.unit and long_name.startswith(r.long_name)
        assert dims == ("time, " + r.dimension if r.dimension is not None else "time")
        assert rows[r.maximum][1:3] == ["(scalar)", r.unit]
    assert rows["sigma_rail_seat"][-1] == "beam sleepers" and rows["sigma_rail"][-1] == "every run"
    assert rows["vehicle_contact_force"][-1] == "vehicle runs"
