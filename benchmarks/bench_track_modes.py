"""Benchmark: assembly and complex modes of the default (centre-point) half track.

    python benchmarks/bench_track_modes.py [--model config/models/centre_point.yaml] [--fmax 2000 4000]

Prints the number of free DOFs, the assembly time, the time to get every complex mode up to
each --fmax by sparse shift-invert ARPACK (and the mode count), and the 25 lowest undamped
frequencies |lambda|/2pi with their modal damping ratios -Re(lambda)/|lambda|.
Times are the best of --repeat runs (wall clock, this machine).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
import scipy

from railtrack.dynamics.modal import modal_analysis
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel

CENTRE_POINT = {"track": {"rail": {"section": {"between": ["R65", "R75"], "fraction": 0.5}}}}


def best_time(fn, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", help="YAML model file (default: built-in centre-point track)")
    ap.add_argument("--fmax", type=float, nargs="+", default=[2000.0, 4000.0], help="mode cut-offs [Hz]")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions of the cheap timings")
    args = ap.parse_args(argv)

    if args.model:
        from railtrack.io.modelfile import load_model

        model, label = load_model(args.model), args.model
    else:
        model, label = CENTRE_POINT, "centre point (built in: R65..R75@0.50, all factors at level 0)"

    print(f"railtrack mode benchmark -- {label}")
    print(
        f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, {os.cpu_count()} CPUs"
    )
    t_asm, track = best_time(lambda: TrackModel(parse_model(model)), args.repeat)
    t = track.params
    print(
        f"track: {t['n_bays']} bays x {t['sleeper_spacing']} m, rail {track.rail.name} ({t['rail']['theory']}, "
        f"{t['rail']['elements_per_bay']} el/bay), sleeper {t['sleeper']['model']} "
        f"({t['sleeper']['elements_per_segment']} el/interval)"
    )
    print(f"free DOFs:            {track.n_dof}  (state dimension {2 * track.n_dof})")
    print(f"nonzeros M / C / K:   {track.M.nnz} / {track.C.nnz} / {track.K.nnz}")
    print(f"assembly time:        {1e3 * t_asm:8.1f} ms")

    t25, basis = best_time(lambda: modal_analysis(track, n_modes=25), args.repeat)
    print(f"ARPACK, 25 mode pairs:{1e3 * t25:8.1f} ms (up to {basis.frequencies.max():.0f} Hz)")
    for fmax in args.fmax:
        t0 = time.perf_counter()
        b = modal_analysis(track, n_modes=None, max_frequency=fmax)
        dt = time.perf_counter() - t0
        print(
            f"ARPACK, modes <= {fmax:5.0f} Hz: {dt:8.2f} s  ({b.n_pairs:g} mode pairs, "
            f"highest {b.frequencies.max():.0f} Hz)"
        )

    order = np.argsort(basis.frequencies)
    f, zeta = basis.frequencies[order], basis.damping_ratios[order]
    print("\n  n   f = |lambda|/2pi [Hz]   zeta [-]   Re(lambda) [1/s]   Im(lambda)/2pi [Hz]")
    for i, k in enumerate(order):
        lam = basis.lam[k]
        print(f"{i + 1:3d}   {f[i]:18.2f}   {zeta[i]:8.4f}   {lam.real:16.1f}   {lam.imag / (2 * np.pi):18.2f}")


if __name__ == "__main__":
    main()
