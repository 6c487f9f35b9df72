"""Benchmark: cost of the time step with several wheels (railtrack.dynamics.vehicle).

    python benchmarks/bench_vehicle.py [--repeat 3]

The centre-point track (config/models/centre_point.yaml) lengthened to 74 bays (six wheels over
10.5 m = 21 bays, load ramp, zone 40-47 crossed by every wheel), 160 mode pairs for every case, 100 km/h, Hertz contact, start: ramp. One wheel through
the single-wheel solver (the ``wheel:`` section) and through the vehicle solver, then vehicles
of 3 and 6 wheels 2.1 m apart (one and two M62 bogie sides without the frame) and 3 with the
bogie frame. Printed: modal solve time per step (time stepping with the coupled contacts, no
stress recovery), stress recovery per step, precomputation (modes excluded: the cross
flexibilities between the contact points) and the direct solver's time per step. Best of
``--repeat`` runs; BLAS on one thread (set before numpy loads).
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import warnings
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

from railtrack.dynamics.run import simulate  # noqa: E402
from railtrack.io.modelfile import load_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def model(n_wheels, bogie=False, vehicle=True, method="modal"):
    m = copy.deepcopy(load_model(ROOT / "config" / "models" / "centre_point.yaml"))
    m["track"]["n_bays"] = 74
    m["solver"]["n_modes"] = 160
    m["solver"]["method"] = method
    m["wheel"].update(entry_bay=23.0, exit_bay=68.0)  # six wheels: rear wheel 21 bays behind
    m["evaluation"].update(first_sleeper=40, last_sleeper=47)
    if vehicle:
        m["vehicle"] = {
            "wheels": [{"offset": 2.1 * i} for i in range(n_wheels)],
            "bogie": {"enabled": bogie},
        }
    return m


def best(m, repeat):
    runs = []
    for _ in range(repeat):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            runs.append(simulate(m).info)
    return min(runs, key=lambda i: i["solve_time"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-direct", action="store_true")
    a = ap.parse_args(argv)
    cases = [
        ("1 wheel, single-wheel solver", model(1, vehicle=False)),
        ("1 wheel, vehicle solver", model(1)),
        ("3 wheels", model(3)),
        ("3 wheels + bogie frame", model(3, bogie=True)),
        ("6 wheels", model(6)),
    ]
    print(f"python {sys.version.split()[0]}, OPENBLAS_NUM_THREADS=1, best of {a.repeat}")
    print(f"{'case':32s} {'steps':>6s} {'solve/step [us]':>16s} {'stress/step [us]':>17s} {'precompute [s]':>15s}")
    for label, m in cases:
        i = best(m, a.repeat)
        n = i["n_steps"]
        print(
            f"{label:32s} {n:6d} {1e6 * i['solve_time'] / n:16.1f} {1e6 * i['stress_time'] / n:17.1f} "
            f"{i['precompute_time']:15.2f}"
        )
    if not a.skip_direct:
        print("direct solver (Newmark):")
        for label, m in (
            ("1 wheel", model(1, vehicle=False, method="direct")),
            ("3 wheels", model(3, method="direct")),
        ):
            m["solver"]["time_step"] = 1e-4
            i = best(m, 1)
            print(f"{label:32s} {i['n_steps']:6d} {1e6 * i['solve_time'] / i['n_steps']:16.1f}")


if __name__ == "__main__":
    main()
