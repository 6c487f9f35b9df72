"""Benchmark: three ways to get every complex mode of a long track below a fixed frequency.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_modal_methods.py [--bays 25 50 100] [--max-frequency 200]
        [--window 40] [--methods krylov_schur arpack sliced arnoldi undamped]

Centre-point track of n bays (wheel path 2..n-3), every damped mode with |lambda|/2pi <= f_max.
Prints, per track length, the CPU time (process time: the machine is shared) of

krylov_schur railtrack's default (``modal_analysis(track, max_frequency=f)``): one shift-invert
         Arnoldi run at shift 0 on the balanced real first-order pencil, restarted by Krylov-Schur
         with locking, sized by the undamped count;
arpack   the same with ARPACK's implicit restarts (``method="arpack"``), the reference below;
sliced   spectrum slicing: complex shift-invert windows (sparse complex LU of
         sigma^2 M + sigma C + K), each giving the ``--window`` eigenvalues nearest its shift;
         the windows are placed until their discs (radius: distance to the farthest of the
         window's eigenvalues, within which every eigenvalue is found) cover the quarter disc
         |lambda| <= 2 pi f_max, Re <= 0, Im >= 0 (checked on a quadtree of squares, each square
         inside one disc); duplicates between windows merged by eigenvalue and eigenvector;
arnoldi  one Arnoldi run without restarts (shift 0, real, two-pass classical Gram-Schmidt in
         BLAS-2), Krylov dimension 2.2 x the wanted eigenvalue count;
undamped Rayleigh-Ritz of the damped problem on undamped modes (symmetric shift-invert Lanczos,
         ``--undamped`` times as many as the wanted pairs) plus their static damping correction
         K^-1 C phi (modal truncation augmentation), one dense eigen-solution of the projected
         first-order pencil: an approximation, whose error the benchmark prints;

and how far each method's eigenvalues are from ARPACK's (largest relative distance to the
nearest, both directions, so a missed or spurious mode shows as a large figure).
A prototype kept in this benchmark only: it measures the candidates before choosing.

``--default-krylov [NCV ...]`` instead times ARPACK for the default model's own mode count
(config/models/centre_point.yaml, solver.n_modes) at several Krylov space sizes (on the unscaled
pencil, as first measured) and prints how its time splits between the Arnoldi iteration (dnaupd),
the final Ritz vectors (dneupd) and the solves; then ``modal_analysis`` with both Arnoldi methods.

``--models`` runs both Arnoldi methods (Krylov-Schur, ARPACK) on every model file, the peer case,
the model default and short tracks with wide bands, and prints their CPU time, the backward error
of the kept modes and how far their eigenvalues are apart.
"""

from __future__ import annotations

import argparse
import glob
import os
import time

from railtrack.runtime.threads import limit_blas_at_start

# ARPACK called directly (--default-krylov) is outside railtrack's own thread limit: one BLAS thread
# from the start, as the railtrack command does (unless OPENBLAS_NUM_THREADS etc. are set already)
limit_blas_at_start()

import numpy as np  # noqa: E402
import scipy.linalg as la  # noqa: E402
import scipy.sparse.linalg as sla  # noqa: E402
from tracks import centre_point_settings  # noqa: E402

from railtrack.dynamics.modal import modal_analysis, undamped_mode_count  # noqa: E402
from railtrack.io.modelfile import load_model  # noqa: E402
from railtrack.model.parameters import set_value  # noqa: E402
from railtrack.model.typed import parse_model  # noqa: E402
from railtrack.track.assembly import TrackModel  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def track_of(n_bays):
    model = load_model(os.path.join(ROOT, "config", "models", "centre_point.yaml"))
    for key, value in centre_point_settings(n_bays).items():
        model = set_value(model, key, value)
    return TrackModel(parse_model(model))


def window(track, sigma, k, v0):
    """The k eigenvalues of lambda^2 M + lambda C + K nearest the complex shift sigma, with u-parts."""
    M, C, K = track.M, track.C, track.K
    n = M.shape[0]
    lu = sla.splu((K + sigma * C + sigma**2 * M).tocsc().astype(complex))

    def matvec(v):  # (sigma A + B)^-1 A v of the first-order pencil, through one N x N solve
        v1, v2 = v[:n], v[n:]
        x1 = lu.solve(C @ v1 + M @ (v2 + sigma * v1))
        return np.concatenate([x1, sigma * x1 - v1])

    op = sla.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=complex)
    theta, vec = sla.eigs(op, k=k, which="LM", tol=0.0, ncv=min(2 * n, 2 * k + 20), v0=v0)
    return sigma - 1.0 / theta, vec[:n]


def sliced(track, radius, k_window):
    """Every eigenvalue in the quarter disc |lambda| <= radius, Re <= 0, Im >= 0; number of windows."""
    n = track.n_dof
    v0 = np.random.default_rng(2 * n).standard_normal(2 * n).astype(complex)
    discs, lams, vecs, quality = [], [], [], []
    stack = [(-radius, 0.0, radius)]  # squares (x0, y0, side)
    while stack:
        x0, y0, s = stack.pop()
        if (x0 + s) ** 2 + y0**2 > radius**2:  # nearest point of the square outside the disc
            continue
        corners = np.array([x0 + 1j * y0, x0 + s + 1j * y0, x0 + 1j * (y0 + s), x0 + s + 1j * (y0 + s)])
        centre = x0 + s / 2 + 1j * (y0 + s / 2)
        if any(np.abs(corners - sig).max() <= r for sig, r in discs):
            continue
        if s > 1e-6 * radius and any(abs(centre - sig) <= r + s / np.sqrt(2) for sig, r in discs):
            h = s / 2
            stack += [(x0 + h, y0 + h, h), (x0, y0 + h, h), (x0 + h, y0, h), (x0, y0, h)]
            continue
        lam, vec = window(track, centre, min(k_window, 2 * n - 2), v0)
        dist = np.abs(lam - centre)
        discs.append((centre, dist.max()))
        lams.append(lam)
        vecs.append(vec)
        quality.append(dist / dist.max())
        stack.append((x0, y0, s))
    lam, vec, q = np.concatenate(lams), np.concatenate(vecs, axis=1), np.concatenate(quality)
    keep = (lam.imag >= -1e-9 * np.abs(lam)) & (np.abs(lam) <= radius)
    lam, vec, q = lam[keep], vec[:, keep], q[keep]
    unit = vec / np.linalg.norm(vec, axis=0)
    accepted = []
    for i in np.lexsort((q, np.abs(lam))):
        same = [
            j
            for j in accepted
            if abs(lam[j] - lam[i]) <= 1e-6 * abs(lam[i]) and abs(np.vdot(unit[:, j], unit[:, i])) > 0.99
        ]
        if not same:
            accepted.append(i)
    return lam[accepted], len(discs), sum(len(x) for x in lams)


def arnoldi(track, radius, m):
    """Ritz values of one m-step shift-invert Arnoldi run (no restart), those with |lambda| <= radius."""
    n = track.n_dof
    M, C, lu = track.M, track.C, track.K_factor
    V = np.empty((2 * n, m + 1), order="F")
    H = np.zeros((m + 1, m))
    v = np.random.default_rng(2 * n).standard_normal(2 * n)
    V[:, 0] = v / np.linalg.norm(v)
    for j in range(m):
        w = np.concatenate([lu.solve(C @ V[:n, j] + M @ V[n:, j]), -V[:n, j]])
        Vj = V[:, : j + 1]
        h = Vj.T @ w
        w -= Vj @ h
        h2 = Vj.T @ w
        w -= Vj @ h2
        H[: j + 1, j] = h + h2
        H[j + 1, j] = np.linalg.norm(w)
        V[:, j + 1] = w / H[j + 1, j]
    lam = -1.0 / la.eigvals(H[:m, :m])
    lam = lam[(np.abs(lam) <= radius) & (lam.imag >= -1e-9 * np.abs(lam))]
    return lam


def undamped(track, radius, n_pairs, factor):
    """Damped eigenvalues |lambda| <= radius from the undamped basis plus its damping correction."""
    M, C, K, lu = track.M, track.C, track.K, track.K_factor
    n_u = min(track.n_dof - 2, int(factor * n_pairs))
    _, phi = sla.eigsh(K, k=n_u, M=M, sigma=0.0, which="LM", v0=np.ones(track.n_dof))
    V, _ = la.qr(np.hstack([phi, lu.solve(C @ phi)]), mode="economic")
    Mr, Cr, Kr = (V.T @ (X @ V) for X in (M, C, K))
    m = V.shape[1]
    Mi = la.cho_factor(Mr)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-la.cho_solve(Mi, Kr), -la.cho_solve(Mi, Cr)]])
    lam = la.eigvals(A)
    return lam[(np.abs(lam) <= radius) & (lam.imag >= -1e-9 * np.abs(lam))]


def default_krylov(ncvs, repeat=3):
    """ARPACK for the default model's n_modes with several Krylov sizes; profile split of the default size."""
    import cProfile
    import pstats

    model = load_model(os.path.join(ROOT, "config", "models", "centre_point.yaml"))
    tr = TrackModel(parse_model(model))
    n, M, C, lu = tr.n_dof, tr.M, tr.C, tr.K_factor
    k = 2 * model["solver"]["n_modes"] + 4
    count = [0]

    def matvec(v):
        count[0] += 1
        return np.concatenate([lu.solve(C @ v[:n] + M @ v[n:]), -v[:n]])

    op = sla.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=float)
    v0 = np.random.default_rng(2 * n).standard_normal(2 * n)
    print(
        f"== default model: {n} DOF, {model['solver']['n_modes']} mode pairs, k = {k}, CPU best of {repeat}, "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    for ncv in ncvs:
        best = np.inf
        for _ in range(repeat):
            count[0] = 0
            t, _ = cpu(lambda: sla.eigs(op, k=k, which="LM", tol=0.0, ncv=min(2 * n, ncv), v0=v0))
            best = min(best, t)
        print(f"  Krylov space {ncv:4d}: {best:6.2f} s, {count[0]} operator applications")
    prof = cProfile.Profile()
    prof.runcall(sla.eigs, op, k=k, which="LM", tol=0.0, ncv=k + 80, v0=v0)
    stats = pstats.Stats(prof).stats
    total = sum(v[2] for v in stats.values())
    for name in ("dnaupd_wrap", "dneupd_wrap", "solve"):
        own = sum(
            v[2]
            for key, v in stats.items()
            if key[2] == f"<method '{name}' of 'SuperLU' objects>" or (name.endswith("_wrap") and name in key[2])
        )
        print(f"  share of {name:12s} in the k + 80 run: {own / total:5.1%}")
    n_modes = model["solver"]["n_modes"]
    for method in ("krylov_schur", "arpack"):
        info = {}
        best = min(cpu(lambda: modal_analysis(tr, n_modes=n_modes, method=method, info=info))[0] for _ in range(repeat))
        print(f"  modal_analysis(method={method!r}): {best:6.2f} s, backward error {info['modal_backward_error']:.1e}")


def arnoldi_on_models():
    """Krylov-Schur and ARPACK on the shipped model files, the peer case, the model default and short
    tracks with wide bands: CPU time, backward error of the kept modes and eigenvalue agreement."""

    def short(n_bays, **track):
        return {
            "track": {"n_bays": n_bays, **track},
            "wheel": {"entry_bay": 0, "exit_bay": n_bays},
            "evaluation": {"first_sleeper": 1, "last_sleeper": n_bays},
        }

    cases = [(f"4 bays, {n} pairs", short(4), {"n_modes": n}) for n in (20, 40, 80)]
    cases += [("12 bays, 60 pairs", short(12), {"n_modes": 60})]
    # extremes: overdamped sleeper modes (most eigenvalues real), stiff damping, other element kinds, wide bands
    cases += [
        (f"12 bays, ballast c {c:.0e}", short(12, ballast={"damping": c}), {"n_modes": n})
        for c, n in ((1e6, 80), (3e6, 100))
    ]
    cases += [("12 bays, pad c 8e4", short(12, pad={"damping": 8e4}), {"n_modes": 80})]
    cases += [("12 bays, rigid sleepers", short(12, sleeper={"model": "rigid"}), {"n_modes": 40})]
    cases += [("12 bays, Timoshenko rail", short(12, rail={"theory": "timoshenko"}), {"n_modes": 80})]
    cases += [("12 bays, up to 3 kHz", short(12), {"n_modes": None, "max_frequency": 3000.0})]
    cases += [("36 bays, 250 pairs", short(36), {"n_modes": 250})]
    cases += [("model default", {}, {"n_modes": 80})]
    files = sorted(glob.glob(os.path.join(ROOT, "config", "models", "*.yaml")))
    files += [os.path.join(ROOT, "benchmarks", "models", "peer_uic60.yaml")]
    for path in files:
        model = load_model(path)
        s = parse_model(model).solver
        cases.append((os.path.basename(path), model, {"n_modes": s.n_modes, "max_frequency": s.max_frequency}))
    print(
        f"== Krylov-Schur against ARPACK: CPU seconds, eta = largest normwise backward error of the kept modes, "
        f"pairs = complex pairs + real eigenvalues / 2; OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, load {os.getloadavg()[0]:.1f}"
    )
    for name, model, selection in cases:
        tr = TrackModel(parse_model(model))
        tr.K_factor
        out = {}
        for method in ("krylov_schur", "arpack"):
            info = {}
            t, b = cpu(lambda: modal_analysis(tr, method=method, info=info, **selection))
            out[method] = (t, b, info)
        (t_k, b_k, i_k), (t_a, b_a, i_a) = out["krylov_schur"], out["arpack"]
        print(
            f"  {name:26s} {tr.n_dof:5d} DOF {b_k.n_pairs:5.1f} pairs: krylov_schur {t_k:6.3f} s "
            f"(eta {i_k['modal_backward_error']:.1e}, {i_k['modal_eigensolver']}), arpack {t_a:6.3f} s "
            f"(eta {i_a['modal_backward_error']:.1e}); eigenvalues within {distance(b_k.lam, b_a.lam):.1e}"
        )


def distance(a, b):
    """Largest relative distance from any eigenvalue of one set to the nearest of the other."""
    if len(a) == 0 or len(b) == 0:
        return np.inf
    d1 = max(np.min(np.abs(b - x)) / abs(x) for x in a)
    d2 = max(np.min(np.abs(a - x)) / abs(x) for x in b)
    return max(d1, d2)


def cpu(fn):
    t0 = time.process_time()
    out = fn()
    return time.process_time() - t0, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bays", type=int, nargs="+", default=[25, 50, 100])
    ap.add_argument("--max-frequency", type=float, default=200.0)
    ap.add_argument("--window", type=int, default=40, help="eigenvalues per slicing window")
    ap.add_argument("--methods", nargs="+", default=["krylov_schur", "arpack", "sliced", "arnoldi", "undamped"])
    ap.add_argument("--undamped", type=float, default=1.3, help="undamped modes per wanted pair (undamped)")
    ap.add_argument(
        "--default-krylov", type=int, nargs="*", help="time the default model's ARPACK at these Krylov sizes"
    )
    ap.add_argument(
        "--models",
        action="store_true",
        help="both Arnoldi methods on every model file and on short tracks: time, backward error, agreement",
    )
    args = ap.parse_args(argv)
    if args.models:
        arnoldi_on_models()
        return
    if args.default_krylov is not None:
        default_krylov(args.default_krylov or [276, 316, 356, 400, 472])
        return
    f = args.max_frequency
    R = 2 * np.pi * f
    print(
        f"== complex modes below {f:g} Hz, centre-point track, CPU seconds (process time), "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, load {os.getloadavg()[0]:.1f}"
    )
    for nb in args.bays:
        tr = track_of(nb)
        t_a, basis = cpu(lambda: modal_analysis(tr, n_modes=None, max_frequency=f, method="arpack"))
        ref = basis.lam
        line = f"{nb:4d} bays, {tr.n_dof:5d} DOF, {len(ref):4d} modes (count {undamped_mode_count(tr, f)}):"
        if "arpack" in args.methods:
            line += f"  arpack {t_a:7.2f} s"
        if "krylov_schur" in args.methods:
            t_ks, ks = cpu(lambda: modal_analysis(tr, n_modes=None, max_frequency=f))
            line += f"  krylov_schur {t_ks:7.2f} s (diff {distance(ks.lam, ref):.1e})"
        if "sliced" in args.methods:
            t_s, (lam, n_win, n_eig) = cpu(lambda: sliced(tr, R, args.window))
            line += f"  sliced {t_s:7.2f} s ({n_win} windows, {n_eig} eigenvalues, diff {distance(lam, ref):.1e})"
        if "arnoldi" in args.methods:
            m = min(2 * tr.n_dof - 1, int(2.2 * 2 * len(ref)))
            t_k, lam = cpu(lambda: arnoldi(tr, R, m))
            line += f"  arnoldi m={m} {t_k:7.2f} s (diff {distance(lam, ref):.1e})"
        if "undamped" in args.methods:
            t_u, lam = cpu(lambda: undamped(tr, R, len(ref), args.undamped))
            line += f"  undamped {t_u:7.2f} s (diff {distance(lam, ref):.1e})"
        print(line, flush=True)


if __name__ == "__main__":
    main()
