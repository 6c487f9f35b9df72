"""Bad inputs a hostile user tries, each with the message it must get (shared by the tests and
``benchmarks/bench_bad_inputs.py``, which counts the outcomes of any railtrack installation).

A case is ``(category, files, argv, expect)``: ``files`` {name: text or bytes} written to a
scratch folder, ``argv`` the ``railtrack`` arguments (``{d}`` = that folder), ``expect`` either
``("error", [words in the message])`` (exit code 2, no traceback) or ``("ok", [])``. Study-level
cases (``argv`` a callable name) call :mod:`railtrack.study.models` (or :mod:`railtrack.study.speed_sweep`) with the config file instead.
"""

from __future__ import annotations

import yaml

SMALL = {
    "track": {"n_bays": 12, "pad": {"stiffness": 1.5e8}},
    "wheel": {"entry_bay": 2, "exit_bay": 10},
    "solver": {"n_modes": 30, "start": "rest"},  # a short track: no room for the default 16-bay load ramp
    "evaluation": {"first_sleeper": 4, "last_sleeper": 9},
}


def small(**changes) -> str:
    """The small model as YAML text with dotted-key changes."""
    import copy

    m = copy.deepcopy(SMALL)
    for key, value in changes.items():
        node = m
        parts = key.split("__")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return yaml.safe_dump(m, sort_keys=False)


SIM = ["simulate", "{d}/m.yaml", "-o", "{d}/out.nc", "-q"]
#: an explicit R65-like rail without its second moment (the cases add it, misspelt or not)
_RAIL = {"mass_per_length": 64.7, "area": 8.25e-3, "height": 0.18, "neutral_axis_to_foot": 0.081}
CHECK = ["check", "{d}/m.yaml"]
_BOMB = (
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    + "".join(f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi"))
    + "track: {n_bays: 12}\n"
)
_STUDY = {
    "design": {"generators": ["C=AB"], "center_points": 0},
    "factors": {
        "A": {"name": "k_pad", "key": "track.pad.stiffness", "low": 1.0e8, "high": 3.0e8},
        "B": {"name": "c_pad", "key": "track.pad.damping", "low": 2.0e4, "high": 6.0e4},
        "C": {"name": "S", "key": "track.sleeper_spacing", "low": 0.42, "high": 0.58},
    },
    "speed_sweep": {"speeds_kmh": [50, 100], "points": ["centre"]},
}


def _study(**changes) -> str:
    import copy

    c = copy.deepcopy(_STUDY)
    for key, value in changes.items():
        node = c
        parts = key.split("__")
        for p in parts[:-1]:
            node = node[p]
        node[parts[-1]] = value
    return yaml.safe_dump(c, sort_keys=False)


_DUP_LETTER = (
    "design: {generators: ['C=AB'], center_points: 0}\nfactors:\n"
    "  A: {name: k_pad, key: track.pad.stiffness, low: 1.0e+8, high: 3.0e+8}\n"
    "  B: {name: c_pad, key: track.pad.damping, low: 2.0e+4, high: 6.0e+4}\n"
    "  A: {name: S, key: track.sleeper_spacing, low: 0.42, high: 0.58}\n"
)

CASES = {
    # ---- irregularity profile CSV
    "profile NaN": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "0,0\n1,nan\n20,0\n"},
        SIM,
        ("error", ["irregularity.file", "line 2", "finite"]),
    ),
    "profile inf": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "0,0\n1,inf\n20,0\n"},
        SIM,
        ("error", ["irregularity.file", "finite"]),
    ),
    "profile not increasing": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "0,0\n1,0\n1,0\n"},
        SIM,
        ("error", ["irregularity.file", "increasing"]),
    ),
    "profile one column": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "0\n1\n"},
        SIM,
        ("error", ["irregularity.file", "two columns"]),
    ),
    "profile is a directory": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}"})},
        SIM,
        ("error", ["irregularity.file", "directory"]),
    ),
    "profile binary": (
        "profile CSV",
        {
            "m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}),
            "p.csv": b"\x89PNG\r\n\x1a\n\xff\xfe\x00",
        },
        SIM,
        ("error", ["irregularity.file", "text"]),
    ),
    "profile secret not echoed": (
        "profile CSV",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "password=hunter2\n"},
        SIM,
        ("error", ["irregularity.file", "line 1", "!hunter2"]),
    ),
    # ---- repeated keys
    "repeated model key": (
        "repeated keys",
        {"m.yaml": "track:\n  n_bays: 12\n  n_bays: 14\n"},
        CHECK,
        ("error", ["n_bays", "repeated", "lines 2 and 3"]),
    ),
    "repeated section": (
        "repeated keys",
        {"m.yaml": "wheel: {speed: 20.0}\nwheel: {mass: 1000.0}\n"},
        CHECK,
        ("error", ["wheel", "repeated"]),
    ),
    "repeated factor letter": ("repeated keys", {"c.yaml": _DUP_LETTER}, "config_file", ("error", ["'A'", "repeated"])),
    # ---- factors
    "two factors one key": (
        "factors on one key",
        {"c.yaml": _study(factors__B__key="track.pad.stiffness", factors__B__low=1.0e8, factors__B__high=2.0e8)},
        "factors",
        ("error", ["factors.B.key", "track.pad.stiffness", "factor A"]),
    ),
    # ---- speed sweep
    "repeated sweep speed": (
        "sweep speeds",
        {"c.yaml": _study(speed_sweep__speeds_kmh=[50, 100, 50])},
        "speeds",
        ("error", ["speed_sweep.speeds_kmh", "50"]),
    ),
    "near-repeated sweep speed": (
        "sweep speeds",
        {"c.yaml": _study(speed_sweep__speeds_kmh=[50, 100, 100.000001])},
        "speeds",
        ("error", ["speed_sweep.speeds_kmh", "100"]),
    ),
    # ---- evaluated zone
    "first == last sleeper": (
        "zone",
        {"m.yaml": small(evaluation={"first_sleeper": 6, "last_sleeper": 6})},
        SIM,
        ("error", ["evaluation.first_sleeper", "evaluation.last_sleeper", "6"]),
    ),
    # ---- conditioning
    "pad stiffness 1e30": (
        "singular stiffness",
        {"m.yaml": small(track__pad__stiffness=1.0e30)},
        SIM,
        ("error", ["track.pad.stiffness", "1e+30", "singular"]),
    ),
    "ballast stiffness 1e30": (
        "singular stiffness",
        {"m.yaml": small(track__ballast={"stiffness_end": 1.0e30})},
        SIM,
        ("error", ["track.ballast.stiffness_end", "singular"]),
    ),
    # ---- speed and step
    "speed 1e5 m/s": ("speed and step", {"m.yaml": small(wheel__speed=1.0e5)}, SIM, ("error", ["wheel.speed", "200"])),
    "time_step 1 s": (
        "speed and step",
        {"m.yaml": small(solver__time_step=1.0)},
        SIM,
        ("error", ["solver.time_step", "rail element"]),
    ),
    "step longer than a bay": (
        "speed and step",
        {"m.yaml": small(solver__time_step=0.02)},
        SIM,
        ("error", ["solver.time_step", "rail element"]),
    ),
    # ---- --set
    "--set into a value": (
        "--set",
        {"m.yaml": small()},
        SIM + ["--set", "track.pad.stiffness.x=1"],
        ("error", ["track.pad.stiffness.x", "not a model key"]),
    ),
    "--set YAML error": (
        "--set",
        {"m.yaml": small()},
        SIM + ["--set", "wheel.speed=[1, 2"],
        ("error", ["--set", "wheel.speed", "YAML"]),
    ),
    "--set empty key": ("--set", {"m.yaml": small()}, SIM + ["--set", "track..n_bays=3"], ("error", ["track..n_bays"])),
    "--set misspelt key": (
        "--set",
        {"m.yaml": small()},
        SIM + ["--set", "wheel.sped=20"],
        ("error", ["wheel.sped", "did you mean wheel.speed"]),
    ),
    "--set moves the zone": (
        "--set",
        {"m.yaml": small()},
        CHECK + ["--set", "evaluation.first_sleeper=3", "--set", "wheel.entry_bay=1"],
        ("ok", []),
    ),
    "--set 1e8": ("numbers 1e8", {"m.yaml": small()}, CHECK + ["--set", "track.pad.stiffness=1e8"], ("ok", [])),
    # ---- model file itself
    "model is a directory": ("model path", {}, ["check", "{d}"], ("error", ["is a directory"])),
    "model is binary": (
        "model path",
        {"m.yaml": b"\x7fELF\x02\x01\x01\x00\xff\xfe\xfd"},
        CHECK,
        ("error", ["model file", "text"]),
    ),
    "model is a device": ("model path", {}, ["check", "/dev/zero"], ("error", ["/dev/zero", "regular"])),
    "alias bomb": ("alias bomb", {"m.yaml": _BOMB}, CHECK, ("error", ["aliases", "alias bomb"])),
    "empty model file": ("empty model", {"m.yaml": ""}, SIM, ("error", ["empty", "{}"])),
    "comments only": ("empty model", {"m.yaml": "# nothing here\n"}, SIM, ("error", ["empty"])),
    "explicit {} runs the defaults": ("empty model", {"m.yaml": "{}\n"}, CHECK, ("ok", [])),
    # YAML 1.1 read 1:30 as the base-60 integer 90; railtrack.io.yaml12 (YAML 1.2) keeps it a string, refused
    "base-60 mass": (
        "yaml 1.1 scalars",
        {"m.yaml": "wheel:\n  mass: 1:30\n"},
        CHECK,
        ("error", ["wheel.mass", "1:30"]),
    ),
    # ---- check = simulate's validation
    "check: more modes than DOFs": (
        "check parity",
        {
            "m.yaml": small(
                track__n_bays=3,
                wheel__entry_bay=0.5,
                wheel__exit_bay=3,
                evaluation={"first_sleeper": 2, "last_sleeper": 3},
                solver__n_modes=5000,
            )
        },
        CHECK,
        ("error", ["solver.n_modes", "5000"]),
    ),
    "check: max_frequency below first mode": (
        "check parity",
        {"m.yaml": small(solver__max_frequency=1.0)},
        CHECK,
        ("error", ["solver.max_frequency", "lowest"]),
    ),
    "check: missing profile": (
        "check parity",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/nope.csv"})},
        CHECK,
        ("error", ["irregularity.file", "does not exist"]),
    ),
    "check: unstable step": (
        "check parity",
        {
            "m.yaml": small(
                wheel__contact="linear", wheel__contact_stiffness=1.0e10, solver__time_step=1.0e-3, solver__n_modes=80
            )
        },
        CHECK,
        ("error", ["solver.time_step", "stability limit"]),
    ),
    # ---- numbers
    "1e8 in a model file": (
        "numbers 1e8",
        {"m.yaml": "track:\n  pad:\n    stiffness: 1e8\n  ballast:\n    stiffness_end: 6.0e7\n"},
        CHECK,
        ("ok", []),
    ),
    # ---- outputs
    "-o onto the model": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "{d}/m.yaml"],
        ("error", ["input file", "m.yaml"]),
    ),
    "-o onto the profile": (
        "outputs",
        {"m.yaml": small(irregularity={"kind": "profile", "file": "{d}/p.csv"}), "p.csv": "0,0\n1,0.001\n20,0\n"},
        ["simulate", "{d}/m.yaml", "-o", "{d}/p.csv"],
        ("error", ["input file", "p.csv"]),
    ),
    "-o onto a device": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "/dev/null"],
        ("error", ["/dev/null", "regular file"]),
    ),
    "-o onto a directory": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "{d}"],
        ("error", ["directory"]),
    ),
    "-o parent is a file": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "{d}/m.yaml/out.nc"],
        ("error", ["is a file, not a directory"]),
    ),
    "-o unwritable location": (
        "outputs",
        {"m.yaml": small()},
        ["simulate", "{d}/m.yaml", "-o", "/proc/railtrack-out.nc"],
        ("error", ["cannot be written", "/proc"]),
    ),
    # ---- solver regimes the numerical guards refuse
    "linear contact 1e10 at 1e-3 s": (
        "numerical guards",
        {
            "m.yaml": small(
                wheel__contact="linear", wheel__contact_stiffness=1.0e10, solver__time_step=1.0e-3, solver__n_modes=80
            )
        },
        SIM,
        ("error", ["solver.time_step", "stability limit"]),
    ),
    "Hertz 1e12 at 1e-3 s": (
        "numerical guards",
        {"m.yaml": small(wheel__hertz_constant=1.0e12, solver__time_step=1.0e-3, solver__n_modes=80)},
        SIM,
        ("error", ["solver.time_step", "stability limit"]),
    ),
    "1 kg wheel": ("numerical guards", {"m.yaml": small(wheel__mass=1.0)}, SIM, ("error", ["wheel.mass", "unstable"])),
    "stiff contact beyond the kept modes": (
        "numerical guards",
        {"m.yaml": small(wheel__contact="linear", wheel__contact_stiffness=1.0e10, solver__time_step=1.0e-5)},
        SIM,
        ("error", ["unstable", "solver.n_modes = 30"]),
    ),
    "LSODA rtol 10": (
        "numerical guards",
        {"m.yaml": small(solver__integrator="lsoda", solver__rtol=10.0)},
        SIM,
        ("error", ["solver.rtol", "0.001", "10"]),
    ),
    "sleeper spacing 100 m": (
        "numerical guards",
        {"m.yaml": small(track__sleeper_spacing=100.0, solver__time_step=2.0e-2)},
        SIM,
        ("error", ["static wheel displacement", "rail height"]),
    ),
}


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

CASES.update(
    {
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
                "c.yaml": _study(
                    factors__C__key="vehicle.bogie.primary_stiffness", factors__C__low=1.0e6, factors__C__high=2.0e6
                )
            },
            "run_models",
            ("error", ["factors.C.key = 'vehicle.bogie.primary_stiffness' has no effect", "exactly 0"]),
        ),
        "factor on the time step": (
            "inputs that cannot act",
            {"c.yaml": _study(factors__C__key="solver.time_step", factors__C__low=2.5e-5, factors__C__high=5.0e-5)},
            "run_models",
            ("error", ["factors.C.key = 'solver.time_step'", "numerical setting"]),
        ),
        "factor on the steadiness tolerance": (
            "inputs that cannot act",
            {
                "c.yaml": _study(
                    factors__C__key="evaluation.steady_tolerance", factors__C__low=1.0e-3, factors__C__high=1.0e-2
                )
            },
            "run_models",
            ("error", ["evaluation.steady_tolerance", "numerical setting"]),
        ),
        "misspelt key in an explicit rail": (
            "inputs that cannot act",
            {"m.yaml": small(track__rail={"section": {**_RAIL, "second_momnet": 3.5e-5}})},
            CHECK,
            ("error", ["second_momnet", "did you mean second_moment"]),
        ),
        "neutral axis above the rail": (
            "inputs that cannot act",
            {"m.yaml": small(track__rail={"section": {**_RAIL, "second_moment": 3.5e-5, "neutral_axis_to_foot": 0.2}})},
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
)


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


def _every_key_cases() -> dict:
    from railtrack.model.spec import leaves

    return {
        f"{key} = {label}": ("every key", {"m.yaml": _with_raw(key, text)}, CHECK, ("error", [key]))
        for key, p in leaves()
        if p.kind in ("number", "integer")
        for label, text in EVERY_KEY_VALUES.items()
    }


CASES.update(_every_key_cases())


def config_file_check(path):
    """What the workflow does with a config file: the strict re-read (if any), then the factor checks."""
    from railtrack.study import models

    models.check_config_file(path)
    models.check_factors(yaml.safe_load(open(path))["factors"])  # Snakemake's loader keeps the last key


def factors_check(path):
    from railtrack.study import models

    models.check_factors(yaml.safe_load(open(path))["factors"])


def speeds_check(path):
    from railtrack.study import speed_sweep

    speed_sweep.speed_runs(yaml.safe_load(open(path)))


def run_models_check(path):
    """What the workflow does at parse time with a study config: one validated model per run."""
    from railtrack.study import models

    models.run_models(yaml.safe_load(open(path)))


STUDY_CALLS = {
    "config_file": config_file_check,
    "factors": factors_check,
    "speeds": speeds_check,
    "run_models": run_models_check,
}


def materialise(case, folder):
    """Write a case's files into ``folder``; return (argv or callable, expect)."""
    _, files, argv, expect = CASES[case]
    for name, content in files.items():
        p = folder / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if callable(content):
            content(p)  # a run file, a model record, a FIFO
        elif isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content.replace("{d}", str(folder)))
    if isinstance(argv, str):
        return STUDY_CALLS[argv], [str(folder / "c.yaml")], expect
    return None, [a.replace("{d}", str(folder)) for a in argv], expect


def snapshot(folder) -> dict:
    """Every regular file under ``folder`` with its bytes (to check that a case lost nothing)."""
    from pathlib import Path

    return {str(p.relative_to(folder)): p.read_bytes() for p in Path(folder).rglob("*") if p.is_file()}


def words_ok(message: str, words) -> bool:
    """All words present ('!word': absent)."""
    return all((w[1:] not in message) if w.startswith("!") else (w in message) for w in words)
