"""Command line: ``railtrack simulate MODEL.yaml -o OUT.nc`` and friends."""

from __future__ import annotations

import argparse
import sys

import yaml

from .errors import ModelError
from .threads import limit_blas_at_start


def _describe(spec, prefix=""):
    from .parameters import Param

    for name, sub in spec.items():
        key = f"{prefix}.{name}" if prefix else name
        if isinstance(sub, Param):
            unit = f" [{sub.unit}]" if sub.unit else ""
            choices = f" one of {', '.join(sub.choices)};" if sub.choices else ""
            default = sub.default if sub.kind != "segments" else "(five segments)"
            print(f"{key}{unit}:{choices} default {default!r}\n    {sub.doc}")
        else:
            _describe(sub, key)


def _parse_set(items):
    out = []
    for item in items or []:
        if "=" not in item:
            raise ModelError(f"--set takes KEY=VALUE (e.g. wheel.speed=20.0), got {item!r}")
        key, value = item.split("=", 1)
        out.append((key.strip(), yaml.safe_load(value)))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="railtrack",
        description=(
            "Vertical dynamic interaction between a moving wheel-set mass and a flexible half track "
            "(rail, pads, five-segment concrete sleepers on damped Winkler ballast), solved by complex "
            "modal superposition or direct integration; bending stresses sigma_A (sleeper, rail seat, "
            "bottom), sigma_B (sleeper centre, top) and sigma_C (rail foot midway between sleepers)."
        ),
        epilog="Model files are YAML in SI units; `railtrack describe` lists every key. Example: config/models/centre_point.yaml",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("simulate", help="run one wheel passage over one track model and write a NetCDF file")
    p.add_argument("model", help="YAML model file")
    p.add_argument("-o", "--output", required=True, help="NetCDF file to write (written atomically)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a model key, e.g. --set solver.method=direct (repeatable)")
    p.add_argument("-q", "--quiet", action="store_true", help="do not print the maxima")
    c = sub.add_parser("check", help="validate a model file and print it with defaults filled in")
    c.add_argument("model")
    sub.add_parser("describe", help="list every model key with unit, default and meaning")
    g = sub.add_parser("plot", help="figure of a run: contact force and irregularity (or the paper's Fig. 2 stresses)")
    g.add_argument("run", help="NetCDF file written by `railtrack simulate`")
    g.add_argument("-o", "--output", required=True, help="PNG file")
    g.add_argument("--kind", choices=("contact", "stresses", "wheel"), default="contact")
    args = parser.parse_args(argv)
    try:
        limit_blas_at_start()
        if args.command == "describe":
            from .parameters import MODEL_SPEC

            _describe(MODEL_SPEC)
            return 0
        if args.command == "plot":
            import xarray as xr

            from . import plots

            try:
                with xr.open_dataset(args.run) as ds:
                    ds.load()
            except (FileNotFoundError, OSError, ValueError) as exc:
                raise ModelError(f"cannot read run file {args.run}: {exc}") from None
            {"contact": plots.contact_force_history, "stresses": plots.stress_histories, "wheel": plots.wheel_histories}[args.kind](ds, args.output)
            return 0
        from .modelfile import load_model
        from .parameters import set_value, validate_model

        model = load_model(args.model)
        if args.command == "check":
            print(yaml.safe_dump(model, sort_keys=False), end="")
            return 0
        for key, value in _parse_set(args.set):
            model = validate_model(set_value(model, key, value))
        from .interaction import simulate
        from .netcdf import write_run
        from .stresses import maxima

        result = simulate(model)
        write_run(result, args.output)
        if not args.quiet:
            for name, m in maxima(result).items():
                extra = f" at section {m['section']}" if "section" in m else ""
                print(f"{name}: {m['value']:.6g}{extra}")
            lost = result.info["contact_loss_intervals"]
            if lost:
                print(f"loss of contact: {len(lost)} interval(s), wheel at x = " + ", ".join(f"{a:.3f}..{b:.3f} m" for a, b in lost))
            print(f"solve time {result.info['solve_time']:.3f} s, total {result.info['total_time']:.3f} s -> {args.output}")
        return 0
    except ModelError as exc:
        print(f"railtrack: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
