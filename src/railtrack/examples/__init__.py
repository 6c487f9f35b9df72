"""Example model files shipped with the package (``railtrack example --list``; in a checkout also as
``config/models/``, a link to this folder).

- ``centre_point``: the paper's centre-point track (every factor at coded level 0) under the 2M62 wheel;
- ``m62_bogie``: the same track under one three-axle 2M62 bogie on its primary suspension;
- ``wheel_flat``: a 60 mm wheel flat, Hertz contact with loss of contact;
- ``random_irregularity``: a random vertical rail profile (German high-disturbance spectrum).

An empty model file ``{}`` is not the centre point: it is the model keys' defaults (``railtrack describe``),
which differ from ``centre_point`` in the rail (R65 rather than midway between R65 and R75) and the mode band.
"""

from __future__ import annotations

from importlib import resources

from railtrack.errors import ModelError


def names() -> list[str]:
    """The example models, by name."""
    return sorted(p.name.removesuffix(".yaml") for p in resources.files(__name__).iterdir() if p.name.endswith(".yaml"))


def text(name: str) -> str:
    """The YAML text of the example ``name`` (with its comments)."""
    if name not in names():
        raise ModelError(f"no example model {name!r}; the examples are: {', '.join(names())}")
    return resources.files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8")


def summary(name: str) -> str:
    """The first comment line of the example: what it models."""
    first = text(name).splitlines()[0]
    return first.lstrip("# ").strip()
