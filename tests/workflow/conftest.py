"""The smoke study, run once for the whole session and shared by the workflow test modules.

Running it costs about a minute of CPU (35 jobs); the end-to-end checks of test_workflow.py, the optimum
stage (test_optimum_stage.py) and the opt-in targets on top of it (test_workflow_beyond.py) all read the same
study. A test reads :func:`smoke_run`'s directory only; a test that runs Snakemake in it (a dry run writes the
code fingerprints and logs too) or writes into it takes its own copy (:func:`smoke_copy`, :func:`copy_study`),
so that no test sees another's changes, whatever the order.
"""

from __future__ import annotations

import pytest
from snakemake_jobs import copy_study, study


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """The smoke study's default target run in an empty directory: ``(directory, result)``; ``result.jobs``
    is the plan Snakemake made for it (every job of the default target), ``result.stdout``/``stderr`` what it
    printed. Read only."""
    work = tmp_path_factory.mktemp("smoke")
    res = study(work)
    assert res.returncode == 0, res.stderr[-3000:]
    return work, res


@pytest.fixture
def smoke_copy(smoke_run, tmp_path):
    """This test's own copy of the finished smoke study (Snakemake finds it up to date)."""
    return copy_study(smoke_run[0], tmp_path / "smoke")
