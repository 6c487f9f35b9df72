"""BLAS thread limit (railtrack.runtime.threads): the setting and its effect on the loaded BLAS pools."""

import subprocess
import sys

import numpy as np  # noqa: F401  (loads BLAS, as in any run)
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from railtrack.errors import ModelError
from railtrack.runtime.threads import ENV, blas_thread_limit, limited_blas


@pytest.mark.parametrize("value, limit", [(None, 1), ("3", 3), ("0", None), ("none", None)])
def test_thread_limit_setting(monkeypatch, value, limit):
    if value is None:
        monkeypatch.delenv(ENV, raising=False)
    else:
        monkeypatch.setenv(ENV, value)
    assert blas_thread_limit() == limit


@pytest.mark.parametrize("value", ["-2", "two"])
def test_bad_thread_limit_names_the_variable(monkeypatch, value):
    monkeypatch.setenv(ENV, value)
    with pytest.raises(ModelError, match=f"{ENV} = '{value}'"):
        blas_thread_limit()


def test_limit_applies_to_the_loaded_blas_and_is_undone(monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    blas = [i for i in threadpool_info() if i["user_api"] == "blas"]
    assert blas, "numpy and scipy load a BLAS"
    with threadpool_limits(limits=2, user_api="blas"):  # a known starting point, even on one core
        before = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
        if max(before) < 2:
            pytest.skip("this BLAS runs one thread only (one core): nothing to limit")
        with limited_blas():
            assert all(i["num_threads"] == 1 for i in threadpool_info() if i["user_api"] == "blas")
        assert [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"] == before


def test_cli_reports_a_bad_thread_setting(tmp_path):
    env = {"RAILTRACK_THREADS": "lots", "PATH": ""}
    p = subprocess.run(
        [sys.executable, "-m", "railtrack.cli", "describe"], capture_output=True, text=True, check=False, env=env
    )
    assert p.returncode == 2
    assert "RAILTRACK_THREADS = 'lots'" in p.stderr and "Traceback" not in p.stderr
