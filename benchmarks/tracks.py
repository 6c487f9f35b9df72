"""Track settings shared by the benchmarks (imported by the bench_*.py scripts beside it)."""


def centre_point_settings(n_bays, max_frequency=None):
    """Dotted model settings that stretch config/models/centre_point.yaml to ``n_bays``.

    Wheel path bays 2..n-3 (so the steps grow with the track) and an 11-sleeper zone in the middle;
    with ``max_frequency`` [Hz] also a fixed mode band and the quasi-steady start (the default's
    16-bay load ramp does not fit 25 bays; the start does not change the cost per step).
    """
    c = n_bays // 2
    settings = {
        "track.n_bays": n_bays,
        "wheel.entry_bay": 2,
        "wheel.exit_bay": n_bays - 3,
        "evaluation.first_sleeper": c - 5,
        "evaluation.last_sleeper": c + 5,
    }
    if max_frequency is not None:
        settings |= {"solver.max_frequency": max_frequency, "solver.start": "moving"}
    return settings
