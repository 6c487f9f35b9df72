"""The package's layers import only downwards: physics never imports the study or the figures."""

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "src" / "railtrack"

#: layer -> the layers it may import (besides itself)
ALLOWED = {
    "errors": set(),
    "examples": {"errors"},  # the example model files (package data)
    "runtime": {"errors"},
    "model": {"errors"},
    "doe": {"errors"},
    "track": {"errors", "runtime", "model"},
    "dynamics": {"errors", "runtime", "model", "track"},
    "io": {"errors", "runtime", "model", "track", "dynamics"},
    "plotting": {"errors", "runtime", "model", "track", "dynamics", "io", "doe"},
    "study": {"errors", "runtime", "model", "track", "dynamics", "io", "doe"},
}


def _layer(path: Path) -> str:
    rel = path.relative_to(PKG)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _imported_layers(path: Path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):  # module level and inside functions alike
        names = []
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names if node.module == "railtrack"]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        for name in names:
            parts = name.split(".")
            if parts[0] == "railtrack" and len(parts) > 1 and not parts[1].startswith("__"):
                yield ".".join(parts[1:3]), node.lineno


MODULES = sorted(p for p in PKG.rglob("*.py") if _layer(p) in ALLOWED)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(PKG).as_posix())
def test_module_imports_only_lower_layers(path):
    layer = _layer(path)
    bad = [
        f"line {line}: railtrack.{other}"
        for other, line in _imported_layers(path)
        if other.split(".")[0] not in ALLOWED[layer] | {layer}
    ]
    assert not bad, f"{path.relative_to(PKG)} ({layer}) imports a layer above it: {bad}"


def test_every_layer_is_known():
    layers = {_layer(p) for p in PKG.rglob("*.py")} - {"__init__", "__main__", "cli"}
    assert layers <= set(ALLOWED), f"new layer without import rule: {layers - set(ALLOWED)}"


def test_the_front_door_names_the_library_functions_and_stays_cheap():
    """railtrack.simulate / read_model / write_run / maxima are the package's own functions, loaded on use."""
    import subprocess
    import sys

    import railtrack
    from railtrack.dynamics.run import simulate
    from railtrack.dynamics.stresses import maxima
    from railtrack.io.modelfile import read_model
    from railtrack.io.netcdf import write_run

    assert (railtrack.simulate, railtrack.read_model, railtrack.write_run, railtrack.maxima) == (
        simulate,
        read_model,
        write_run,
        maxima,
    )
    assert set(railtrack.__all__) <= set(dir(railtrack))
    code = "import sys, railtrack; print(sorted(m for m in ('numpy', 'scipy', 'xarray') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
