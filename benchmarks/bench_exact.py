"""Timing of the exact dynamic-stiffness model (paper eqs 2 and 3), and its FE convergence.

    python benchmarks/bench_exact.py                 # timings, 5- and 25-bay tracks
    python benchmarks/bench_exact.py --convergence   # also FE -> exact convergence tables

Prints, per track: the assembly of E_t(omega) (dense and sparse), a sparse LU solve of
E_t(omega) x = f per frequency, the receptance per frequency, and the non-linear
eigen-solution (Newton from the FE modes) per mode.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from railtrack.dynamics.exact import exact_modes, fe_receptance
from railtrack.dynamics.modal import modal_analysis
from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel
from railtrack.track.exact import ExactTrack
from railtrack.track.exact import with_mesh as _with_mesh


def best(fn, repeat=5, number=1):
    """Best wall time of ``number`` calls, over ``repeat`` rounds [s per call]."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t) / number)
    return min(times)


def _track_only(n_bays):
    """The parsed model of an n-bay track (a short one with a wheel path and zone spanning it, to validate)."""
    m = {"track": {"n_bays": n_bays}}
    if n_bays < 22:
        m.update(
            wheel={"entry_bay": 0.0, "exit_bay": float(n_bays)}, evaluation={"first_sleeper": 1, "last_sleeper": n_bays}
        )
    return parse_model(m)


def timings(n_bays, n_modes):
    ex = ExactTrack(_track_only(n_bays))
    s = 2j * np.pi * 1000.0
    f = np.zeros(ex.n_dof, complex)
    f[ex.rail_dof(ex.spacing * (n_bays // 2 + 0.5))] = 1.0
    print(
        f"\n{n_bays}-bay track: {ex.n_dof} exact DOFs, {ex.nnz} non-zeros, {len(ex._types)} distinct members "
        f"({len(ex._members)} members)"
    )
    print(f"  E_t(omega) assembly, dense      {1e3 * best(lambda: ex.matrix(s), number=20):8.3f} ms")
    print(f"  E_t(omega) assembly, sparse     {1e3 * best(lambda: ex.matrix(s, sparse=True), number=20):8.3f} ms")
    print(
        f"  E_t and dE/ds (9 evaluations)   {1e3 * best(lambda: ex.matrix_and_derivative(s, sparse=True), number=10):8.3f} ms"
    )
    print(f"  assembly + sparse LU solve      {1e3 * best(lambda: ex.solve(s, f), number=20):8.3f} ms per frequency")
    w = 2 * np.pi * np.linspace(5, 3000, 50)
    x = ex.spacing * (n_bays // 2 + 0.5)
    print(
        f"  exact receptance               {1e3 * best(lambda: ex.receptance(w, x), repeat=3) / len(w):8.3f} ms per frequency"
    )
    print(
        f"  FE receptance (4/2 mesh)       {1e3 * best(lambda: fe_receptance(ex.model, w, x), repeat=3) / len(w):8.3f} ms per frequency"
    )
    fe = TrackModel(parse_model(_with_mesh(ex.model, 8, 4)))
    t = time.perf_counter()
    basis = modal_analysis(fe, n_modes=n_modes)
    t_fe = time.perf_counter() - t
    t = time.perf_counter()
    modes = exact_modes(ex, start=(fe, basis))
    t_ex = time.perf_counter() - t
    print(f"  FE start modes (8/4 mesh, {fe.n_dof} DOFs, {n_modes} pairs)   {t_fe:8.3f} s")
    print(
        f"  non-linear eigen-solve, {len(modes.lam)} modes      {t_ex:8.3f} s  ({1e3 * t_ex / len(modes.lam):.1f} ms per mode, "
        f"Newton iterations {modes.iterations.min()}-{modes.iterations.max()}, max residual {modes.residual.max():.1e})"
    )
    print(f"  highest mode {modes.frequencies.max():.0f} Hz")


def convergence(n_bays=5, n_modes=20, meshes=((2, 1), (4, 2), (8, 4), (16, 8))):
    ex = ExactTrack(_track_only(n_bays))
    fine = TrackModel(parse_model(_with_mesh(ex.model, *meshes[-1])))
    modes = exact_modes(ex, start=(fine, modal_analysis(fine, n_modes=n_modes)))
    print(
        f"\nFE -> exact, {n_bays}-bay track, lowest {len(modes.lam)} modes ({modes.frequencies.min():.0f}-{modes.frequencies.max():.0f} Hz)"
    )
    print("  mesh (el./bay, el./segment)   max |dlam|/|lam|   median    max |da|/|a|   max |dphi|/|phi|")
    for m in meshes:
        fe = TrackModel(parse_model(_with_mesh(ex.model, *m)))
        b = modal_analysis(fe, n_modes=n_modes)
        dm = ex.fe_dof_map(fe)
        le, ae, ve = [], [], []
        for i, s in enumerate(modes.lam):
            j = int(np.argmin(np.abs(b.lam - s)))
            le.append(abs(b.lam[j] - s) / abs(s))
            k = int(np.argmax(np.abs(modes.phi[:, i])))
            c = 1.0 / b.phi[dm, j][k]
            ae.append(abs(b.a[j] * c**2 - modes.a[i]) / abs(modes.a[i]))
            ve.append(np.linalg.norm(b.phi[dm, j] * c - modes.phi[:, i]) / np.linalg.norm(modes.phi[:, i]))
        print(f"  {str(m):28s}  {max(le):12.2e}   {np.median(le):9.2e}  {max(ae):11.2e}   {max(ve):12.2e}")
    S = ex.spacing
    f = np.array([50.0, 250.0, 600.0, 1000.0, 1500.0, 2500.0])
    w = 2 * np.pi * f
    print(f"\nFE -> exact receptance |H_FE - H|/|H|, {n_bays}-bay track, at f = {f.tolist()} Hz")
    for x, name in ((2 * S, "over sleeper 2"), (2.5 * S, "midspan bay 3")):
        He = ex.receptance(w, x)
        print(f"  {name} (x = {x} m)")
        for m in meshes:
            Hf = fe_receptance(ex.model, w, x, elements_per_bay=m[0], elements_per_segment=m[1])
            print(f"    {str(m):10s} " + " ".join(f"{v:9.2e}" for v in np.abs(Hf - He) / np.abs(He)))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--convergence", action="store_true", help="also print the FE -> exact convergence tables")
    args = p.parse_args(argv)
    for n_bays, n_modes in ((5, 20), (25, 50)):
        timings(n_bays, n_modes)
    if args.convergence:
        convergence()


if __name__ == "__main__":
    main()
