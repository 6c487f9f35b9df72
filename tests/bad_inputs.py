"""Bad inputs a hostile user tries, each with the message it must get (shared by the tests and
``benchmarks/bench_bad_inputs.py``, which counts the outcomes of any railtrack installation).

A case is ``(category, files, argv, expect)``: ``files`` {name: text or bytes} written to a
scratch folder, ``argv`` the ``railtrack`` arguments (``{d}`` = that folder), ``expect`` either
``("error", [words in the message])`` (exit code 2, no traceback), ``("warn", [words in the warning])``
(exit code 0, the words on stderr; :mod:`bad_warnings`) or ``("ok", [])``. Study-level
cases (``argv`` a callable name) call :mod:`railtrack.study.models` (or :mod:`railtrack.study.speed_sweep`) with the config file instead.
"""

from __future__ import annotations

import yaml
from small_models import CHECK, RAIL, SIM, SMALL, small, study  # noqa: F401  (SMALL: re-exported for other tests)

_BOMB = (
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    + "".join(f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi"))
    + "track: {n_bays: 12}\n"
)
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
        {"c.yaml": study(factors__B__key="track.pad.stiffness", factors__B__low=1.0e8, factors__B__high=2.0e8)},
        "factors",
        ("error", ["factors.B.key", "track.pad.stiffness", "factor A"]),
    ),
    # ---- speed sweep
    "repeated sweep speed": (
        "sweep speeds",
        {"c.yaml": study(speed_sweep__speeds_kmh=[50, 100, 50])},
        "speeds",
        ("error", ["speed_sweep.speeds_kmh", "50"]),
    ),
    "near-repeated sweep speed": (
        "sweep speeds",
        {"c.yaml": study(speed_sweep__speeds_kmh=[50, 100, 100.000001])},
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
    # ---- workflow options the jobs would refuse, stopped when the config is read (railtrack.study.config_checks)
    "solver_check step 1e-12 s": (
        "late workflow options",
        {"c.yaml": study(solver_check={"time_step": 1.0e-12})},
        "late_options",
        ("error", ["solver_check.time_step = 1e-12 s", "memory", "allowed"]),
    ),
    "followup grid 100000": (
        "late workflow options",
        {"c.yaml": study(followup={"grid": 100000})},
        "late_options",
        ("error", ["followup.grid = 100000", "allowed for 3 factors: 3 .. 170"]),
    ),
    "speed sweep cap 1 s": (
        "late workflow options",
        {"c.yaml": study(speed_sweep__max_time_step=1.0)},
        "late_options",
        ("error", ["speed_sweep.max_time_step = 1 s", "contact", "allowed: at most"]),
    ),
    "study profile missing": (
        "late workflow options",
        {"c.yaml": study(base_model={"irregularity": {"kind": "profile", "file": "{d}/missing.csv"}})},
        "late_options",
        ("error", ["base_model.irregularity.file", "missing.csv", "does not exist", "allowed: a CSV file"]),
    ),
    "study profile a directory": (
        "late workflow options",
        {"c.yaml": study(base_model={"irregularity": {"kind": "profile", "file": "/"}})},
        "late_options",
        ("error", ["base_model.irregularity.file", "directory"]),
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


from bad_run_files import RUN_FILE_CASES, every_key_cases  # noqa: E402
from bad_warnings import WARNING_CASES  # noqa: E402

CASES.update(RUN_FILE_CASES)
CASES.update(WARNING_CASES)
CASES.update(every_key_cases())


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


def late_options_check(path):
    """What the workflow does with the opt-in targets' options once the config is read (common.smk)."""
    from railtrack.io.studyconfig import load_study_config
    from railtrack.study import config_checks, models
    from railtrack.study.config_keys import with_defaults

    config = with_defaults(load_study_config([path]))
    config_checks.check_profile(config)
    config_checks.check_late_options(config, models.run_models(config))


STUDY_CALLS = {
    "config_file": config_file_check,
    "factors": factors_check,
    "speeds": speeds_check,
    "run_models": run_models_check,
    "late_options": late_options_check,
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
