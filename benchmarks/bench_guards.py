"""CPU and wall time of the track assembly and of the modal step guards, on the default model and a long track.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_guards.py [--repeat 5] [--ref REV]

Models: ``config/models/centre_point.yaml`` (36 bays, 116 mode pairs) and the same track with 100 bays at
``solver.max_frequency`` 200 Hz (wheel bays 2..97, zone in the middle, quasi-steady start: the setup of
``bench_performance.py scaling``). Figures are the best of ``--repeat`` (the machine is shared):

assembly   ``TrackModel`` and ``WheelPath`` (the ``assembly_time`` phase of ``simulate``)
guards     ``guards.check_modal_step`` (coupled model at the path samples, step stability at the probe steps,
           static check, mode band)
dense      the previous method of its two eigenvalue parts, in the same process on the same vectors:
           ``coupled_eigenvalues`` (dense) at every path sample and ``spectral_radius`` of the dense
           ``exponential_step_matrix`` at every probe step

``--ref REV`` also runs the same figures with the ``src/`` of git revision REV (e.g. the commit before these
changes) in a child process: its assembly and its guards, for a before/after table.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from tracks import centre_point_settings

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MODEL = ROOT / "config" / "models" / "centre_point.yaml"
LONG = centre_point_settings(100, max_frequency=200.0)

CHILD = r"""
import json, sys, time, warnings
import numpy as np
from railtrack.dynamics import guards, step_map
from railtrack.dynamics.path import PathFlexibility, WheelPath
from railtrack.dynamics.solvers import ModalSolver
from railtrack.dynamics.stresses import zone_operators
from railtrack.dynamics.contact import contact_law, contact_stiffness
from railtrack.io.modelfile import load_model
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

spec = json.loads(sys.argv[1])
m = load_model(spec["model"])
for key, value in spec["set"].items():
    m = set_value(m, key, value)
model = parse_model(m)


def best(fn, repeat):
    out = []
    for _ in range(repeat):
        c, t = time.process_time(), time.perf_counter()
        fn()
        out.append((time.process_time() - c, time.perf_counter() - t))
    return min(o[0] for o in out), min(o[1] for o in out)


def assembly():
    track = TrackModel(parse_model(model))
    WheelPath(track, model)


track = TrackModel(parse_model(model))
path = WheelPath(track, model)
w = model.wheel
ops, sections = zone_operators(track, model)
flex = PathFlexibility(track, path, ops, sections)
solver = ModalSolver(track, path, model, contact_law(w), {}, ops, [flex])
res = {"n_dof": track.n_dof, "pairs": solver.basis.n_pairs, "assembly": best(assembly, spec["repeat"])}
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    res["guards"] = best(lambda: guards.check_modal_step(solver), spec["repeat"])
    res["info"] = {k: v for k, v in guards.check_modal_step(solver).items()}
if spec["dense"]:
    mb, k = solver.basis, contact_stiffness(w)
    samples = np.unique(np.linspace(0, len(path.x) - 1, guards.N_PATH_SAMPLES).astype(int))
    steps = guards._probe_steps(path, track.spacing)
    vec = {j: solver.vectors(j, j + 1) for j in np.union1d(samples, steps)}

    def dense():
        for j in samples:
            step_map.coupled_eigenvalues(mb.lam, vec[j][0][0], vec[j][1][0], solver.g_res[j], w.mass, k)
        for j in steps:
            T = step_map.exponential_step_matrix(mb.lam, vec[j][0][0], vec[j][1][0], solver.g_res[j], w.mass, k, path.dt)
            step_map.spectral_radius(T)

    res["dense"] = best(dense, spec["repeat"])
print(json.dumps(res))
"""


def run(src, spec):
    env = {**os.environ, "PYTHONPATH": str(src), "OPENBLAS_NUM_THREADS": "1"}
    p = subprocess.run([sys.executable, "-c", CHILD, json.dumps(spec)], capture_output=True, text=True, env=env)
    if p.returncode:
        raise RuntimeError(p.stderr)
    return json.loads(p.stdout.strip().splitlines()[-1])


def fmt(pair):
    return f"{1e3 * pair[0]:7.1f} {1e3 * pair[1]:7.1f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--ref", help="git revision whose src/ gives the 'before' figures")
    args = ap.parse_args()
    models = {"default (36 bays)": {}, "100 bays, 200 Hz": LONG}
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this checkout": ROOT / "src"}
        if args.ref:
            archive = subprocess.run(
                ["git", "-C", str(ROOT), "archive", args.ref, "src"], capture_output=True, check=True
            )
            subprocess.run(["tar", "-x", "-C", tmp], input=archive.stdout, check=True)
            trees = {f"ref {args.ref}": Path(tmp) / "src", **trees}
        print(f"best of {args.repeat}, OPENBLAS_NUM_THREADS=1; CPU ms, wall ms")
        print(
            f"{'model':18s} {'code':16s} {'DOF':>5s} {'pairs':>5s} {'assembly':>15s} {'guards':>15s} {'dense eig.':>15s}"
        )
        for name, changes in models.items():
            infos = {}
            for label, src in trees.items():
                spec = {
                    "model": str(DEFAULT_MODEL),
                    "set": changes,
                    "repeat": args.repeat,
                    "dense": label == "this checkout",
                }
                r = run(src, spec)
                infos[label] = r["info"]
                dense = fmt(r["dense"]) if "dense" in r else ""
                print(
                    f"{name:18s} {label:16s} {r['n_dof']:5d} {r['pairs']:5.0f} {fmt(r['assembly'])} {fmt(r['guards'])} {dense}"
                )
            if len(infos) == 2:
                a, b = infos.values()
                worst = max((abs(a[k] - b[k]) / abs(a[k]) if a[k] else abs(b[k]), k) for k in a)
                print(f"{'':18s} largest relative difference of the guard figures: {worst[0]:.2g} ({worst[1]})")


if __name__ == "__main__":
    main()
