"""The periodic steady state against the modal time domain on runs of the default design.

All 33 runs are compared by `python benchmarks/bench_periodic.py --only design` (116 mode pairs, the
study's band): the contact force within 0.087 %, sigma_C within 0.078 % and sigma_A within 0.375 %, above
0.3 % only at r20 (0.375 %) and r17 (0.306 %). There the modal band is the difference: with 174 pairs
sigma_A is within 0.19 % (r17) and 0.23 % (r20). This test runs those two corners and the centre point
against the time domain with the wider band (sigma_B: docs/periodic.md, the sigma_B question).
"""

from pathlib import Path

import pytest
import yaml

from railtrack.dynamics.run import simulate
from railtrack.dynamics.stresses import maxima
from railtrack.model.parameters import set_value
from railtrack.study.models import run_models

CONFIG = Path(__file__).parents[2] / "config" / "config.yaml"


@pytest.fixture(scope="module")
def design():
    return run_models(yaml.safe_load(CONFIG.read_text()))


@pytest.mark.verifies(
    section="periodic",
    claim="against the modal time domain (36 bays, 174 mode pairs) at the design runs where sigma_A differs most "
    "with the study's 116 pairs (r17, r20) and at the centre point: contact force, sigma_C and sigma_A within 0.3 % "
    "(measured <= 0.04 %, 0.02 %, 0.23 %)",
    reference="second solver (modal time domain, wider band)",
    tolerance="0.3 %",
)
@pytest.mark.parametrize("run", ["r17", "r20", "c1"])
def test_design_corners_against_the_time_domain(design, run):
    periodic = maxima(simulate(set_value(design[run], "solver.method", "periodic")))
    modal = maxima(simulate(set_value(design[run], "solver.n_modes", 174)))
    for name in ("contact_force", "sigma_rail", "sigma_rail_seat"):
        assert periodic[name]["value"] == pytest.approx(modal[name]["value"], rel=3e-3), name
