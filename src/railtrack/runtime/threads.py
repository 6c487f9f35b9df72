"""BLAS threading of railtrack's own numerical work.

railtrack's dense and sparse operations are small (track matrices of a few thousand
DOFs, modal bases of a few hundred modes): a multi-threaded BLAS gains nothing there and,
on a machine whose cores are busy with other processes (a workflow running jobs in
parallel), loses many-fold in thread hand-over, most of all inside ARPACK. So the solver
entry points run with the BLAS pools limited to one thread, through threadpoolctl (which
changes the pools of the libraries already loaded; environment variables set after numpy
has been imported have no effect).

The environment variable ``RAILTRACK_THREADS`` changes that: a positive integer is the
thread limit, ``0`` or ``none`` leaves the BLAS pools as they are (then
``OPENBLAS_NUM_THREADS`` and friends, set before Python starts, decide).
"""

from __future__ import annotations

import functools
import os
import sys
from contextlib import nullcontext

from railtrack.errors import ModelError

ENV = "RAILTRACK_THREADS"


def blas_thread_limit() -> int | None:
    """The BLAS thread limit from ``RAILTRACK_THREADS`` (default 1; ``None``: no limit)."""
    raw = os.environ.get(ENV, "1").strip().lower()
    if raw in ("0", "none", ""):
        return None
    try:
        n = int(raw)
    except ValueError:
        n = -1
    if n < 1:
        raise ModelError(
            f"environment variable {ENV} = {raw!r}: allowed are a positive integer (BLAS threads) or 0 / none (no limit)"
        )
    return n


def limit_blas_at_start():
    """In a fresh process, before numpy is imported: start BLAS with the thread limit.

    Sets ``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` (those not set
    already) to :func:`blas_thread_limit`, so that OpenBLAS does not start a thread pool that
    the limit leaves idle (its start-up costs CPU on a busy machine). Does nothing once numpy
    is loaded: then only threadpoolctl (:func:`limited_blas`) can change the pools. For
    command-line entry points, whose process railtrack owns.
    """
    if "numpy" in sys.modules:
        return
    n = blas_thread_limit()
    if n is not None:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, str(n))


def limited_blas():
    """Context manager limiting the BLAS thread pools to :func:`blas_thread_limit`."""
    n = blas_thread_limit()
    if n is None:
        return nullcontext()
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=n, user_api="blas")


def with_limited_blas(func):
    """Decorator: run ``func`` inside :func:`limited_blas`."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with limited_blas():
            return func(*args, **kwargs)

    return wrapper
