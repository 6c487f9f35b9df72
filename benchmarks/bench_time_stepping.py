"""Time stepping of the modal exponential integrator: microseconds per step, before and after.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_time_stepping.py [--repeat 5] [--before REV]
        [--cases default long] [--variants BLOCK_STEPS=16 CHUNK_BYTES=1048576,BLOCK_STEPS=64]

"before" is the code of git revision ``--before`` (default: the step-by-step loop the block
integrator replaced), exported with ``git archive`` into a temporary directory and put first on
PYTHONPATH; "after" is this checkout's code. Each run is a fresh process running one
``simulate``; the figure is the time stepping alone: ``info["solve_time"]`` (wall, the modal
vectors and the per-step loop, without the stress recovery) and the CPU time of the same phase
(process time of ``ModalSolver._exponential`` minus that of its output recovery ``_outputs``),
both per step, best of ``--repeat`` processes (the machine is shared; the minimum is the least
disturbed). Before and after runs alternate, so both see the same neighbours.

Cases:

default   config/models/centre_point.yaml: 36 bays, 116 mode pairs, Hertz contact, residual
          terms, 9720 steps of 5e-5 s.
long      the same track with 100 bays at ``solver.max_frequency`` 200 Hz, wheel path bays
          2..97, an 11-sleeper zone in the middle, quasi-steady start (the setup of
          ``bench_performance.py scaling``); its modal analysis takes 5-15 s per run.

``--variants`` also times this checkout with other ``ModalSolver`` settings: the block length
``BLOCK_STEPS``, the chunk size ``CHUNK_BYTES`` (per (steps, modes) complex array).

The script then prints the largest difference between before and after of the contact force,
the wheel and rail displacements and the zone stresses, relative to each history's largest
magnitude.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from tracks import centre_point_settings

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MODEL = ROOT / "config" / "models" / "centre_point.yaml"
BEFORE = "aa612a4"  # the last commit with the step-by-step loop
HISTORIES = ("F", "x_a", "w_rail", "sigma_A", "sigma_B", "sigma_C")

CASES = {
    "default": ("36 bays, 116 pairs", {}),
    "long": (
        "100 bays, 200 Hz",
        centre_point_settings(100, max_frequency=200.0),
    ),
}

CHILD = r"""
import json, sys, time
import numpy as np
import railtrack
from railtrack.dynamics.run import simulate
from railtrack.dynamics.solvers import ModalSolver
from railtrack.io.modelfile import load_model

spec = json.loads(sys.argv[1])
cpu = {"_exponential": 0.0, "_outputs": 0.0}


def timed(name):
    fn = getattr(ModalSolver, name)

    def wrapper(*args, **kwargs):
        t = time.process_time()
        try:
            return fn(*args, **kwargs)
        finally:
            cpu[name] += time.process_time() - t

    setattr(ModalSolver, name, wrapper)


timed("_exponential")
timed("_outputs")
for key, value in spec["attrs"].items():
    setattr(ModalSolver, key, value)
m = load_model(spec["model"])
for key, value in spec["set"].items():
    node = m
    *parents, leaf = key.split(".")
    for p in parents:
        node = node.setdefault(p, {})
    node[leaf] = value
r = simulate(m)
np.savez(spec["out"], F=r.contact_force, x_a=r.wheel_displacement, w_rail=r.rail_displacement,
         sigma_A=r.sigma_rail_seat, sigma_B=r.sigma_sleeper_centre, sigma_C=r.sigma_rail)
print(json.dumps({
    "file": railtrack.__file__,
    "n_steps": r.info["n_steps"],
    "n_mode_pairs": float(r.info["n_mode_pairs"]),
    "wall": r.info["solve_time"],
    "cpu": cpu["_exponential"] - cpu["_outputs"],
}))
"""


def export(rev, into):
    """The src/ tree of git revision ``rev`` under ``into``; returns its path."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], capture_output=True, check=True)
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive.stdout, check=True)
    return Path(into) / "src"


def run(src, sets, attrs, out):
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "RAILTRACK_PROGRESS": "0"}
    env["PYTHONPATH"] = os.pathsep.join([str(src), *filter(None, [os.environ.get("PYTHONPATH")])])
    spec = {"model": str(DEFAULT_MODEL), "set": sets, "attrs": attrs, "out": str(out)}
    p = subprocess.run([sys.executable, "-c", CHILD, json.dumps(spec)], capture_output=True, text=True, env=env)
    if p.returncode:
        raise RuntimeError(p.stderr)
    r = json.loads(p.stdout.strip().splitlines()[-1])
    if not Path(r["file"]).resolve().is_relative_to(Path(src).resolve()):
        raise RuntimeError(f"ran railtrack from {r['file']}, not from {src}")
    return r


def largest_differences(before, after):
    a, b = np.load(before), np.load(after)
    return {k: float(np.abs(b[k] - a[k]).max() / np.abs(a[k]).max()) for k in HISTORIES if a[k].ndim}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--before", default=BEFORE, help="git revision of the 'before' code")
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    ap.add_argument("--variants", nargs="*", default=[], help="KEY=VALUE[,KEY=VALUE] ModalSolver settings (after)")
    args = ap.parse_args(argv)
    print(f"== modal time stepping, us per step (solve_time / steps, wall and CPU), best of {args.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        variants = {f"before ({args.before})": (export(args.before, tmp), {}), "after": (ROOT / "src", {})}
        for v in args.variants:
            variants[f"after, {v}"] = (ROOT / "src", {k: int(x) for k, x in (kv.split("=") for kv in v.split(","))})
        for case in args.cases:
            label, sets = CASES[case]
            best = {name: None for name in variants}
            for _ in range(args.repeat):
                for i, (name, (src, attrs)) in enumerate(variants.items()):
                    r = run(src, sets, attrs, tmp / f"{case}-{i}.npz")
                    old = best[name]
                    best[name] = (
                        r
                        if old is None
                        else {**r, "wall": min(old["wall"], r["wall"]), "cpu": min(old["cpu"], r["cpu"])}
                    )
            first = next(iter(best.values()))
            print(f"-- {label}: {first['n_steps']} steps, {first['n_mode_pairs']:g} mode pairs")
            for name, r in best.items():
                n = r["n_steps"]
                speedup = first["cpu"] / r["cpu"]
                print(
                    f"   {name:40s} wall {r['wall'] / n * 1e6:6.1f} us  CPU {r['cpu'] / n * 1e6:6.1f} us  ({speedup:.1f}x CPU)"
                )
            for i, name in enumerate(list(variants)[1:], start=1):
                diff = largest_differences(tmp / f"{case}-0.npz", tmp / f"{case}-{i}.npz")
                listing = ", ".join(f"{k} {v:.1e}" for k, v in diff.items())
                print(f"   {name} against before, largest |difference| / max |before|: {listing}")


if __name__ == "__main__":
    main()
