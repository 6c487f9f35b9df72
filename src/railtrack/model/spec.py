"""Everything generated from the one model specification :data:`~railtrack.model.keys.MODEL_SPEC` (the keys declared on the section dataclasses).

- :func:`describe` — ``railtrack describe`` (text, markdown, json);
- :func:`json_schema` — the JSON schema of a model, ``workflow/schemas/model.schema.yaml``
  (types, minimum, maximum, enums, description with unit, default of every key);
- :func:`keys_markdown` — ``docs/model-keys.md``, the docs table of the model keys.

Regenerate the committed files with ``python -m railtrack.model.spec --write`` (run from the
repository root); ``--check`` exits 1 when one of them is stale.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from railtrack.model.keys import MODEL_SPEC, Param

#: the generated files, relative to the repository root
SCHEMA_FILE = Path("workflow/schemas/model.schema.yaml")
KEYS_DOC_FILE = Path("docs/model-keys.md")

_JSON_TYPES = {
    "number": "number",
    "integer": "integer",
    "choice": "string",
    "bool": "boolean",
    "path": "string",
    "string": "string",
}


def leaves(spec=None, prefix=""):
    """``(dotted key, Param)`` for every key of the specification, in specification order."""
    for name, sub in (MODEL_SPEC if spec is None else spec).items():
        key = f"{prefix}.{name}" if prefix else name
        if isinstance(sub, Param):
            yield key, sub
        else:
            yield from leaves(sub, key)


def describe_rows() -> list[dict]:
    """One dict per model key: key, unit, choices, default (JSON-ready) and meaning."""
    return [
        {
            "key": key,
            "unit": p.unit or "",
            "choices": list(p.choices or []),
            "allowed": allowed(p),
            "default": p.default if p.kind != "segments" else "(five segments)",
            "doc": p.doc,
        }
        for key, p in leaves()
    ]


def cell(text) -> str:
    return str(text).replace("|", "\\|")


def describe(fmt: str = "text") -> str:
    """``railtrack describe``: every model key with unit, default and meaning (text, markdown or json)."""
    rows = describe_rows()
    if fmt == "json":
        return json.dumps(rows, indent=1, default=str) + "\n"
    if fmt == "markdown":
        return "\n".join(key_table()) + "\n"
    out = []
    for key, p in leaves():
        unit = f" [{p.unit}]" if p.unit else ""
        out.append(f"{key}{unit}: default {_default(p)}; allowed: {allowed(p) or 'any'}\n    {p.doc}\n")
    return "".join(out)


def _default(p: Param) -> str:
    return "five Sh1 segments" if p.kind == "segments" else literal(p.default)


def key_table() -> list[str]:
    """The markdown table of every model key (``railtrack describe --format markdown``, docs/model-keys.md)."""
    lines = ["| key | unit | default | allowed | meaning |", "|---|---|---|---|---|"]
    lines += [
        f"| `{key}` | {cell(p.unit)} | `{_default(p)}` | {cell(allowed(p))} | {cell(p.doc)} |" for key, p in leaves()
    ]
    return lines


def allowed(p: Param) -> str:
    """The allowed values of a key in words: ``> 0``, ``0 .. 0.5``, ``one of ...``, ``true/false``."""
    parts = []
    if p.choices:
        parts.append(", ".join(p.choices))
    if p.kind == "bool":
        parts.append("true, false")
    if p.kind == "integer":
        parts.append("whole number")
    if p.minimum is not None:
        parts.append(f"{'>' if p.exclusive_minimum else '>='} {p.minimum:g}")
    if p.maximum is not None:
        parts.append(f"<= {p.maximum:g}")
    if p.pattern is not None:
        parts.append(f"matching {p.pattern}")
    if p.kind == "list":
        least = f"at least {p.min_items} " if p.min_items else ""
        parts = [f"list of {least}({allowed(p.items) or 'any'})"]
    if p.kind == "schema" and p.allowed_text:
        parts.append(p.allowed_text)
    if p.kind == "path":
        parts.append("file path")
    if p.kind == "rail":
        parts.append("rail name or mapping")
    if p.kind == "segments":
        parts.append("five segments")
    if p.kind == "wheels":
        parts.append("list of wheels")
    if p.nullable:
        parts.append("empty (null)")
    return "; ".join(parts)


def leaf_schema(p: Param) -> dict:
    """The JSON schema of one key (type, bounds, enum, pattern, description with unit, default)."""
    description = f"{p.doc} [{p.unit}]" if p.unit else p.doc
    if p.kind in _JSON_TYPES:
        s: dict = {"type": _JSON_TYPES[p.kind]}
        if p.choices:
            s["enum"] = list(p.choices)
        if p.minimum is not None:
            s["exclusiveMinimum" if p.exclusive_minimum else "minimum"] = p.minimum
        if p.maximum is not None:
            s["maximum"] = p.maximum
        if p.pattern is not None:
            s["pattern"] = p.pattern
    elif p.kind == "list":
        s = {"type": "array"}
        if p.min_items is not None:
            s["minItems"] = p.min_items
        s["items"] = {k: v for k, v in leaf_schema(p.items).items() if k not in ("description", "default")}
    elif p.kind == "schema":
        s = dict(p.schema)
    elif p.kind == "rail":
        s = {"type": ["string", "object"]}
    elif p.kind == "segments":
        number = {"type": "number", "exclusiveMinimum": 0}
        s = {
            "type": "array",
            "minItems": 5,
            "maxItems": 5,
            "items": {
                "type": "object",
                "additionalProperties": False,
                "required": ["length", "height"],
                "properties": {k: number for k in ("length", "width", "top_width", "bottom_width", "height")},
            },
        }
    elif p.kind == "wheels":
        wheel = MODEL_SPEC["wheel"]
        props = {"offset": {"type": "number", "minimum": 0}}
        props.update({k: leaf_schema(wheel[k]) for k in ("mass", "static_load", "radius", "flat_length", "flat_start")})
        for v in props.values():
            v.pop("description", None)
        s = {
            "type": "array",
            "minItems": 1,
            "items": {"type": "object", "additionalProperties": False, "required": ["offset"], "properties": props},
        }
    else:  # pragma: no cover - a new kind must get its schema here
        raise AssertionError(p.kind)
    if p.nullable:
        s["type"] = [*([s["type"]] if isinstance(s["type"], str) else s["type"]), "null"]
        if "enum" in s:
            s["enum"].append(None)
    s["description"] = description
    if not p.required:
        s["default"] = p.default
    return s


def _section_schema(spec: dict, description: str) -> dict:
    props = {
        name: leaf_schema(sub) if isinstance(sub, Param) else _section_schema(sub, f"the {name} keys")
        for name, sub in spec.items()
    }
    return {
        "type": "object",
        "description": description,
        "additionalProperties": False,
        "default": {},
        "properties": props,
    }


def json_schema() -> dict:
    """The JSON schema (draft 2020-12) of a railtrack model file."""
    schema = _section_schema(
        MODEL_SPEC,
        "a railtrack track model (SI units); generated from the keys declared in railtrack.model.keys by "
        "`python -m railtrack.model.spec --write`, do not edit",
    )
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}


def schema_file_text(schema: dict, comment: str) -> str:
    """A generated schema file's text: JSON (a subset of YAML), which Snakemake's validate loads in
    milliseconds where its pure-Python YAML reader took 0.2 s per file, for every workflow module it parses
    (``$comment`` carries what a YAML comment would)."""
    text = json.dumps({"$comment": comment, **schema}, indent=1, ensure_ascii=False) + "\n"
    # 5e-05 -> 5.0e-05 on a line holding one number: the same JSON number, and a float to YAML 1.1 readers too
    return re.sub(r'^(\s*(?:"[^"]*": )?-?\d+)(e[+-]?\d+,?)$', r"\1.0\2", text, flags=re.M)


def schema_text() -> str:
    """The text of ``workflow/schemas/model.schema.yaml`` (``railtrack describe --format schema`` prints it)."""
    return schema_file_text(
        json_schema(), "generated by `python -m railtrack.model.spec --write` from MODEL_SPEC: do not edit"
    )


def keys_markdown() -> str:
    """The text of ``docs/model-keys.md``: one table row per model key."""
    lines = [
        "# Model keys",
        "",
        "<!-- generated by `python -m railtrack.model.spec --write` from the keys declared in railtrack.model.keys: do not edit -->",
        "",
        "Every key of a model file (`config/models/*.yaml`, `base_model` in `config/config.yaml`, `--set KEY=VALUE`),",
        "with its SI unit, default and allowed values. A key left out takes its default; an unknown key or a value",
        "outside the allowed range is refused with a message naming the key, the value and what is allowed.",
        "`railtrack describe` prints the same keys (`--format markdown`, `json`, or `schema`); the workflow",
        "validates `base_model` against the JSON schema generated from the same specification",
        "(`workflow/schemas/model.schema.yaml`).",
        "",
        *key_table(),
    ]
    return "\n".join(lines) + "\n"


def literal(value) -> str:
    """A default as a YAML/JSON literal, floats to 12 significant digits (2.1e+11, 27.7777777778)."""
    return f"{value:.12g}" if isinstance(value, float) else json.dumps(value)


def generated_files() -> dict[Path, str]:
    """The generated files (relative to the repository root) and their up-to-date text."""
    return {SCHEMA_FILE: schema_text(), KEYS_DOC_FILE: keys_markdown()}


def write_or_check(ap: argparse.ArgumentParser, files, command: str, argv=None) -> int:
    """``--write`` the generated ``files()`` {path relative to --root: text}, or ``--check`` them (exit 1 when stale)."""
    ap.add_argument("--root", default=".", help="repository root (default: the current directory)")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true", help="write the generated files")
    g.add_argument("--check", action="store_true", help="exit 1 when a generated file is stale")
    args = ap.parse_args(argv)
    stale = []
    for rel, text in files().items():
        path = Path(args.root) / rel
        current = path.read_text(encoding="utf-8") if path.is_file() else None
        if current == text:
            continue
        if args.write:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path}")
        else:
            stale.append(str(path))
    if stale:
        print(f"stale (run {command}): {', '.join(stale)}", file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m railtrack.model.spec", description=__doc__.splitlines()[0])
    return write_or_check(ap, generated_files, "python -m railtrack.model.spec --write", argv)


if __name__ == "__main__":
    raise SystemExit(main())
