"""Wall times, start-up, scaling with the track length, memory, BLAS threads and the peer case.

    python benchmarks/bench_performance.py [all|threads|startup|scaling|peer] [--repeat 3]
        [--bays 25 50 100 200] [--max-frequency 200] [--eigensolver arpack|reduced] [--busy 1]

Every figure is the best (minimum) of ``--repeat`` runs: the machine is shared and the
minimum is the least disturbed. Each run is a fresh process (``railtrack simulate`` or a
one-run Python child), so process wall times include imports, and peak memory is that
process's maximum resident set size. Process CPU times (user + system) are printed beside
the wall times: on a busy shared machine they are the better estimate of an idle machine's
wall time of these single-threaded processes.

threads   the CLI on the default model with railtrack's own BLAS limit (default), with
          OPENBLAS_NUM_THREADS=1, and with no limit (RAILTRACK_THREADS=0, the previous
          behaviour); ``--busy N`` runs N spinning processes meanwhile (a busy machine).
startup   ``python -X importtime`` of the simulate path: what is imported and how long it takes.
scaling   n_bays 25..200 at a fixed mode band (solver.max_frequency), wheel path bays 2..n-3,
          an 11-sleeper zone in the middle, quasi-steady start (solver.start: moving): phase
          times, time per metre of wheel travel, peak memory.
peer      benchmarks/models/peer_uic60.yaml: modal and direct solver processes at the default
          time step and at 2e-4 s, their wall times, inside times and maxima.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tracks import centre_point_settings

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MODEL = ROOT / "config" / "models" / "centre_point.yaml"
PEER_MODEL = ROOT / "benchmarks" / "models" / "peer_uic60.yaml"
RAILTRACK = [sys.executable, "-m", "railtrack.cli"]

CHILD = r"""
import json, resource, sys, time
t0 = time.perf_counter()
from railtrack.dynamics.run import simulate
from railtrack.io.modelfile import load_model
from railtrack.dynamics.stresses import maxima
t_import = time.perf_counter() - t0
spec = json.loads(sys.argv[1])
m = load_model(spec["model"])
for key, value in spec.get("set", {}).items():
    node = m
    *parents, leaf = key.split(".")
    for p in parents:
        node = node[p]
    node[leaf] = value
r = simulate(m)
mx = maxima(r)
out = {k: v for k, v in r.info.items() if isinstance(v, (int, float))}
out["import_time"] = t_import
out["process_cpu"] = time.process_time()
out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
out["maxima"] = {k: v["value"] for k, v in mx.items()}
out["travel"] = float(r.wheel_position[-1] - r.wheel_position[0])
print(json.dumps(out))
"""


def run_child(spec, env=None):
    t = time.perf_counter()
    p = subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps(spec)],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, **(env or {})},
    )
    if p.returncode:
        raise RuntimeError(p.stderr)
    out = json.loads(p.stdout.strip().splitlines()[-1])
    out["process_wall"] = time.perf_counter() - t
    return out


def best(runs):
    """Minimum of every numeric field over the runs (maxima from the first run)."""
    out = dict(runs[0])
    for k, v in runs[0].items():
        if isinstance(v, (int, float)):
            out[k] = min(r[k] for r in runs)
    return out


def _children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def cli_wall(model, env, repeat, extra=()):
    """Best wall time and best CPU time of ``railtrack simulate`` processes, and what the last printed."""
    times, cpus, printed = [], [], ""
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeat):
            t, c = time.perf_counter(), _children_cpu()
            p = subprocess.run(
                RAILTRACK + ["simulate", str(model), "-o", f"{tmp}/run.nc", *extra],
                capture_output=True,
                text=True,
                check=False,
                env={**os.environ, **env},
            )
            times.append(time.perf_counter() - t)
            cpus.append(_children_cpu() - c)
            if p.returncode:
                raise RuntimeError(p.stderr)
            printed = p.stdout
    return min(times), min(cpus), printed


class Busy:
    """N processes spinning on the CPU while the block runs."""

    def __init__(self, n):
        self.n, self.procs = n, []

    def __enter__(self):
        self.procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(self.n)]
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
            p.wait()


def threads(args):
    print(
        f"== BLAS threads: `railtrack simulate` of {DEFAULT_MODEL.name}, best of {args.repeat}, "
        f"{args.busy} spinning process(es) meanwhile, {os.cpu_count()} cores"
    )
    clean = {
        k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "RAILTRACK_THREADS")
    }
    cases = [
        ("railtrack limit (default)", {}),
        ("OPENBLAS_NUM_THREADS=1", {"OPENBLAS_NUM_THREADS": "1"}),
        ("no limit (RAILTRACK_THREADS=0)", {"RAILTRACK_THREADS": "0"}),
    ]
    saved = dict(os.environ)
    os.environ.clear()
    os.environ.update(clean)
    try:
        with Busy(args.busy):
            res = {name: cli_wall(DEFAULT_MODEL, env, args.repeat)[:2] for name, env in cases}
    finally:
        os.environ.clear()
        os.environ.update(saved)
    ref = res["OPENBLAS_NUM_THREADS=1"][0]
    for name, (t, cpu) in res.items():
        print(f"  {name:32s} wall {t:6.2f} s ({t / ref - 1:+.0%} against OPENBLAS_NUM_THREADS=1), CPU {cpu:5.2f} s")


def startup(args):
    print(f"== start-up: `railtrack simulate` of {DEFAULT_MODEL.name} (OPENBLAS_NUM_THREADS=1), best of {args.repeat}")
    env = {"OPENBLAS_NUM_THREADS": "1"}
    wall, cpu, printed = cli_wall(DEFAULT_MODEL, env, args.repeat)
    inside = [line for line in printed.splitlines() if line.startswith("solve time")]
    print(f"  process wall {wall:.2f} s, CPU {cpu:.2f} s; last run: {inside[0] if inside else ''}")
    r = best([run_child({"model": str(DEFAULT_MODEL)}, env) for _ in range(args.repeat)])
    phases = ("modal", "flexibility", "precompute", "solve", "stress", "static")
    print(
        f"  one-run child ({r['n_dof']} DOF, {r['n_mode_pairs']:g} mode pairs, {r['n_steps']} steps): "
        f"imports {r['import_time']:.2f} s, solver {r['total_time']:.2f} s ("
        + ", ".join(f"{p} {r.get(p + '_time', 0.0):.2f}" for p in phases)
        + f"), process CPU {r['process_cpu']:.2f} s, load {os.getloadavg()[0]:.1f}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        p = subprocess.run(
            [
                sys.executable,
                "-X",
                "importtime",
                "-m",
                "railtrack.cli",
                "simulate",
                str(DEFAULT_MODEL),
                "-o",
                f"{tmp}/run.nc",
                "-q",
            ],
            capture_output=True,
            text=True,
            check=False,
            env={**os.environ, **env},
        )
    cum = {}
    for line in p.stderr.splitlines():
        if line.startswith("import time:") and "|" in line and "cumulative" not in line:
            _, c, name = line.split("|")
            cum[name.strip()] = int(c) / 1e6
    for name in (
        "numpy",
        "scipy.sparse",
        "scipy.sparse.linalg",
        "scipy.linalg",
        "yaml",
        "threadpoolctl",
        "netCDF4",
        "xarray",
        "pandas",
        "matplotlib",
        "railtrack.dynamics.run",
        "railtrack.io.netcdf",
    ):
        print(f"  {name:24s} " + (f"{cum[name]:.3f} s (cumulative, first import)" if name in cum else "not imported"))


def scaling(args):
    print(
        f"== scaling: centre-point track, n_bays {args.bays}, max_frequency {args.max_frequency} Hz, "
        f"eigensolver {args.eigensolver}, "
        f"OPENBLAS_NUM_THREADS=1, best of {args.repeat}"
    )
    cols = (
        "modal_time",
        "flexibility_time",
        "precompute_time",
        "solve_time",
        "stress_time",
        "static_time",
        "total_time",
    )
    print(
        f"{'bays':>4s} {'DOF':>5s} {'steps':>6s} {'pairs':>5s} "
        + " ".join(f"{c[:-5]:>9s}" for c in cols)
        + f" {'s/m':>6s} {'s/m excl. modal':>15s} {'RSS MB':>7s}"
    )
    for n in args.bays:
        spec = {
            "model": str(DEFAULT_MODEL),
            "set": {**centre_point_settings(n, args.max_frequency), "solver.eigensolver": args.eigensolver},
        }
        r = best([run_child(spec, {"OPENBLAS_NUM_THREADS": "1"}) for _ in range(args.repeat)])
        per_m = r["total_time"] / r["travel"]
        per_m_rest = (r["total_time"] - r["modal_time"]) / r["travel"]
        print(
            f"{n:4d} {r['n_dof']:5d} {r['n_steps']:6d} {r['n_mode_pairs']:5.0f} "
            + " ".join(f"{r.get(c, 0.0):9.3f}" for c in cols)
            + f" {per_m:6.3f} {per_m_rest:15.4f} {r['peak_rss_mb']:7.0f}"
        )


def peer(args):
    print(
        f"== peer case {PEER_MODEL.name}: whole `railtrack simulate` processes and the solver inside, best of {args.repeat}"
    )
    env = {"OPENBLAS_NUM_THREADS": "1"}
    keys = ("contact_force", "wheel_displacement", "sigma_rail", "min_contact_force")
    rows = []
    for label, sets in (
        ("modal, dt 5e-5", {}),
        ("modal, dt 2e-4", {"solver.time_step": 2e-4}),
        ("direct, dt 5e-5", {"solver.method": "direct"}),
        ("direct, dt 2e-4", {"solver.method": "direct", "solver.time_step": 2e-4}),
        ("direct, dt 1.25e-5 (reference)", {"solver.method": "direct", "solver.time_step": 1.25e-5}),
    ):
        extra = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
        wall, cpu = (
            cli_wall(PEER_MODEL, env, args.repeat, extra)[:2] if "reference" not in label else (float("nan"),) * 2
        )
        r = best([run_child({"model": str(PEER_MODEL), "set": sets}, env) for _ in range(args.repeat)])
        rows.append((label, wall, cpu, r))
    ref = rows[-1][3]["maxima"]
    print(f"  {'run':32s} {'wall':>6s} {'CPU':>6s} {'inside':>7s} " + " ".join(f"{k:>24s}" for k in keys))
    for label, wall, cpu, r in rows:
        m = r["maxima"]
        dev = " ".join(f"{m[k]:13.6g} ({m[k] / ref[k] - 1:+.2%})" for k in keys)
        print(f"  {label:32s} {wall:5.2f}s {cpu:5.2f}s {r['total_time']:6.3f}s {dev}")
    modal = {label: r["total_time"] for label, _, _, r in rows}
    print(
        f"  inside, direct / modal at dt 5e-5: {modal['direct, dt 5e-5'] / modal['modal, dt 5e-5']:.1f}x; "
        f"direct dt 5e-5 / modal dt 2e-4: {modal['direct, dt 5e-5'] / modal['modal, dt 2e-4']:.1f}x; "
        f"both at dt 2e-4: {modal['direct, dt 2e-4'] / modal['modal, dt 2e-4']:.1f}x"
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    kinds = ["all", "threads", "startup", "scaling", "peer"]
    ap.add_argument("what", nargs="*", help=f"what to measure: {', '.join(kinds)} (default: all)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--bays", type=int, nargs="+", default=[25, 50, 100, 200])
    ap.add_argument("--max-frequency", type=float, default=200.0)
    ap.add_argument("--eigensolver", default="arpack", help="solver.eigensolver of the scaling runs")
    ap.add_argument("--busy", type=int, default=1, help="spinning processes during the thread benchmark")
    args = ap.parse_args(argv)
    if set(args.what) - set(kinds):  # not argparse choices: Python 3.11 rejects an empty list against them
        ap.error(f"what: {', '.join(sorted(set(args.what) - set(kinds)))} is not one of {', '.join(kinds)}")
    what = ["threads", "startup", "peer", "scaling"] if not args.what or "all" in args.what else args.what
    import railtrack

    print(f"railtrack {railtrack.__version__}, Python {sys.version.split()[0]}, {os.cpu_count()} cores")
    for w in what:
        {"threads": threads, "startup": startup, "scaling": scaling, "peer": peer}[w](args)


if __name__ == "__main__":
    main()
