"""A study configuration as Snakemake gets it (configfiles, then ``--config``), read with railtrack's one
YAML rule (:mod:`railtrack.io.yaml12`) instead of Snakemake's YAML 1.1 loader, and its keys checked
against the JSON schema with a "did you mean" for a misspelt key.
"""

from __future__ import annotations

import copy
import difflib
from pathlib import Path

from railtrack.errors import ModelError
from railtrack.io.modelfile import read_yaml
from railtrack.io.yaml12 import resolve_strings


def deep_update(base: dict, extra: dict) -> dict:
    """Merge ``extra`` into ``base`` (nested mappings key by key, as Snakemake merges configfiles); returns ``base``."""
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            deep_update(base[key], value)
        else:
            base[key] = copy.deepcopy(value)
    return base


def _profile_relative_to(config: dict, folder) -> None:
    """Make a relative ``base_model.irregularity.file`` absolute, relative to ``folder`` (as a model file's is
    relative to the model file): the runs' models, their ``rNN.yaml`` and the check of their run files then
    name the same file whatever directory reads them."""
    base = config.get("base_model")
    irr = base.get("irregularity") if isinstance(base, dict) else None
    if isinstance(irr, dict) and isinstance(irr.get("file"), str) and irr["file"]:
        irr["file"] = str((Path(folder) / Path(irr["file"]).expanduser()).absolute())  # an absolute one stays


def read_config_file(path) -> dict:
    """One study config file, strictly (repeated keys refused) and with the YAML 1.2 numbers; a relative
    profile path (``base_model.irregularity.file``) is taken relative to the file."""
    data = read_yaml(path, "config file")
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ModelError(f"config file {path}: a mapping of config keys is expected, not {type(data).__name__}")
    _profile_relative_to(data, Path(path).parent)
    return data


def load_study_config(configfiles, overrides=None) -> dict:
    """The configfiles merged in order, then the ``--config`` overrides (their string leaves read as YAML 1.2;
    a relative profile path there relative to the working directory)."""
    config: dict = {}
    for path in configfiles:
        deep_update(config, read_config_file(path))
    if overrides:
        extra = resolve_strings(dict(overrides))
        _profile_relative_to(extra, Path.cwd())
        deep_update(config, extra)
    return config


def check_keys(config: dict, schema: dict, where: str = "") -> None:
    """Refuse a key the schema does not allow (``additionalProperties: false``), naming the closest allowed one;
    the schema's JSON-schema validation then checks the values."""
    if not isinstance(config, dict):
        return
    allowed = schema.get("properties", {})
    extra = schema.get("additionalProperties", True)
    for key, value in config.items():
        name = f"{where}{key}"
        if key in allowed:
            check_keys(value, allowed[key], f"{name}.")
        elif isinstance(extra, dict):  # e.g. the factors by letter, each with its own keys
            check_keys(value, extra, f"{name}.")
        elif extra is False:
            close = difflib.get_close_matches(str(key), list(allowed), n=1, cutoff=0.6)
            hint = f"; did you mean {where}{close[0]}?" if close else ""
            raise ModelError(f"config key {name} is not known{hint} (allowed here: {', '.join(allowed)})")
