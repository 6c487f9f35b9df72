"""YAML model files: one track model with its load case and solver settings (SI units)."""

from __future__ import annotations

from pathlib import Path

import yaml

from .atomic import write_text
from .errors import ModelError
from .parameters import validate_model


def load_model(path) -> dict:
    """Read and validate a YAML model file; errors name the file and the key."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ModelError(f"model file {path} does not exist") from None
    except yaml.YAMLError as exc:
        raise ModelError(f"model file {path} is not valid YAML: {exc}") from None
    try:
        return validate_model(data)
    except ModelError as exc:
        raise ModelError(f"{path}: {exc}") from None


def dump_model(model: dict, path) -> Path:
    """Write a model to YAML atomically."""
    text = "# railtrack model file (SI units; see `railtrack describe`)\n" + yaml.safe_dump(model, sort_keys=False)
    return write_text(text, path)
