"""Benchmark of the wheel-track interaction solvers.

    python benchmarks/bench_interaction.py [--repeat 3] [--skip-scaling]

1. The paper's centre-point model (config/models/centre_point.yaml: 25 bays, 100 km/h,
   Hertz contact): the direct Newmark solver (reference), then the modal solver with
   40 / 80 / 120 / 160 mode pairs: time of assembly, modal analysis, precomputation,
   time stepping ("solve"), stress recovery and static references, the maxima and their
   deviation from the direct solver.
2. Growth with the track length, n_bays = 25, 50, 100 (wheel path bays 2..n-3, zone
   sleepers 8..n-7, so the number of steps grows with n): modal-analysis and solve time
   with a fixed mode count (120 pairs) and with a fixed frequency coverage (40 n / 25
   pairs, ~190 Hz: 40 pairs with the residual terms are converged to 0.5 % at 25 bays),
   and the direct solver. ``--full-coverage`` adds 120 n / 25 pairs (~1.1 kHz; slow:
   ARPACK needs ~1 min for the 480 pairs of 100 bays).

Timings are the best of ``--repeat`` runs (the machine is shared; the minimum is the
least disturbed). Every phase time comes from ``InteractionResult.info``. BLAS runs on
one thread unless ``--blas-threads N`` (set before numpy loads): on 2 shared cores a
multi-threaded OpenBLAS inside ARPACK slows down many-fold when other processes run.
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import sys
import time
from pathlib import Path


def _blas_threads(argv):
    for i, a in enumerate(argv):
        if a.startswith("--blas-threads"):
            return a.split("=", 1)[1] if "=" in a else argv[i + 1]
    return "1"


BLAS_THREADS = _blas_threads(sys.argv[1:])
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = BLAS_THREADS

import numpy as np  # noqa: E402

from railtrack import __version__  # noqa: E402
from railtrack.dynamics.run import simulate  # noqa: E402
from railtrack.dynamics.stresses import maxima  # noqa: E402
from railtrack.io.modelfile import load_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CENTRE_POINT = ROOT / "config" / "models" / "centre_point.yaml"
KEYS = ("contact_force", "sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail")
LABEL = {
    "contact_force": "Fmax [kN]",
    "sigma_rail_seat": "sA [MPa]",
    "sigma_sleeper_centre": "sB [MPa]",
    "sigma_rail": "sC [MPa]",
}
SCALE = {"contact_force": 1e-3, "sigma_rail_seat": 1e-6, "sigma_sleeper_centre": 1e-6, "sigma_rail": 1e-6}
PHASES = ("assembly_time", "modal_time", "precompute_time", "solve_time", "stress_time", "static_time", "total_time")


def best_of(model, repeat):
    """Run ``repeat`` times; the result of the first run, each phase time minimised over the runs."""
    runs = []
    for _ in range(repeat):
        t = time.perf_counter()
        r = simulate(model)
        r.info["wall_time"] = time.perf_counter() - t
        runs.append(r)
    first = runs[0]
    for k in PHASES + ("wall_time",):
        if k in first.info:
            first.info[k] = min(r.info[k] for r in runs)
    return first


def with_solver(model, **solver):
    m = copy.deepcopy(model)
    m["solver"].update(solver)
    return m


def fmt_t(info, key):
    return f"{info[key]:7.3f}" if key in info else "      -"


def centre_point(repeat):
    base = load_model(CENTRE_POINT)
    print(
        "== centre-point model (config/models/centre_point.yaml): 25 bays, S = 0.50 m, 100 km/h, Hertz, "
        f"dt = {base['solver']['time_step']:g} s"
    )
    direct = best_of(with_solver(base, method="direct"), repeat)
    md = maxima(direct)
    rows = [("direct (Newmark)", direct, md)]
    for n in (40, 80, 120, 160):
        r = best_of(with_solver(base, method="modal", n_modes=n), repeat)
        rows.append((f"modal {n:3d} pairs", r, maxima(r)))
    print(
        f"{'solver':18s} {'DOF':>5s} {'steps':>6s} {'modes':>6s} {'f_max':>7s} | {'assem':>7s} {'modal':>7s} "
        f"{'precomp':>7s} {'solve':>7s} {'stress':>7s} {'static':>7s} {'total':>7s}  [s] | us/step"
    )
    for name, r, _ in rows:
        i = r.info
        nm = f"{i['n_mode_pairs']:6.0f}" if "n_mode_pairs" in i else "     -"
        fm = f"{i['max_mode_frequency']:6.0f}Hz" if "max_mode_frequency" in i else "      -"
        print(
            f"{name:18s} {i['n_dof']:5d} {i['n_steps']:6d} {nm} {fm} | "
            + " ".join(fmt_t(i, k) for k in PHASES)
            + f" | {1e6 * i['solve_time'] / i['n_steps']:6.1f}"
        )
    print()
    print(f"{'solver':18s} " + " ".join(f"{LABEL[k]:>11s}" for k in KEYS) + "   max |dev| from direct")
    for name, r, m in rows:
        devs = [m[k]["value"] / md[k]["value"] - 1.0 for k in KEYS]
        vals = " ".join(f"{m[k]['value'] * SCALE[k]:11.4f}" for k in KEYS)
        dev = (
            ""
            if r is direct
            else "   " + " ".join(f"{100 * d:+.3f}%" for d in devs) + f"  (max {100 * max(map(abs, devs)):.3f} %)"
        )
        print(f"{name:18s} {vals}{dev}")
    print()
    return rows


def scaled_model(base, n):
    m = copy.deepcopy(base)
    m["track"]["n_bays"] = n
    m["wheel"]["entry_bay"], m["wheel"]["exit_bay"] = 2, n - 3
    m["evaluation"]["first_sleeper"], m["evaluation"]["last_sleeper"] = 8, n - 7
    m["solver"]["start"] = "rest"  # the zone begins six bays after the entry: no room for the load ramp
    return m


def scaling(repeat, full_coverage=False):
    base = load_model(CENTRE_POINT)
    print("== growth with the number of sleeper bays (path bays 2..n-3, zone sleepers 8..n-7)")
    print(
        f"{'n_bays':>6s} {'DOF':>5s} {'steps':>6s} | {'solver':22s} {'modes':>6s} {'f_max':>7s} | {'modal':>7s} "
        f"{'solve':>7s} {'stress':>7s} {'total':>7s} [s] | us/step | Fmax [kN]"
    )
    ref = {}
    for n in (25, 50, 100):
        m = scaled_model(base, n)
        cases = [
            ("modal fixed", "modal, 120 pairs", with_solver(m, n_modes=120)),
            ("modal ~190 Hz", f"modal, {40 * n // 25} pairs (~190Hz)", with_solver(m, n_modes=40 * n // 25)),
        ]
        if full_coverage:
            cases.append(
                ("modal ~1.1 kHz", f"modal, {120 * n // 25} pairs (~1.1k)", with_solver(m, n_modes=120 * n // 25))
            )
        cases.append(("direct", "direct", with_solver(m, method="direct")))
        for key, name, mm in cases:
            r = best_of(mm, repeat if n < 100 else 1)
            i = r.info
            nm = f"{i['n_mode_pairs']:6.0f}" if "n_mode_pairs" in i else "     -"
            fm = f"{i['max_mode_frequency']:6.0f}Hz" if "max_mode_frequency" in i else "      -"
            print(
                f"{n:6d} {i['n_dof']:5d} {i['n_steps']:6d} | {name:22s} {nm} {fm} | {fmt_t(i, 'modal_time')} "
                f"{fmt_t(i, 'solve_time')} {fmt_t(i, 'stress_time')} {fmt_t(i, 'total_time')}     | "
                f"{1e6 * i['solve_time'] / i['n_steps']:7.1f} | {maxima(r)['contact_force']['value'] * 1e-3:8.3f}"
            )
            ref.setdefault(key, []).append((n, i))
        print()
    print("ratios to n_bays = 25 (steps grow 1 : 2.25 : 4.75 with the path):")
    for name, pts in ref.items():
        i25 = pts[0][1]
        parts = []
        for n, i in pts[1:]:
            parts.append(
                f"n={n}: solve x{i['solve_time'] / i25['solve_time']:.2f}"
                + (f", modal analysis x{i['modal_time'] / i25['modal_time']:.2f}" if "modal_time" in i else "")
                + f", total x{i['total_time'] / i25['total_time']:.2f}"
            )
        print(f"  {name:18s} " + "; ".join(parts))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeat", type=int, default=3, help="runs per case; the best time of each phase is shown")
    p.add_argument("--skip-scaling", action="store_true", help="only the centre-point model")
    p.add_argument("--blas-threads", default="1", help="BLAS/OpenMP threads (default 1)")
    p.add_argument("--full-coverage", action="store_true", help="also scale the mode count to keep ~1.1 kHz (slow)")
    args = p.parse_args(argv)
    print(
        f"railtrack {__version__}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"{os.cpu_count()} CPUs, BLAS threads {BLAS_THREADS}, load average {os.getloadavg()[0]:.2f}"
    )
    centre_point(args.repeat)
    if not args.skip_scaling:
        scaling(args.repeat, args.full_coverage)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
