"""The one YAML rule for numbers of railtrack: YAML 1.2 (core schema) for model files, study configs and
``--config``/``--set`` overrides alike.

PyYAML implements YAML 1.1, whose implicit types surprise: ``2.5e8`` is a string (1.1 wants a dot and a
signed exponent), ``1:30`` is the sexagesimal integer 90, ``010`` is octal 8, ``yes``/``no``/``on``/``off``
are booleans and ``2001-12-14`` is a date. YAML 1.2's core schema reads ``2.5e8`` and ``1e8`` as floats,
``010`` as 10, ``0o10`` as 8 and ``0x10`` as 16, and leaves ``1:30``, ``yes`` and dates as strings. A
string that a user meant as a number is then refused by the schema with the key, not silently misread.

:class:`Yaml12Loader` is a ``yaml.SafeLoader`` with exactly the core schema's resolvers; the strict loader
of :mod:`railtrack.io.modelfile` (repeated keys, alias bombs) builds on it, and :func:`resolve_scalar`
applies the same rule to a value that arrived as text (a ``--config`` entry).
"""

from __future__ import annotations

import re

import yaml

#: YAML 1.2 core schema: tag -> (regex, first characters)
_CORE = {
    "tag:yaml.org,2002:null": (r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    "tag:yaml.org,2002:bool": (r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
    "tag:yaml.org,2002:int": (r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", list("-+0123456789")),
    "tag:yaml.org,2002:float": (
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        list("-+.0123456789"),
    ),
}
_PATTERNS = {tag: re.compile(regex) for tag, (regex, _) in _CORE.items()}


class Yaml12Loader(yaml.SafeLoader):
    """Safe YAML loader with the YAML 1.2 core schema's implicit types (module docstring)."""

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node)
        if text.startswith("0o"):
            return int(text[2:], 8)
        if text.startswith("0x"):
            return int(text[2:], 16)
        return int(text, 10)  # 010 is ten, not octal eight

    def construct_yaml_bool(self, node):
        return self.construct_scalar(node) in ("true", "True", "TRUE")


# only the core schema's resolvers (merge keys << kept); no YAML 1.1 booleans, sexagesimals or timestamps
Yaml12Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag == "tag:yaml.org,2002:merge"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
for _tag, (_regex, _first) in _CORE.items():
    Yaml12Loader.add_implicit_resolver(_tag, _PATTERNS[_tag], _first)
Yaml12Loader.add_constructor("tag:yaml.org,2002:int", Yaml12Loader.construct_yaml_int)
Yaml12Loader.add_constructor("tag:yaml.org,2002:bool", Yaml12Loader.construct_yaml_bool)


def loads(text: str):
    """Parse YAML text with the YAML 1.2 rule (no strict checks: :func:`railtrack.io.modelfile.parse_yaml` has them)."""
    return yaml.load(text, Loader=Yaml12Loader)


def resolve_scalar(text: str):
    """The value a plain YAML 1.2 scalar ``text`` stands for: ``"2.5e8"`` -> 2.5e8, ``"1:30"`` -> ``"1:30"``."""
    for tag, pattern in _PATTERNS.items():
        if pattern.match(text):
            return loads(text)
    return text


def resolve_strings(value):
    """``value`` with every string leaf read as a YAML 1.2 scalar: Snakemake's ``--config`` parser hands
    nested values over as strings (``--config base_model='{track: {n_bays: 12}}'`` gives ``'12'``)."""
    if isinstance(value, dict):
        return {k: resolve_strings(v) for k, v in value.items()}
    if isinstance(value, list):
        return [resolve_strings(v) for v in value]
    if isinstance(value, str):
        return resolve_scalar(value)
    return value
