"""Report pages: the verification summary of a study and markdown tables as HTML."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from railtrack.io.markdown import markdown_to_html
from railtrack.study.report import verification_summary

STRESSES = ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"]


def study_tables(resolution="IV", bad_run=False):
    rng = np.random.default_rng(1)
    responses = pd.DataFrame(rng.uniform(1e6, 2e6, (5, 3)), columns=STRESSES, index=[f"r{i}" for i in range(5)])
    if bad_run:
        responses.iloc[2, 1] = np.nan
    aliases = pd.DataFrame({"item": ["design", "resolution"], "value": ["2^(4-1)", resolution]})
    predicted = pd.DataFrame(
        [
            {
                "run": f"r{i}",
                "point": "factorial",
                "response": r,
                "simulated": responses.iloc[i][r],
                "predicted": responses.iloc[i][r] + d,
                "residual": -d,
            }
            for r in STRESSES
            for i, d in enumerate([1e4, -1e4, 1e4, -1e4, 0.0])
        ]
    )
    curvature = pd.DataFrame(
        {"response": STRESSES, "relative_difference": [0.01, 0.02, 0.05], "curvature_significant": [False, False, True]}
    )
    optimum = pd.DataFrame(
        [
            {
                "criterion": "max_normalised",
                **{f"predicted_{r}": 1.0e6 for r in STRESSES},
                **{f"simulated_{r}": 1.1e6 for r in STRESSES},
            }
        ]
    )
    return responses, aliases, predicted, curvature, optimum


@pytest.mark.verifies(
    section="output",
    claim="the study's verification summary (resolution, fit, curvature, confirmation) and its failures",
    reference="analytical (synthetic study)",
    tolerance="exact",
)
def test_verification_summary_figures():
    responses, aliases, predicted, curvature, optimum = study_tables()
    t = verification_summary(responses, aliases, predicted, curvature, optimum, required_resolution=4)
    assert (t["status"] != "failed").all()
    fit = t[(t["check"] == "empirical function at the design points") & (t["response"] == "sigma_rail")]
    span = responses["sigma_rail"].max() - responses["sigma_rail"].min()
    assert float(fit["value"].iloc[0]) == float(f"{np.sqrt(4 * 1e8 / 5) / span:.3g}")  # RMS of the residuals / range
    conf = t[(t["check"] == "confirmation run vs prediction") & (t["response"] == "sigma_rail_seat")]
    assert float(conf["value"].iloc[0]) == float(
        f"{1e5 / (responses['sigma_rail_seat'].max() - responses['sigma_rail_seat'].min()):.3g}"
    )
    curv = t[t["check"].str.startswith("curvature")].set_index("response")["status"]
    assert curv["sigma_rail"] == "note" and curv["sigma_rail_seat"] == "ok"


def test_verification_summary_fails_what_does_not_hold():
    responses, aliases, predicted, curvature, optimum = study_tables(resolution="III", bad_run=True)
    t = verification_summary(responses, aliases, predicted, curvature, optimum, required_resolution=4).set_index(
        "check"
    )
    assert t.loc["design resolution", "status"] == "failed"
    assert t.loc["finite positive maxima", "status"] == "failed"
    assert t.loc["finite positive maxima", "value"] == "4 of 5 runs"


def test_markdown_table_to_html():
    page = markdown_to_html(
        "# Findings\n\nThe `σA` rows\nare in Pa.\n\n| response | best |\n|---|:--:|\n"
        "| σA | A+ <b> |\n| σC | G+ |\n\n- one\n- two\n",
        title="t",
    )
    assert "<h1>Findings</h1>" in page and "<p>The <code>σA</code> rows are in Pa.</p>" in page
    assert page.count("<tr>") == 3 and "<th>response</th><th>best</th>" in page
    assert "<td>A+ &lt;b&gt;</td>" in page  # escaped
    assert "<li>one</li>\n<li>two</li>" in page
