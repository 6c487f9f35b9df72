"""Hostile cases on run files (``plot``, the readers: damaged, truncated, older files), outputs (long names,
FIFOs, full disks), solver regimes and every numeric key x five bad values; merged into
:data:`bad_inputs.CASES` (same case format)."""

from __future__ import annotations

import yaml
from small_models import CHECK, RAIL, SIM, SMALL, small, study

# ---- run files for the `plot` and reader cases: one small run, made once per process, then damaged on purpose
_RUN_BYTES = {}


def _run_bytes(pad_stiffness: float = 1.5e8) -> bytes:
    if pad_stiffness not in _RUN_BYTES:
        import tempfile
        import warnings
        from pathlib import Path

        from railtrack.dynamics.run import simulate
        from railtrack.io.netcdf import write_run

        model = yaml.safe_load(small(track__pad__stiffness=pad_stiffness))
        with tempfile.TemporaryDirectory() as d, warnings.catch_warnings():
            warnings.simplefilter("ignore")
            path = write_run(simulate(model), Path(d) / "r.nc")
            _RUN_BYTES[pad_stiffness] = path.read_bytes()
    return _RUN_BYTES[pad_stiffness]


def run_file(variant: str = "intact", **kw):
    """A writer of a run file into the case's folder: ``intact``, ``flipped`` (an 8.4e9 Pa value written into
    the bytes of the sigma_B history), ``truncated``, ``no_contact_force`` (an older file without that variable)."""

    def write(path):
        import struct

        import numpy as np

        data = bytearray(_run_bytes(**kw))
        if variant == "flipped":
            import netCDF4

            path.write_bytes(bytes(data))
            with netCDF4.Dataset(path) as nc:
                v = np.ma.filled(nc["sigma_sleeper_centre"][...], np.nan).ravel()
            target = next(x for x in v[len(v) // 2 :] if np.isfinite(x) and x != 0.0)
            i = data.find(struct.pack("<d", target))
            data[i : i + 8] = struct.pack("<d", 8.4e9)
        elif variant == "truncated":
            data = data[:4000]
        path.write_bytes(bytes(data))
        if variant == "no_contact_force":
            import netCDF4

            src = path.with_suffix(".full")
            path.rename(src)
            with netCDF4.Dataset(src) as a, netCDF4.Dataset(path, "w") as b:
                for name, dim in a.dimensions.items():
                    b.createDimension(name, len(dim))
                for name, var in a.variables.items():
                    if name != "contact_force":
                        b.createVariable(name, var.dtype, var.dimensions)[...] = var[...]
                b.setncatts({k: a.getncattr(k) for k in a.ncattrs() if k != "railtrack_checksums"})
            src.unlink()

    return write


def model_record(**changes):
    """A run's intended model as the workflow writes it beside rNN.nc (railtrack.io.modelfile.dump_model)."""

    def write(path):
        from railtrack.io.modelfile import dump_model
        from railtrack.model.typed import parse_model

        dump_model(parse_model(yaml.safe_load(small(**changes))).to_dict(), path)

    return write


def fifo(path):
    import os

    os.mkfifo(path)


LONG = "a" * 300
PLOT = ["plot", "{d}/r.nc", "-o", "{d}/out.png"]

RUN_FILE_CASES = {
    # ---- results on disk: a run file is used only if it is the run it should be and undamaged
    "run file copied over another": (
        "results on disk",
        {"r.nc": run_file(pad_stiffness=3.0e8), "r.yaml": model_record()},
        PLOT,
        ("error", ["r.nc carries a different model", "track.pad.stiffness"]),
    ),
    "flipped bytes in a history": (
        "results on disk",
        {"r.nc": run_file("flipped")},
        PLOT,
        ("error", ["corrupt", "sigma_sleeper_centre"]),
    ),
    "truncated run file": (
        "results on disk",
        {"r.nc": run_file("truncated")},
        PLOT,
        ("error", ["cannot be read as a NetCDF-4 file"]),
    ),
    "run file is text": (
        "results on disk",
        {"r.nc": "not a run\n"},
        PLOT,
        ("error", ["r.nc cannot be read"]),
    ),
    "intact run file plots": ("results on disk", {"r.nc": run_file()}, PLOT, ("ok", [])),
    # ---- plot outputs
    "plot -o equal to its input": (
        "plot",
        {"r.nc": run_file()},
        ["plot", "{d}/r.nc", "-o", "{d}/r.nc"],
        ("error", ["is the input file"]),
    ),
    "plot missing variable": (
        "plot",
        {"r.nc": run_file("no_contact_force")},
        PLOT,
        ("error", ["no variable contact_force"]),
    ),
    "plot -o a FIFO": ("plot", {"r.nc": run_file(), "out.png": fifo}, PLOT, ("error", ["not a regular file"])),
    "plot -o an existing directory": (
        "plot",
        {"r.nc": run_file()},
        ["plot", "{d}/r.nc", "-o", "{d}"],
        ("error", ["is a directory"]),
    ),
    "plot -o a 300-character name": (
        "plot",
        {"r.nc": run_file()},
        ["plot", "{d}/r.nc", "-o", "{d}/" + LONG + ".png"],
        ("error", ["bytes, more than the"]),
    ),
    "plot keeps an earlier figure": (
        "plot",
        {"r.nc": run_file("flipped"), "out.png": b"earlier figure"},
        PLOT,
        ("error", ["corrupt"]),
    ),
    # ---- outputs
    "-o a 300-character name": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "{d}/" + LONG + ".nc", "-q"],
        ("error", ["bytes, more than the"]),
    ),
    "-o a name the temporary file cannot extend": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "{d}/" + "b" * 250 + ".nc", "-q"],
        ("error", ["at most 241"]),
    ),
    # ---- solver regimes
    "LSODA rtol = atol = 1e-3": (
        "solver regimes",
        {"m.yaml": small(solver__integrator="lsoda", solver__rtol=1.0e-3, solver__atol=1.0e-3)},
        SIM,
        ("error", ["solver.atol = 0.001 m", "static wheel displacement"]),
    ),
    "primary suspension 1e15 N/m": (
        "solver regimes",
        {
            "m.yaml": small(
                vehicle={
                    "wheels": [{"offset": 0.0}, {"offset": 1.0}],
                    "bogie": {"enabled": True, "primary_stiffness": 1.0e15},
                },
                evaluation={"first_sleeper": 4, "last_sleeper": 8},
            )
        },
        SIM,
        ("error", ["vehicle.bogie.primary_stiffness = 1e+15", "solver.time_step"]),
    ),
    "rigid contact outside its band": (
        "solver regimes",
        {"m.yaml": small(wheel__contact="rigid")},
        CHECK,
        ("error", ["wheel.contact = rigid", "truncated formulation, not the track"]),
    ),
    # ---- sizes checked before allocation
    "time_step 1e-9": (
        "sizes",
        {"m.yaml": small(solver__time_step=1.0e-9)},
        SIM,
        ("error", ["GB, more than the machine's", "solver.time_step = 1e-09"]),
    ),
    "n_bays 1e6": (
        "sizes",
        {"m.yaml": small(track__n_bays=1000000)},
        SIM,
        ("error", ["GB, more than the machine's", "track.n_bays = 1000000"]),
    ),
    "elements_per_bay 1e6": (
        "sizes",
        {"m.yaml": small(track__rail={"elements_per_bay": 1000000})},
        SIM,
        ("error", ["GB, more than the machine's", "track.rail.elements_per_bay = 1000000"]),
    ),
    # ---- inputs that cannot act
    "dip outside the wheel's path": (
        "inputs that cannot act",
        {"m.yaml": small(irregularity={"kind": "sinusoidal", "amplitude": 1.0e-3, "start": 100.0})},
        CHECK,
        ("error", ["irregularity.start = 100", "outside", "smooth rail"]),
    ),
    "profile outside the wheel's path": (
        "inputs that cannot act",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "50,0\n51,0.001\n52,0\n"},
        CHECK,
        ("error", ["irregularity.file", "zero", "smooth rail"]),
    ),
    "--set a bogie key without a bogie": (
        "inputs that cannot act",
        {"m.yaml": small()},
        CHECK + ["--set", "vehicle.bogie.primary_stiffness=2.0e6"],
        ("error", ["vehicle.bogie.primary_stiffness has no effect", "vehicle.wheels"]),
    ),
    "--set pad width with point pads": (
        "inputs that cannot act",
        {"m.yaml": small()},
        CHECK + ["--set", "track.pad.width=0.2"],
        ("error", ["track.pad.width has no effect", "point"]),
    ),
    "--set contact stiffness with Hertz": (
        "inputs that cannot act",
        {"m.yaml": small()},
        CHECK + ["--set", "wheel.contact_stiffness=1.0e9"],
        ("error", ["wheel.contact_stiffness has no effect", "hertz"]),
    ),
    "--set rtol with the exponential integrator": (
        "inputs that cannot act",
        {"m.yaml": small()},
        CHECK + ["--set", "solver.rtol=1.0e-4"],
        ("error", ["solver.rtol has no effect", "LSODA"]),
    ),
    "factor on a bogie key without a bogie": (
        "inputs that cannot act",
        {
            "c.yaml": study(
                factors__C__key="vehicle.bogie.primary_stiffness", factors__C__low=1.0e6, factors__C__high=2.0e6
            )
        },
        "run_models",
        ("error", ["factors.C.key = 'vehicle.bogie.primary_stiffness' has no effect", "exactly 0"]),
    ),
    "factor on the time step": (
        "inputs that cannot act",
        {"c.yaml": study(factors__C__key="solver.time_step", factors__C__low=2.5e-5, factors__C__high=5.0e-5)},
        "run_models",
        ("error", ["factors.C.key = 'solver.time_step'", "numerical setting"]),
    ),
    "factor on the steadiness tolerance": (
        "inputs that cannot act",
        {
            "c.yaml": study(
                factors__C__key="evaluation.steady_tolerance", factors__C__low=1.0e-3, factors__C__high=1.0e-2
            )
        },
        "run_models",
        ("error", ["evaluation.steady_tolerance", "numerical setting"]),
    ),
    "misspelt key in an explicit rail": (
        "inputs that cannot act",
        {"m.yaml": small(track__rail={"section": {**RAIL, "second_momnet": 3.5e-5}})},
        CHECK,
        ("error", ["second_momnet", "did you mean second_moment"]),
    ),
    "neutral axis above the rail": (
        "inputs that cannot act",
        {"m.yaml": small(track__rail={"section": {**RAIL, "second_moment": 3.5e-5, "neutral_axis_to_foot": 0.2}})},
        CHECK,
        ("error", ["neutral_axis_to_foot = 0.2", "height = 0.18"]),
    ),
    "rail second moment .inf": (
        "inputs that cannot act",
        {
            "m.yaml": "track:\n  rail:\n    section: {area: 8.0e-3, second_moment: .inf, height: 0.18, neutral_axis_to_foot: 0.08, mass_per_length: 65.0}\n"
        },
        CHECK,
        ("error", ["second_moment must be a finite number"]),
    ),
    "deeply nested list": (
        "model path",
        {"m.yaml": "track: " + "[" * 5000 + "]" * 5000 + "\n"},
        CHECK,
        ("error", ["nested too deeply"]),
    ),
    "profile found beside the model file": (
        "inputs that cannot act",
        {
            "sub/m.yaml": small(irregularity={"kind": "profile", "file": "p.csv"}),
            "sub/p.csv": "0,0\n2,0.0005\n4,0\n",
        },
        ["check", "{d}/sub/m.yaml"],
        ("ok", []),
    ),
}


def _with_raw(key: str, text: str) -> str:
    """The small model with dotted ``key`` set to the raw YAML ``text`` (``.nan``, a 400-digit integer...)."""
    import copy

    m = copy.deepcopy(SMALL)
    node = m
    *parents, leaf = key.split(".")
    for part in parents:
        node = node.setdefault(part, {})
    node[leaf] = "@@VALUE@@"
    return yaml.safe_dump(m, sort_keys=False).replace("'@@VALUE@@'", text).replace("@@VALUE@@", text)


#: the values every numeric key of the model is tried with (category "every key": grows with the keys)
EVERY_KEY_VALUES = {"NaN": ".nan", "inf": ".inf", "-inf": "-.inf", "a string": "abc", "400 digits": "9" * 400}


def every_key_cases() -> dict:
    from railtrack.model.spec import leaves

    return {
        f"{key} = {label}": ("every key", {"m.yaml": _with_raw(key, text)}, CHECK, ("error", [key]))
        for key, p in leaves()
        if p.kind in ("number", "integer")
        for label, text in EVERY_KEY_VALUES.items()
    }
