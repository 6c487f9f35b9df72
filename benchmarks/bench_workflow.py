"""Wall time of the default study from clean with `snakemake -c2`, per solver job, and workflow overhead.

    python benchmarks/bench_workflow.py [--configfile FILE] [--keep DIR]

Runs the study in a fresh temporary working directory, then reads the per-run timings that every
NetCDF file carries (info_* attributes) and Snakemake's per-job start and end times (its metadata
records), so that the solver's own time can be set against each job's wall time. The CPU time
(user + system) of the whole study is printed as well: on a busy shared machine, CPU time / 2 cores
is the better estimate of an idle machine's wall time.
"""

from __future__ import annotations

import argparse
import base64
import json
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--configfile", default=None, help="extra config merged on config/config.yaml")
    ap.add_argument("--keep", default=None, help="working directory to keep (default: a temporary one)")
    args = ap.parse_args()
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="railtrack-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    cmd = ["snakemake", "-s", str(REPO / "Snakefile"), "-c2", "--directory", str(work), "-q"]
    if args.configfile:
        cmd += ["--configfile", str(Path(args.configfile).resolve())]
    t0 = time.perf_counter()
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    t1 = time.perf_counter()
    subprocess.run(cmd + ["-n"], check=True, capture_output=True)
    noop = time.perf_counter() - t1

    import xarray as xr

    rows = []
    for p in sorted((work / "results" / "runs").glob("*.nc")):
        with xr.open_dataset(p) as ds:
            rows.append(
                {
                    k.split("_", 1)[1]: float(ds.attrs[k])
                    for k in ds.attrs
                    if k.startswith("info_") and isinstance(ds.attrs[k], (int, float, np.integer, np.floating))
                }
            )
    t = pd.DataFrame(rows)
    n = len(t)
    inside = t["total_time"].sum()
    print(
        f"default study from clean with snakemake -c2: {wall:.1f} s wall for {n} solver runs (+ design, analysis, confirmation, figures)"
    )
    print(f"no-op rerun (dry run, DAG only): {noop:.1f} s")
    print("per solver job, seconds (mean / max over runs):")
    for col in (
        "assembly_time",
        "modal_time",
        "precompute_time",
        "solve_time",
        "stress_time",
        "static_time",
        "total_time",
    ):
        if col in t:
            print(f"  {col:16s} {t[col].mean():6.3f} / {t[col].max():6.3f}")
    print(f"  steps per run    {t['n_steps'].mean():.0f}, mode pairs {t['n_mode_pairs'].mean():.0f}")
    ideal = inside / 2.0
    print(
        f"solver work inside the jobs: {inside:.1f} s (ideal on 2 cores {ideal:.1f} s); "
        f"workflow overhead (process start, imports, scheduling, analysis and figures): {wall - ideal:.1f} s"
    )
    print(f"CPU time of the whole study (user + system, all processes): {cpu:.1f} s, / 2 cores = {cpu / 2:.1f} s")
    jobs = job_wall_times(work, "results/runs/")
    if jobs:
        j = np.array([jobs[k] for k in sorted(jobs) if k.endswith(".nc")])
        print(
            f"simulate jobs: wall per job {j.mean():.2f} s mean ({j.min():.2f} .. {j.max():.2f}); solver inside "
            f"{t['total_time'].mean():.2f} s mean: per-job overhead {j.mean() - t['total_time'].mean():.2f} s "
            f"(process start, imports, Snakemake's script preamble, NetCDF writing)"
        )
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)


def job_records(work):
    """Output path -> Snakemake's metadata record of the job that wrote it (rule, start and end time, ...)."""
    out = {}
    for f in (Path(work) / ".snakemake" / "metadata").glob("*"):
        try:
            name = base64.urlsafe_b64decode(f.name + "=" * (-len(f.name) % 4)).decode()
            out[name] = json.loads(f.read_text())
        except (ValueError, UnicodeDecodeError, OSError):
            continue
    return out


def job_wall_times(work, prefix):
    """Output path -> job wall time [s] from Snakemake's metadata records (start and end time of the job)."""
    return {
        name: float(rec["endtime"]) - float(rec["starttime"])
        for name, rec in job_records(work).items()
        if name.startswith(prefix) and rec.get("starttime") and rec.get("endtime")
    }


def job_timeline(work):
    """One line per job, in the order they started: start and end [s after the first start], wall, rule."""
    jobs = {}  # job_hash -> (start, end, rule): a job with several outputs has a record per output
    for rec in job_records(work).values():
        if rec.get("starttime") and rec.get("endtime"):
            start, end = float(rec["starttime"]), float(rec["endtime"])
            key = rec.get("job_hash", (rec.get("rule"), start))
            jobs[key] = min(jobs.get(key, (start, end, rec.get("rule", "?"))), (start, end, rec.get("rule", "?")))
    if not jobs:
        return []
    t0 = min(s for s, _, _ in jobs.values())
    return [f"{s - t0:6.1f} {e - t0:6.1f} {e - s:5.1f} s  {rule}" for s, e, rule in sorted(jobs.values())]


if __name__ == "__main__":
    main()
