"""Wall time of the default study from clean with `snakemake -c2`, per solver job, and workflow overhead.

    python benchmarks/bench_workflow.py [--configfile FILE] [--keep DIR]

Runs the study in a fresh temporary working directory, then reads the per-run timings that every
NetCDF file carries (info_* attributes) and Snakemake's per-job wall times from the benchmark files.
"""

from __future__ import annotations

import argparse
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
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    t1 = time.perf_counter()
    subprocess.run(cmd + ["-n"], check=True, capture_output=True)
    noop = time.perf_counter() - t1

    import xarray as xr

    rows = []
    for p in sorted((work / "results" / "runs").glob("*.nc")):
        with xr.open_dataset(p) as ds:
            rows.append({k.split("_", 1)[1]: float(ds.attrs[k]) for k in ds.attrs if k.startswith("info_") and isinstance(ds.attrs[k], (int, float, np.integer, np.floating))})
    t = pd.DataFrame(rows)
    n = len(t)
    inside = t["total_time"].sum()
    print(f"default study from clean with snakemake -c2: {wall:.1f} s wall for {n} solver runs (+ design, analysis, confirmation, figures)")
    print(f"no-op rerun (dry run, DAG only): {noop:.1f} s")
    print("per solver job, seconds (mean / max over runs):")
    for col in ("assembly_time", "modal_time", "precompute_time", "solve_time", "stress_time", "static_time", "total_time"):
        if col in t:
            print(f"  {col:16s} {t[col].mean():6.3f} / {t[col].max():6.3f}")
    print(f"  steps per run    {t['n_steps'].mean():.0f}, mode pairs {t['n_mode_pairs'].mean():.0f}")
    ideal = inside / 2.0
    print(f"solver work inside the jobs: {inside:.1f} s (ideal on 2 cores {ideal:.1f} s); "
          f"workflow overhead (process start, imports, scheduling, analysis and figures): {wall - ideal:.1f} s")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
