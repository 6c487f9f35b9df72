"""Effect of the sleeper and pad model choices on the study's answers (figures for
docs/sleeper-and-pads.md).

    OPENBLAS_NUM_THREADS=1 python benchmarks/sleeper_pad_effects.py [--jobs 2] [--part a|shape|pads|all]

a      main effect of factor A (A_sleeper, 0.035 vs 0.046 m^2) on sigma_A and sigma_B over the
       default 2^(8-3) design of config/config.yaml (32 runs), for each area-scaling rule, with
       the rectangular reference sleeper and with the trapezoidal Sh1 sleeper, and for the width
       rule with and without the ballast bed following the width;
shape  the centre-point model (config/models/centre_point.yaml) with the rectangular and the
       Sh1 sleeper: sigma_A, sigma_B, sigma_C and the contact force;
pads   the centre-point model with point pads and pads distributed over 0.125 / 0.15 / 0.20 m,
       with a Timoshenko and an Euler-Bernoulli rail, 8 rail elements per bay (distributed pads
       need elements shorter than the pad: docs/sleeper-and-pads.md): the maxima and the
       contact force's dynamic increment max F / F0.

Prints tables; the model runs are the study's own (railtrack.study.models.model_at), so the design
and load case follow config/config.yaml.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from railtrack.dynamics.run import simulate  # noqa: E402
from railtrack.dynamics.stresses import maxima  # noqa: E402
from railtrack.model.parameters import set_value, validate_model  # noqa: E402
from railtrack.model.sections import RECTANGULAR_SLEEPER_SEGMENTS  # noqa: E402
from railtrack.study.models import build_design, model_at  # noqa: E402

KEYS = ("sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force")
RECTANGLE = [{"length": g.length, "width": g.top_width, "height": g.height} for g in RECTANGULAR_SLEEPER_SEGMENTS]


def _run(model):
    r = maxima(simulate(model))
    return {k: r[k]["value"] for k in KEYS}


def _with(model, settings):
    m = copy.deepcopy(model)
    for k, v in settings.items():
        m = set_value(m, k, v)
    return validate_model(m)


def _map(models, jobs):
    if jobs == 1:
        return [_run(m) for m in models]
    with ProcessPoolExecutor(jobs) as ex:
        return list(ex.map(_run, models))


def part_a(config, jobs):
    design = build_design(config)
    coded = design.coded[design.coded["A"] != 0]
    variants = {
        "rectangle, height": {"track.sleeper.segments": RECTANGLE},
        "Sh1, height": {},
        "Sh1, width, bed follows": {"track.sleeper.area_scaling": "width"},
        "Sh1, width, bed fixed": {"track.sleeper.area_scaling": "width", "track.ballast.follows_sleeper_width": False},
        "Sh1, both, bed follows": {"track.sleeper.area_scaling": "both"},
        "rectangle, width, bed fixed": {
            "track.sleeper.segments": RECTANGLE,
            "track.sleeper.area_scaling": "width",
            "track.ballast.follows_sleeper_width": False,
        },
        "rectangle, width, bed follows": {"track.sleeper.segments": RECTANGLE, "track.sleeper.area_scaling": "width"},
    }
    print(f"\nMain effect of A (A+ minus A- mean over the {len(coded)} factorial runs) [MPa]")
    print(f"{'sleeper, rule':34s} {'sigma_A':>8s} {'sigma_B':>8s} {'mean sA':>8s} {'mean sB':>8s}  wall [s]")
    for name, settings in variants.items():
        t0 = time.perf_counter()
        models = [_with(model_at(config, row.to_dict()), settings) for _, row in coded.iterrows()]
        res = _map(models, jobs)
        hi = [r for r, a in zip(res, coded["A"]) if a > 0]
        lo = [r for r, a in zip(res, coded["A"]) if a < 0]
        eff = {k: (sum(r[k] for r in hi) / len(hi) - sum(r[k] for r in lo) / len(lo)) / 1e6 for k in KEYS[:2]}
        mean = {k: sum(r[k] for r in res) / len(res) / 1e6 for k in KEYS[:2]}
        print(
            f"{name:34s} {eff['sigma_rail_seat']:8.3f} {eff['sigma_sleeper_centre']:8.3f} "
            f"{mean['sigma_rail_seat']:8.3f} {mean['sigma_sleeper_centre']:8.3f}  {time.perf_counter() - t0:6.0f}",
            flush=True,
        )


def _centre():
    return yaml.safe_load((ROOT / "config/models/centre_point.yaml").read_text())


def part_shape(jobs):
    base = _centre()
    cases = {"rectangle": {"track.sleeper.segments": RECTANGLE}, "Sh1 trapezoid": {}}
    res = dict(zip(cases, _map([_with(base, s) for s in cases.values()], jobs)))
    print("\nCentre-point model, sleeper shape: sigma_A, sigma_B, sigma_C [MPa], max F / F0")
    for name, r in res.items():
        print(
            f"{name:16s} {r['sigma_rail_seat'] / 1e6:7.3f} {r['sigma_sleeper_centre'] / 1e6:7.3f} "
            f"{r['sigma_rail'] / 1e6:7.2f} {r['contact_force'] / base['wheel']['static_load']:7.4f}"
        )
    a, b = res["rectangle"], res["Sh1 trapezoid"]
    print(
        f"Sh1 / rectangle - 1: sigma_A {b['sigma_rail_seat'] / a['sigma_rail_seat'] - 1:+.2%}, "
        f"sigma_B {b['sigma_sleeper_centre'] / a['sigma_sleeper_centre'] - 1:+.2%}, "
        f"sigma_C {b['sigma_rail'] / a['sigma_rail'] - 1:+.2%}, F {b['contact_force'] / a['contact_force'] - 1:+.2%}"
    )


def part_pads(jobs):
    base = _centre()
    F0 = base["wheel"]["static_load"]
    cases = {}
    for theory in ("timoshenko", "euler-bernoulli"):
        rail = {"track.rail.theory": theory, "track.rail.elements_per_bay": 8}
        cases[(theory, "point")] = rail
        for w in (0.125, 0.15, 0.20):
            cases[(theory, f"distributed {w:g} m")] = {**rail, "track.pad.model": "distributed", "track.pad.width": w}
    res = dict(zip(cases, _map([_with(base, s) for s in cases.values()], jobs)))
    print(
        "\nCentre-point model, pads (Hertz contact, 8 rail elements per bay): max F / F0, sigma_A, sigma_B, sigma_C [MPa]"
    )
    for (theory, pad), r in res.items():
        print(
            f"{theory:16s} {pad:20s} {r['contact_force'] / F0:7.4f} {r['sigma_rail_seat'] / 1e6:7.3f} "
            f"{r['sigma_sleeper_centre'] / 1e6:7.3f} {r['sigma_rail'] / 1e6:7.2f}"
        )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--part", choices=("a", "shape", "pads", "all"), default="all")
    args = ap.parse_args(argv)
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    if args.part in ("shape", "all"):
        part_shape(args.jobs)
    if args.part in ("pads", "all"):
        part_pads(args.jobs)
    if args.part in ("a", "all"):
        part_a(config, args.jobs)


if __name__ == "__main__":
    main()
