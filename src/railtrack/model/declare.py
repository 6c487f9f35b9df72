"""Declaring model keys: :class:`Param` (kind, default, unit, meaning, bounds), :func:`key` and :func:`section`.

A model key is a field of its section's frozen dataclass (:mod:`railtrack.model.track_keys`,
:mod:`railtrack.model.keys`) declared with :func:`key`; a nested section is a field declared with
:func:`section`. :func:`spec_of` collects the declarations of a section class into the nested
mapping the validation, the schema and the docs are generated from.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any


@dataclass(frozen=True)
class Param:
    """One leaf of the model specification.

    ``kind`` is ``"number"``, ``"integer"``, ``"choice"``, ``"bool"``, ``"rail"``
    (name or mapping) or ``"segments"`` (list of sleeper segments); the study config
    (:mod:`railtrack.study.config_keys`) also declares ``"string"`` (matching ``pattern``),
    ``"list"`` (of ``items``, at least ``min_items``) and ``"schema"`` (a JSON-schema fragment
    ``schema`` for a shape the other kinds cannot state, ``allowed_text`` saying it in words). ``required``: a key without default.
    """

    kind: str
    default: Any
    unit: str
    doc: str
    minimum: float | None = None
    exclusive_minimum: bool = False
    maximum: float | None = None
    choices: tuple = ()
    nullable: bool = False
    pattern: str | None = None
    items: "Param | None" = None
    min_items: int | None = None
    schema: dict | None = None
    allowed_text: str = ""
    required: bool = False


P = Param


def key(kind: str, default: Any, unit: str, doc: str, **bounds) -> Any:
    """Declare a model key on a section dataclass: its kind, default, unit, meaning and bounds
    (:class:`Param`). The field carries it as ``metadata["param"]``; :data:`MODEL_SPEC` collects them."""
    return field(metadata={"param": Param(kind, default, unit, doc, **bounds)})


def section(cls) -> Any:
    """Declare a nested section (``track.rail`` is ``rail: Rail = section(Rail)``)."""
    return field(metadata={"section": cls})


def spec_of(cls) -> dict:
    """The keys declared on a section dataclass: name -> :class:`Param`, nested sections as mappings."""
    out = {}
    for f in fields(cls):
        if "param" in f.metadata:
            out[f.name] = f.metadata["param"]
        elif "section" in f.metadata:
            out[f.name] = spec_of(f.metadata["section"])
    return out
