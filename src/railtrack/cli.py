"""Command line: ``railtrack simulate MODEL.yaml -o OUT.nc`` and friends."""

from __future__ import annotations

import argparse
import os
import sys

import yaml

from railtrack import __version__
from railtrack.errors import ModelError
from railtrack.runtime.threads import limit_blas_at_start


def _parse_set(items):
    from railtrack.io.modelfile import parse_yaml

    out = []
    for item in items or []:
        if "=" not in item:
            raise ModelError(f"--set takes KEY=VALUE (e.g. wheel.speed=20.0), got {item!r}")
        key, value = item.split("=", 1)
        out.append((key.strip(), parse_yaml(value, f"the value of --set {item!r}")))
    return out


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"railtrack: warning ({category.__name__}): {message}", file=sys.stderr)


def _load(args):
    from railtrack.io.modelfile import read_model
    from railtrack.model.inert import check_overrides

    overrides = _parse_set(args.set)
    model = read_model(args.model, overrides)
    check_overrides(model, [key for key, _ in overrides])  # an override the model's options ignore is refused
    return model


#: variables each kind of figure reads from a run file
PLOT_VARIABLES = {
    "contact": ("wheel_position", "contact_force", "in_contact", "irregularity"),
    "stresses": ("wheel_position",),
    "wheel": ("wheel_position", "wheel_displacement_normalised", "contact_force_normalised", "sleeper"),
}


def _plot(args) -> int:
    """``railtrack plot``: the run file verified (:mod:`railtrack.io.verify`), the figure path checked, then drawn."""
    from railtrack.io.atomic import check_output_path
    from railtrack.io.verify import verify_run

    verify_run(args.run)  # checksums, possible values, the model of a workflow's rNN.yaml beside it
    check_output_path(args.output, [args.run], what="figure")
    import xarray as xr

    from railtrack.plotting import histories

    try:
        with xr.open_dataset(args.run, decode_timedelta=False) as ds:
            ds.load()
    except (OSError, ValueError, RuntimeError) as exc:
        raise ModelError(f"cannot read run file {args.run}: {exc}") from None
    missing = [v for v in PLOT_VARIABLES[args.kind] if v not in ds.variables]
    if missing:
        raise ModelError(
            f"run file {args.run} has no variable {', '.join(missing)}, which `plot --kind {args.kind}` draws; "
            "it is not a complete railtrack run file"
        )
    draw = {
        "contact": histories.contact_force_history,
        "stresses": histories.stress_histories,
        "wheel": histories.wheel_histories,
    }[args.kind]
    try:
        draw(ds, args.output)
    except (OSError, RuntimeError) as exc:
        from railtrack.io.atomic import disk_full_hint

        reason = getattr(exc, "strerror", None) or str(exc)
        raise ModelError(f"cannot write figure {args.output}: {reason}{disk_full_hint(args.output)}") from None
    return 0


def _maximum_line(name: str, m: dict) -> str:
    """One printed maximum with its SI unit and the section (sleeper or bay) and time where it occurs."""
    from railtrack.model.responses import RESPONSES

    unit = RESPONSES[name.removeprefix("min_")].unit
    where = f" at {RESPONSES[name].dimension} {m['section']}" if "section" in m else ""
    when = f", t = {m['time']:.4g} s" if "time" in m else ""
    return f"{name}: {m['value']:.6g} {unit}{where}{when}"


def _example(args, parser) -> int:
    from railtrack import examples

    if args.list or not args.name:
        width = max(map(len, examples.names()))
        for name in examples.names():
            print(f"{name:<{width}}  {examples.summary(name)}")
        return 0
    text = examples.text(args.name)
    if not args.output:
        sys.stdout.write(text)
        return 0
    from railtrack.io.atomic import check_output_path, write_text

    out = check_output_path(args.output, what="model file")  # its folder made, a name too long or a directory refused
    write_text(text, out)
    print(f"{args.name} -> {args.output} (run it: railtrack simulate {args.output} -o {out.stem}.nc)")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="railtrack",
        description=(
            "Vertical dynamic interaction between a moving wheel-set mass and a flexible half track "
            "(rail, pads, five-segment concrete sleepers on damped Winkler ballast), solved by complex "
            "modal superposition or direct integration; bending stresses sigma_A (sleeper, rail seat, "
            "bottom), sigma_B (sleeper centre, top) and sigma_C (rail foot midway between sleepers)."
        ),
        epilog=(
            "Model files are YAML in SI units; `railtrack describe` lists every key. Example: "
            "railtrack example centre_point -o centre.yaml && railtrack simulate centre.yaml -o centre.nc "
            "(`railtrack example --list` lists the shipped models)"
        ),
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("simulate", help="run one wheel passage over one track model and write a NetCDF file")
    p.add_argument("model", help="YAML model file")
    p.add_argument("-o", "--output", required=True, help="NetCDF file to write (written atomically)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a model key, e.g. --set solver.method=direct (repeatable)",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="do not print the maxima")
    c = sub.add_parser(
        "check",
        help="validate a model file as simulate does (modes, profile, numerical guards, one time step) and print it with defaults filled in",
    )
    c.add_argument("model")
    c.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a model key (repeatable), as for simulate"
    )
    d = sub.add_parser("describe", help="list every model key with unit, default and meaning")
    d.add_argument(
        "--format",
        choices=("text", "markdown", "json", "schema"),
        default="text",
        help="text (default), a markdown table for docs, JSON for tools, or the JSON schema of a model file (YAML)",
    )
    g = sub.add_parser("plot", help="figure of a run: contact force and irregularity (or the paper's Fig. 2 stresses)")
    g.add_argument("run", help="NetCDF file written by `railtrack simulate`")
    g.add_argument("-o", "--output", required=True, help="PNG file")
    g.add_argument(
        "--kind",
        choices=("contact", "stresses", "wheel"),
        default="contact",
        help="contact: contact force and the irregularity under the wheel, lost contact shaded (default); "
        "stresses: normalised sigma_A, sigma_B and sigma_C, the paper's Fig. 2; wheel: normalised wheel "
        "displacement and contact force; all against wheel position",
    )
    e = sub.add_parser("example", help="list the example model files shipped with railtrack, or write one")
    e.add_argument("name", nargs="?", help="example to write (see --list), e.g. centre_point")
    e.add_argument("-o", "--output", help="model file to write (default: print it)")
    e.add_argument("--list", action="store_true", help="list the examples with what each models")
    args = parser.parse_args(argv)
    try:
        limit_blas_at_start()
        if args.command == "describe":
            from railtrack.model import spec

            sys.stdout.write(spec.schema_text() if args.format == "schema" else spec.describe(args.format))
            sys.stdout.flush()
            return 0
        if args.command == "example":
            return _example(args, e)
        if args.command == "plot":
            return _plot(args)
        import warnings

        from railtrack.dynamics.methods import solver_for
        from railtrack.dynamics.run import simulate
        from railtrack.io.atomic import check_output_path

        warnings.showwarning = _show_warning
        model = _load(args)  # all --set overrides first, then one validation: the typed model
        if args.command == "check":
            result = simulate(model, steps=1)  # the same checks as simulate, and one time step
            print(yaml.safe_dump(model.to_dict(), sort_keys=False), end="")
            pairs = result.info.get("n_mode_pairs")
            if not solver_for(model).finite_track:  # e.g. the periodic steady state: nothing to cut, run whole
                print(f"# checked: {result.info['solver']}, run whole (no finite track or time steps)")
                return 0
            print(
                f"# checked: {result.info['n_dof']} DOFs, {'no' if pairs is None else f'{pairs:g}'} mode pairs, "
                f"{result.info['n_steps']} time steps of {result.info['time_step']:.3g} s, one of them run"
            )
            return 0
        inputs = [args.model, model.irregularity.file if model.irregularity.kind == "profile" else None]
        check_output_path(args.output, inputs)  # before the solve, not after it
        from railtrack.dynamics.stresses import maxima, wheel_zone_maxima
        from railtrack.io.netcdf import write_run

        result = simulate(model)
        try:
            write_run(result, args.output)
        except (OSError, RuntimeError) as exc:  # netCDF4 reports a full disk as RuntimeError "NetCDF: HDF error"
            from railtrack.io.atomic import disk_full_hint

            reason = getattr(exc, "strerror", None) or str(exc)
            raise ModelError(f"cannot write {args.output}: {reason}{disk_full_hint(args.output)}") from None
        if not args.quiet:
            for name, m in maxima(result).items():
                print(_maximum_line(name, m))
            if result.vehicle is not None:  # the line above is the first listed wheel's; every wheel's over the zone
                per_wheel = wheel_zone_maxima(result)
                print(
                    "contact_force per wheel (each over the evaluated zone): "
                    + ", ".join(
                        f"wheel {j + 1} " + (f"{f:.6g} N" if f == f else "never in the zone")
                        for j, f in enumerate(per_wheel)
                    )
                )
            lost = result.info["contact_loss_intervals"]
            if lost:
                print(
                    f"loss of contact: {len(lost)} interval(s), wheel at x = "
                    + ", ".join(f"{a:.3f}..{b:.3f} m" for a, b in lost)
                )
            print(
                f"solve time {result.info['solve_time']:.3f} s, total {result.info['total_time']:.3f} s -> {args.output}"
            )
        return 0
    except ModelError as exc:
        print(f"railtrack: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `railtrack describe | head`: the reader left; end quietly like other tools
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout at exit
        return 141  # 128 + SIGPIPE, what a shell reports for a tool killed by the closed pipe


if __name__ == "__main__":
    sys.exit(main())
