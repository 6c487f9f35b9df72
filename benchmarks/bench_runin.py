"""Run-in dependence and cost of the start-up options.

    python benchmarks/bench_runin.py [--repeat 1] [--points centre,low_damping,r16]

For each point of the study (``centre``; ``low_damping``: c_pad and c_ball low, the rest at
the centre; any design run id such as ``r16``) it runs

1. the default: load ramp (``solver.start: ramp``, 16 bays from bay 2), zone sleepers 20-27,
   36 bays, 116 mode pairs;
2. the same with the ramp and the run-in to the zone doubled (54 bays, 174 mode pairs: the
   same frequency coverage);
3. the paper's geometry and start: 25 bays, the wheel loaded and at rest at bay 2
   (``solver.start: rest``), zone sleepers 8-18, 80 mode pairs;

and prints the maxima of sigma_A, sigma_B, sigma_C and the contact force, their deviation
from the doubled run-in, the steadiness flags (``railtrack.dynamics.stresses.steadiness``) and the
phase times of the run (``InteractionResult.info``, best of ``--repeat``). BLAS on one thread.
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import warnings  # noqa: E402

import yaml  # noqa: E402

from railtrack import study  # noqa: E402
from railtrack.dynamics.run import simulate  # noqa: E402
from railtrack.dynamics.stresses import maxima  # noqa: E402
from railtrack.model.parameters import set_value  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
KEYS = ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force")
SCALE = {"sigma_rail_seat": 1e-6, "sigma_sleeper_centre": 1e-6, "sigma_rail": 1e-6, "contact_force": 1e-3}
PHASES = ("modal_time", "solve_time", "stress_time", "static_time", "total_time")


def variants(model):
    n, s = model["track"]["n_bays"], model["solver"]
    shift = model["evaluation"]["first_sleeper"] - int(model["wheel"]["entry_bay"])
    doubled = {
        "track.n_bays": n + shift,
        "solver.ramp_length": 2 * s["ramp_length"],
        "wheel.exit_bay": model["wheel"]["exit_bay"] + shift,
        "evaluation.first_sleeper": model["evaluation"]["first_sleeper"] + shift,
        "evaluation.last_sleeper": model["evaluation"]["last_sleeper"] + shift,
        "solver.n_modes": int(round(s["n_modes"] * (n + shift) / n)),
    }
    paper = {
        "track.n_bays": 25,
        "solver.start": "rest",
        "wheel.exit_bay": 22.0,
        "evaluation.first_sleeper": 8,
        "evaluation.last_sleeper": 18,
        "solver.n_modes": int(round(s["n_modes"] * 25 / n)),
    }
    return {"default": {}, "doubled run-in": doubled, "paper geometry": paper}


def run(model, repeat):
    best = None
    for _ in range(repeat):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # the flags are printed
            t = time.perf_counter()
            r = simulate(model)
            r.info["wall_time"] = time.perf_counter() - t
        if best is None:
            best = r
        else:
            for k in PHASES + ("wall_time",):
                best.info[k] = min(best.info[k], r.info[k])
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--points", default="centre,low_damping,r16")
    args = ap.parse_args(argv)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    design = study.build_design(config)
    print(f"python {sys.version.split()[0]}, BLAS threads 1, repeat {args.repeat}")
    for point in args.points.split(","):
        coded = (
            {}
            if point == "centre"
            else {"E": -1, "H": -1}
            if point == "low_damping"
            else design.coded.loc[point].to_dict()
        )
        base = study.model_at(config, coded)
        results = {}
        for name, keys in variants(base).items():
            m = copy.deepcopy(base)
            for k, v in keys.items():
                m = set_value(m, k, v)
            r = run(m, args.repeat)
            results[name] = (maxima(r), r.info, m)
        ref = results["doubled run-in"][0]
        print(f"\n== {point}")
        print(
            f"{'variant':16s} {'bays':>4s} {'modes':>5s} "
            + " ".join(f"{k[:12]:>20s}" for k in KEYS)
            + "  "
            + " ".join(f"{p[:-5]:>7s}" for p in PHASES)
            + "  flags"
        )
        for name, (mx, info, m) in results.items():
            cells = [
                f"{mx[k]['value'] * SCALE[k]:8.4f} ({100 * (mx[k]['value'] / ref[k]['value'] - 1):+6.2f}%)"
                for k in KEYS
            ]
            times = [f"{info[p]:7.3f}" for p in PHASES]
            print(
                f"{name:16s} {m['track']['n_bays']:4d} {m['solver']['n_modes']:5d} "
                + " ".join(f"{c:>20s}" for c in cells)
                + "  "
                + " ".join(times)
                + "  "
                + (info["steady_flags"] or "steady")
            )


if __name__ == "__main__":
    main()
