"""The response registry agrees with what the solver writes and the workflow accepts."""

from pathlib import Path

import pytest
import yaml

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES, STRESSES, response

SCHEMA = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


def test_stresses_are_the_papers_three_in_order():
    assert STRESSES == ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail")
    assert [RESPONSES[s].symbol for s in STRESSES] == ["σA", "σB", "σC"]
    assert MAIN_RESPONSES[-1] == "contact_force"


@pytest.mark.verifies(
    section="model",
    claim="the response registry: the paper's three stresses in order, display scales match display units",
    reference="identity",
    tolerance="exact",
)
def test_display_scales_match_the_display_units():
    factor = {("Pa", "MPa"): 1e-6, ("N", "kN"): 1e-3, ("m", "mm"): 1e3}
    for r in RESPONSES.values():
        assert r.scale == factor[(r.unit, r.display_unit)], r.name


def test_unknown_response_names_the_known_ones():
    with pytest.raises(KeyError, match="sigma_rail_seat"):
        response("sigma_D")


@pytest.mark.verifies(
    section="model",
    claim="the workflow accepts exactly the registered responses",
    reference="identity",
    tolerance="exact",
)
def test_workflow_schema_accepts_exactly_the_registered_responses():
    schema = yaml.safe_load(SCHEMA.read_text())
    items = schema["properties"]["analysis"]["properties"]["responses"]["items"]
    assert set(items["enum"]) == set(RESPONSES)
