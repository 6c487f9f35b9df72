"""YAML model files: one track model with its load case and solver settings (SI units).

Model files are read strictly: a repeated key, a document expanding to more than :data:`MAX_NODES`
values through its aliases (a "billion laughs" alias bomb), a file larger than :data:`MAX_BYTES`, a binary file, a
directory or an empty file are refused with a message. Numbers follow the YAML 1.2
float rule (``1e8`` and ``4.0e6`` are numbers, as in YAML 1.2; YAML 1.1 reads them as
strings).
"""

from __future__ import annotations

import copy
from pathlib import Path

import yaml

from railtrack.errors import ModelError
from railtrack.io.atomic import write_text
from railtrack.io.yaml12 import Yaml12Loader
from railtrack.model.files import read_text_file
from railtrack.model.inert import warn_inert_file_keys
from railtrack.model.parameters import set_value
from railtrack.model.typed import Model, parse_model

#: largest model or config file read [bytes]; real model files are a few kB
MAX_BYTES = 1_000_000
#: most values a document may expand to through its aliases (*name repeats a whole subtree: a 1 kB
#: "billion laughs" file expands to 10^9 values); real model files have a few hundred
MAX_NODES = 100_000


def _expanded_size(node, memo) -> int:
    """Number of values ``node`` stands for with every alias expanded (memoised per node)."""
    key = id(node)
    if key in memo:
        if memo[key] is None:
            raise yaml.YAMLError("a recursive alias (an anchor used inside itself): refused")
        return memo[key]
    memo[key] = None
    if isinstance(node, yaml.SequenceNode):
        size = 1 + sum(_expanded_size(n, memo) for n in node.value)
    elif isinstance(node, yaml.MappingNode):
        size = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    else:
        size = 1
    memo[key] = size
    return size


class StrictLoader(Yaml12Loader):
    """Safe YAML loader refusing repeated keys and alias bombs (expanded size), with YAML 1.2 exponent floats."""

    def construct_document(self, node):
        size = _expanded_size(node, {})
        if size > MAX_NODES:
            raise yaml.YAMLError(
                f"the document expands to {size:.3g} values through its aliases (at most {MAX_NODES} "
                "allowed): refused, an alias bomb"
            )
        return super().construct_document(node)

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                continue  # SafeLoader reports unhashable keys itself
            if key in seen:
                raise yaml.YAMLError(
                    f"key {key!r} is repeated (lines {seen[key] + 1} and {key_node.start_mark.line + 1}); "
                    "YAML would silently keep the last one"
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


StrictLoader.add_constructor("tag:yaml.org,2002:map", StrictLoader.construct_yaml_map)


def parse_yaml(text: str, what: str):
    """Parse YAML text strictly; a ModelError names ``what`` (a file, a --set value)."""
    try:
        return yaml.load(text, Loader=StrictLoader)
    except yaml.YAMLError as exc:
        raise ModelError(f"{what} is not valid YAML: {exc}") from None
    except RecursionError:  # PyYAML composes nested collections recursively
        raise ModelError(f"{what} is nested too deeply (lists or mappings inside each other); refused") from None


def read_yaml(path, what: str = "file"):
    """Read a YAML file strictly: a regular, readable, text file of at most MAX_BYTES, no repeated keys."""
    return _read_yaml_text(path, what)[1]


def _read_yaml_text(path, what: str):
    """(text, data) of a YAML file read as :func:`read_yaml` does."""
    label = f"{what} {Path(path)}"
    text = read_text_file(path, label, MAX_BYTES, "YAML file")
    if "\x00" in text:
        raise ModelError(f"{label} is not a text file (it holds NUL bytes)")
    return text, parse_yaml(text, label)


def read_model(path, overrides=()) -> Model:
    """Read a YAML model file, apply ``overrides`` [(dotted key, value), ...], then parse and validate
    it once into the typed :class:`~railtrack.model.typed.Model`. Keys the file sets that the model's own
    options ignore are warned about by name (:func:`railtrack.model.inert.warn_inert_file_keys`; in a file
    railtrack wrote, which holds every key, only those set away from their default).

    A relative ``irregularity.file`` is taken relative to the model file's directory (the profile is
    read when the model is parsed). An empty file (or one holding only comments) is refused: write ``{}`` to run the
    default model on purpose. Errors name the file, the key and, where the bad value came from
    ``overrides``, the override.
    """
    text, data = _read_yaml_text(path, "model file")
    if data is None:
        raise ModelError(f"model file {path} is empty; write {{}} in it to run the default model on purpose")
    irr = data.get("irregularity") if isinstance(data, dict) else None
    if isinstance(irr, dict) and isinstance(irr.get("file"), str):  # a profile file relative to the model file
        irr["file"] = str(Path(path).parent / Path(irr["file"]).expanduser())  # an absolute one stays as it is
    written = copy.deepcopy(data)  # the file's own keys, before the overrides
    for key, value in overrides:
        data = set_value(data, key, value)
    try:
        model = parse_model(data)
    except ModelError as exc:
        # a bad value that came from an override is the override's fault, not the file's: say so
        blamed = [f"{key}={value!r}" for key, value in overrides if key in str(exc)]
        where = f"{path} with the override {', '.join(blamed)}" if blamed else f"{path}"
        raise ModelError(f"{where}: {exc}") from None
    # keys the file sets that the model's options ignore: a warning (an override on one is refused, cli.py)
    warn_inert_file_keys(model, written, f"model file {path}", only_changed=text.startswith(MODEL_HEADER))
    return model


def load_model(path, overrides=()) -> dict:
    """:func:`read_model` as the complete plain mapping (defaults filled; see :func:`railtrack.model.parameters.validate_model`)."""
    return read_model(path, overrides).to_dict()


#: first line of a model file written by railtrack (how :mod:`railtrack.io.verify` knows a run's intended model)
MODEL_HEADER = "# railtrack model file (SI units; see `railtrack describe`)"


def dump_model(model: dict, path) -> Path:
    """Write a model to YAML atomically. A relative ``irregularity.file`` (relative to the working
    directory of the run) is written as an absolute path, so that :func:`read_model`, which takes it
    relative to the model file, finds the same profile."""
    irr = model.get("irregularity") or {}
    if isinstance(irr.get("file"), str) and not Path(irr["file"]).is_absolute():
        model = {**model, "irregularity": {**irr, "file": str(Path(irr["file"]).resolve())}}
    text = MODEL_HEADER + "\n" + yaml.safe_dump(model, sort_keys=False)
    return write_text(text, path)
