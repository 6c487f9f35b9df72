"""Speed and accuracy of the periodic steady state (solver.method: periodic); prints its figures.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_periodic.py            # everything
    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_periodic.py --only solver,sweep,sweep_workflow,peer,study,compare,contact_scan,convergence,design,vehicle,pads [--runs r06,r22,r28]

- solver: time inside the solver per run (best of 5) on the model default track and the centre
  point, with the share of each stage (kernel = Bloch kernel and supports at every frequency,
  contact = harmonic balance, sections = passage histories, static = static influence lines);
- sweep: 200 speeds 10..400 km/h on the centre point, on 2 worker processes (wall time): the steady state
  alone, and as the workflow's batch jobs run them (simulate, checks, NetCDF and model file per speed);
- sweep_workflow: `snakemake -c2 speed_sweep` with config/periodic.yaml and 200 speeds, from clean;
- peer: benchmarks/models/peer_uic60.yaml as a whole process (`railtrack simulate`, wall time,
  best of 3), periodic against the time domain;
- study: the default study with config/periodic.yaml from clean at -c2 (wall and CPU);
- compare: the centre point against the modal time domain (maxima and differences);
- convergence: the maxima against the samples per period and the Bloch phases;
- contact_scan: the largest contact-force swing on stiff, lightly damped smooth tracks up to 720 km/h;
- design: every run of the default design (config/config.yaml), modal time domain against periodic;
- vehicle: config/models/m62_bogie.yaml (three wheels 2.1 m apart on the bogie frame) with solver.method
  periodic against its modal time domain (time per run, the zone maxima and their differences), with and
  without the frame, and the periodic maxima against the samples per period.
- pads: time inside the solver per run with distributed pads (0.05-0.50 m) against point pads, centre point,
  and the 0.15 m pad against the modal time domain with 8 and 16 rail elements per bay.

The machine may be shared: the timings are inflated by its load; the figures say how much CPU the
process got (process time / wall time).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import yaml

from railtrack.dynamics.periodic import steady_state
from railtrack.model.parameters import set_value
from railtrack.model.typed import parse_model

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_workflow import job_timeline  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CENTRE = ROOT / "config" / "models" / "centre_point.yaml"
M62_BOGIE = ROOT / "config" / "models" / "m62_bogie.yaml"
PEER = ROOT / "benchmarks" / "models" / "peer_uic60.yaml"


def centre(**values):
    m = yaml.safe_load(CENTRE.read_text())
    for k, v in values.items():
        m = set_value(m, k, v)
    return parse_model(m)


def maxima(p):
    out = {"contact_force": p.contact_force.max(), "sigma_rail": p.sigma_rail.max(), "pad_force": p.pad_force.max()}
    if p.sigma_rail_seat is not None:
        out["sigma_rail_seat"] = p.sigma_rail_seat.max()
        out["sigma_sleeper_centre"] = p.sigma_sleeper_centre.max()
    return out


def bench_solver():
    print("== time inside the solver per run (least CPU of 5; wall and process time of that run)")
    for name, model in (("model default track", parse_model({})), ("centre point", centre())):
        steady_state(model)
        best = None
        for _ in range(5):
            w, c = time.perf_counter(), time.process_time()
            p = steady_state(model)
            w, c = time.perf_counter() - w, time.process_time() - c
            if best is None or c < best[1]:
                best = (w, c, p.info)
        w, c, info = best
        stages = ", ".join(
            f"{k[:-5]} {1e3 * info[k]:.1f} ms" for k in ("kernel_time", "contact_time", "sections_time", "static_time")
        )
        print(
            f"{name:22s} {1e3 * w:7.1f} ms wall ({1e3 * c:.1f} ms CPU, {info['periodic_frequencies'] // 2 + 1} "
            f"frequencies, {info['periodic_samples']} samples x {info['periodic_bays']} phases): {stages}"
        )


def _one_speed(v):
    warnings.simplefilter("ignore")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    c = time.process_time()
    p = steady_state(centre(**{"wheel.speed": v}))
    return v, maxima(p), p.info["periodic_ring_residue"], time.process_time() - c


def _speed_batch(item):
    """One worker's share of the sweep as the workflow's batch job runs it: simulate, NetCDF and model file."""
    from railtrack.study.run_jobs import simulate_to_files

    warnings.simplefilter("ignore")
    speeds, out = item
    c = time.process_time()
    for v in speeds:
        m = yaml.safe_load(CENTRE.read_text())
        m = set_value(set_value(m, "wheel.speed", float(v)), "solver.method", "periodic")
        with open(os.devnull, "w") as quiet, redirect_stdout(quiet):
            simulate_to_files(f"v{v:.3f}", m, Path(out) / f"v{v:.3f}.nc", Path(out) / f"v{v:.3f}.yaml")
    return time.process_time() - c


def bench_sweep(n=200, workers=2):
    speeds = np.linspace(10, 400, n) / 3.6
    print(f"== speed sweep: {n} speeds 10..400 km/h, centre point, {workers} worker processes")
    w = time.perf_counter()
    with ProcessPoolExecutor(workers) as ex:
        rows = list(ex.map(_one_speed, speeds, chunksize=max(1, n // (4 * workers))))
    w = time.perf_counter() - w
    F = np.array([r[1]["contact_force"] for r in rows])
    k = int(np.argmax(F))
    print(
        f"steady_state only: wall {w:.2f} s ({1e3 * w / n:.1f} ms per speed; "
        f"{1e3 * sum(r[3] for r in rows) / n:.0f} ms CPU per speed, model parsing included); largest contact force "
        f"{F[k] / 1e3:.2f} kN at {3.6 * speeds[k]:.0f} km/h; largest ring residue {max(r[2] for r in rows):.2g}"
    )
    # the local maxima of each response over speed: the resonances the sleeper passing meets
    for name in rows[0][1]:
        y = np.array([r[1][name] for r in rows])
        peaks = [i for i in range(1, n - 1) if y[i] >= y[i - 1] and y[i] > y[i + 1]]
        print(f"  {name:22s} local maxima at " + ", ".join(f"{3.6 * speeds[i]:.0f} km/h ({y[i]:.4g})" for i in peaks))
    with tempfile.TemporaryDirectory() as tmp:
        # as the workflow's batch jobs (workflow/rules/periodic_batch.smk): simulate, checks, NetCDF and model files
        shares = [(speeds[i::workers], tmp) for i in range(workers)]
        w = time.perf_counter()
        with ProcessPoolExecutor(workers) as ex:
            cpu = sum(ex.map(_speed_batch, shares))
        w = time.perf_counter() - w
    print(
        f"as the workflow's batch jobs (simulate, NetCDF and model file per speed, {workers} processes, their start "
        f"and imports included): wall {w:.2f} s, {1e3 * cpu / n:.0f} ms CPU per speed"
    )


def _timed_snakemake(cmd):
    """Run ``cmd`` (a snakemake command line); its wall time and its children's CPU time [s]."""
    before = os.times()
    w = time.perf_counter()
    subprocess.run(cmd, check=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"}, capture_output=True)
    w = time.perf_counter() - w
    after = os.times()
    return w, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def bench_sweep_workflow(n=200):
    """`snakemake -c2 speed_sweep --configfile config/periodic.yaml` with n speeds, from clean (wall, CPU)."""
    print(f"== the speed sweep workflow with the periodic solver, {n} speeds 10..400 km/h, from clean, -c2")
    with tempfile.TemporaryDirectory() as tmp:
        extra = Path(tmp) / "speeds.yaml"
        speeds = [round(float(v), 3) for v in np.linspace(10, 400, n)]
        extra.write_text(yaml.safe_dump({"speed_sweep": {"speeds_kmh": speeds, "points": ["centre"]}}))
        work = Path(tmp) / "work"
        work.mkdir()
        cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-c2", "speed_sweep"]
        cmd += ["--directory", str(work), "--configfile", str(ROOT / "config" / "periodic.yaml"), str(extra)]
        w, cpu = _timed_snakemake(cmd)
        runs = len(list((work / "results" / "speed" / "runs").glob("*.nc")))
        timeline = job_timeline(work)
        dry, dry_cpu = _timed_snakemake(cmd + ["-n"])  # nothing to do: Snakemake's start-up, parsing and DAG
    print(
        f"wall {w:.1f} s, CPU {cpu:.1f} s ({runs} runs); a dry run after it (Snakemake's start-up and DAG alone): "
        f"{dry:.1f} s wall, {dry_cpu:.1f} s CPU"
    )
    print("jobs (start, end, wall after the first job's start):\n  " + "\n  ".join(timeline))


def _run(model_file, sets, out):
    cmd = [sys.executable, "-m", "railtrack", "simulate", str(model_file), "-o", str(out), "-q"]
    for s in sets:
        cmd += ["--set", s]
    w = time.perf_counter()
    subprocess.run(cmd, check=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"}, capture_output=True)
    return time.perf_counter() - w


def bench_peer():
    import xarray as xr

    print("== peer case benchmarks/models/peer_uic60.yaml as a whole process (best of 3)")
    w = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import railtrack.cli, railtrack.io.netcdf"], check=True)
    print(f"python + railtrack imports alone: {time.perf_counter() - w:.2f} s")
    with tempfile.TemporaryDirectory() as tmp:
        for label, sets in (("periodic", ["solver.method=periodic"]), ("modal (41 bays)", [])):
            out = Path(tmp) / f"{label.split()[0]}.nc"
            t = min(_run(PEER, sets, out) for _ in range(3))
            with xr.open_dataset(out) as ds:
                F, Fmin, sC = (float(ds[k]) for k in ("max_contact_force", "min_contact_force", "max_sigma_rail"))
            print(
                f"{label:16s} {t:.2f} s   contact force {F / 1e3:.2f}/{Fmin / 1e3:.2f} kN, sigma_C {sC / 1e6:.2f} MPa"
            )


def bench_study():
    """The default study with config/periodic.yaml from clean at -c2 in a temporary directory."""
    print("== the default study with the periodic solver, from clean, snakemake -c2 (wall, CPU of the children)")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-c2", "--directory", tmp]
        cmd += ["--configfile", str(ROOT / "config" / "periodic.yaml")]
        w, cpu = _timed_snakemake(cmd)
        jobs = len(list(Path(tmp, "results", "runs").glob("*.nc")))
        timeline = job_timeline(tmp)
        dry, dry_cpu = _timed_snakemake(cmd + ["-n"])  # nothing to do: Snakemake's start-up, parsing and DAG
    print(
        f"wall {w:.1f} s, CPU {cpu:.1f} s ({jobs} runs, {len(timeline)} jobs); a dry run after it: {dry:.1f} s wall, {dry_cpu:.1f} s CPU"
    )
    print("jobs (start, end, wall after the first job's start):\n  " + "\n  ".join(timeline))


def bench_compare():
    from railtrack.dynamics.run import simulate
    from railtrack.dynamics.stresses import maxima as zone_maxima

    print("== centre point: periodic against the modal time domain (36 bays, 116 modes)")
    td = zone_maxima(simulate(centre()))
    per = zone_maxima(simulate(centre(**{"solver.method": "periodic"})))
    for k in (
        "sigma_rail_seat",
        "sigma_sleeper_centre",
        "sigma_rail",
        "pad_force",
        "contact_force",
        "wheel_displacement",
    ):
        a, b = td[k]["value"], per[k]["value"]
        print(f"{k:22s} modal {a:.6g}  periodic {b:.6g}  {100 * (b / a - 1):+.3f} %")


def bench_convergence():
    print("== centre point: maxima against samples per period x Bloch phases (relative to 256 x 64)")
    model = centre()
    ref = maxima(steady_state(model, 256, 64))
    for ns, nb in ((32, 32), (64, 16), (64, 32), (64, 64), (128, 32), (192, 32)):
        p = steady_state(model, ns, nb)
        m = maxima(p)
        diffs = "  ".join(f"{k} {100 * (m[k] / ref[k] - 1):+.3f} %" for k in m)
        print(f"{ns:4d} x {nb:3d}: {diffs}  (ring residue {p.info['periodic_ring_residue']:.1g})")


def bench_contact_scan():
    """The largest contact-force swing on smooth tracks up to 720 km/h (stiff pads, light damping, long bays)."""
    import itertools

    print("== contact-force swing (max F - F0, min F - F0) / F0 over stiff, lightly damped tracks, 200-720 km/h")
    rows = []
    grid = itertools.product(
        [0.6, 0.8, 1.0], [5e8, 2e9], [2e3, 1e4], [1e4], [300.0, 1000.0], [2e4, 1e5], [200, 300, 400, 500, 600, 720]
    )
    for S, kp, cp, cb, M, F0, kmh in grid:
        values = {
            "track.sleeper_spacing": S,
            "track.pad.stiffness": kp,
            "track.pad.damping": cp,
            "track.ballast.damping": cb,
            "wheel.mass": M,
            "wheel.static_load": F0,
            "wheel.speed": kmh / 3.6,
        }
        p = steady_state(centre(**values), 64, 32)
        F = p.contact_force
        rows.append(((F.min() - F0) / F0, (F.max() - F0) / F0, values, p.info["periodic_ring_residue"]))
    rows.sort(key=lambda r: r[0])
    print(f"{len(rows)} cases; the five largest downward swings (-1 would be a separation):")
    for lo, hi, values, ring in rows[:5]:
        print(f"  {hi:+.3f} / {lo:+.3f}  ring residue {ring:.2g}  {values}")


def _design_run(item):
    warnings.simplefilter("ignore")
    from railtrack.dynamics.run import simulate
    from railtrack.dynamics.stresses import maxima as zone_maxima

    run, m = item
    model = parse_model(m)
    td = zone_maxima(simulate(model))
    per = maxima(steady_state(model))
    fine = maxima(steady_state(model, 256, 32))
    return run, {k: td[k]["value"] for k in per}, per, fine


def bench_design(runs=None, workers=2):
    """Every run of the default design (config/config.yaml): modal time domain against periodic."""
    from railtrack.study.models import run_models

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    models = run_models(config)
    items = [(r, m) for r, m in models.items() if runs is None or r in runs]
    print(
        f"== design runs: modal (116 modes, 36 bays) against periodic (64 x 32, and 256 x 32 for sigma_B), {len(items)} runs"
    )
    with ProcessPoolExecutor(workers) as ex:
        rows = list(ex.map(_design_run, items))
    worst = {}
    for run, td, per, fine in rows:
        d = {k: 100 * (per[k] / td[k] - 1) for k in per}
        dB = 100 * (fine["sigma_sleeper_centre"] / td["sigma_sleeper_centre"] - 1)
        for k, v in d.items():
            worst[k] = max(worst.get(k, 0.0), abs(v))
        print(
            f"{run}: " + "  ".join(f"{k} {v:+.3f} %" for k, v in d.items()) + f"  sigma_B(256) {dB:+.3f} %"
            f"  [sigma_B modal {td['sigma_sleeper_centre'] / 1e6:.4f}, periodic {per['sigma_sleeper_centre'] / 1e6:.4f}, "
            f"256: {fine['sigma_sleeper_centre'] / 1e6:.4f} MPa]"
        )
    print("largest |difference|: " + "  ".join(f"{k} {v:.3f} %" for k, v in worst.items()))


def _vehicle_maxima(res):
    from railtrack.dynamics.stresses import maxima as zone_maxima
    from railtrack.dynamics.stresses import wheel_zone_maxima

    mx = zone_maxima(res)
    out = {f"F{j + 1}": f for j, f in enumerate(wheel_zone_maxima(res))}
    out.update({k: mx[k]["value"] for k in ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "pad_force")})
    return out


def bench_vehicle():
    """m62_bogie (three wheels on the frame) periodic against the modal time domain."""
    from railtrack.dynamics.periodic_vehicle import vehicle_steady_state
    from railtrack.dynamics.run import simulate

    base = yaml.safe_load(M62_BOGIE.read_text())
    print("== vehicle: config/models/m62_bogie.yaml (3 wheels 2.1 m apart, 100 km/h), periodic against modal")
    for bogie in (True, False):
        m = yaml.safe_load(yaml.safe_dump(base))
        m["vehicle"]["bogie"]["enabled"] = bogie
        per_model = {**m, "solver": {"method": "periodic"}}
        runs = {}
        for label, model in (("modal", m), ("periodic", per_model)):
            w, c = time.perf_counter(), time.process_time()
            res = simulate(model)
            runs[label] = (time.perf_counter() - w, time.process_time() - c, _vehicle_maxima(res), res.info)
        best = None
        for _ in range(5):  # the steady state alone (no layout, checks)
            c = time.process_time()
            vehicle_steady_state(per_model)
            best = min(best or np.inf, time.process_time() - c)
        (tw, tc, td, _), (pw, pc, per, info) = runs["modal"], runs["periodic"]
        print(
            f"bogie {'on ' if bogie else 'off'}: modal {tw:.2f} s wall ({tc:.2f} s CPU, {td and runs['modal'][3]['n_steps']} "
            f"steps); periodic simulate {pw:.3f} s wall ({pc:.3f} s CPU), steady state alone {1e3 * best:.0f} ms CPU "
            f"({info['periodic_samples']} samples x {info['periodic_bays']} phases)"
        )
        print("  periodic - modal: " + "  ".join(f"{k} {100 * (per[k] / td[k] - 1):+.3f} %" for k in td))
    # the time domain's own mode band: the same run (without the frame) with 240 instead of 158 mode pairs
    m = yaml.safe_load(yaml.safe_dump(base))
    m["vehicle"]["bogie"]["enabled"] = False
    band = {k: _vehicle_maxima(simulate(set_value(m, "solver.n_modes", k))) for k in (158, 240)}
    print(
        "  modal, 240 against 158 mode pairs (frame off): "
        + "  ".join(f"{k} {100 * (band[240][k] / band[158][k] - 1):+.3f} %" for k in band[158])
    )
    m["solver"] = {"method": "periodic"}
    per = _vehicle_maxima(simulate(m))
    print(
        "  periodic - modal (240 pairs): " + "  ".join(f"{k} {100 * (per[k] / band[240][k] - 1):+.3f} %" for k in per)
    )
    print("  periodic maxima against the samples per period (bogie on; relative to 256):")
    rows = {}
    for n in (64, 128, 256):
        rows[n] = _vehicle_maxima(simulate({**base, "solver": {"method": "periodic", "periodic_samples": n}}))
    for n in (64, 128):
        print(f"  {n:4d}: " + "  ".join(f"{k} {100 * (rows[n][k] / rows[256][k] - 1):+.3f} %" for k in rows[n]))


def bench_pads():
    """Distributed pads against point pads: time per run inside the solver, and the time domain's mesh."""
    from railtrack.dynamics import periodic
    from railtrack.dynamics.periodic_pads import pad_zone

    print("== distributed pads: time inside the solver per run, centre point, 64 x 32 (least CPU of 5)")
    base = None
    for width in (None, 0.05, 0.10, 0.15, 0.20, 0.50):
        values = {} if width is None else {"track.pad.model": "distributed", "track.pad.width": width}
        model = centre(**values)
        periodic._STATIC_CACHE.clear()
        c = time.process_time()
        steady_state(model)  # the first run of a track also builds its static references
        first = time.process_time() - c
        best = min(_cpu(lambda: steady_state(model)) for _ in range(5))
        base = base or best
        zone = "" if width is None else f", pad zone {pad_zone(0.5, 64, width, 1.0, 0.0).q} rail DOFs"
        name = "point pads" if width is None else f"distributed {width:.2f} m"
        print(
            f"{name:18s} {1e3 * best:7.1f} ms CPU ({best / base:.1f} x point){zone}; the track's first run "
            f"(with its static references) {1e3 * first:.0f} ms"
        )
    print("== distributed pads 0.15 m: periodic against the modal time domain (116 modes, 36 bays)")
    from railtrack.dynamics.run import simulate
    from railtrack.dynamics.stresses import maxima as zone_maxima

    pads = {"track.pad.model": "distributed", "track.pad.width": 0.15}
    per = zone_maxima(simulate(centre(**pads, **{"solver.method": "periodic"})))
    for epb in (8, 16):
        td = zone_maxima(simulate(centre(**pads, **{"track.rail.elements_per_bay": epb})))
        print(
            f"{epb:2d} rail elements per bay: "
            + "  ".join(
                f"{k} {100 * (per[k]['value'] / td[k]['value'] - 1):+.3f} %"
                for k in ("contact_force", "sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "pad_force")
            )
        )


def _cpu(f):
    c = time.process_time()
    f()
    return time.process_time() - c


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="solver,sweep,peer,compare,convergence,design")
    ap.add_argument("--runs", default=None, help="design runs to compare, e.g. r06,r22,r28 (default: all)")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    jobs = {
        "solver": bench_solver,
        "sweep": bench_sweep,
        "sweep_workflow": bench_sweep_workflow,
        "peer": bench_peer,
        "study": bench_study,
        "compare": bench_compare,
        "contact_scan": bench_contact_scan,
        "convergence": bench_convergence,
        "design": lambda: bench_design(args.runs.split(",") if args.runs else None),
        "vehicle": bench_vehicle,
        "pads": bench_pads,
    }
    for name in args.only.split(","):
        jobs[name.strip()]()


if __name__ == "__main__":
    main()
