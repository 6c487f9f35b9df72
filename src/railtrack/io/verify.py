"""Run files are checked before anything reads a number from them.

A run's NetCDF file is accepted only if

- it opens as NetCDF-4 and every array reads back: each non-scalar variable is written with the
  HDF5 Fletcher-32 checksum filter (``fletcher32``), so a flipped byte in its data makes the read fail;
- the digests in the global attribute ``railtrack_checksums`` (SHA-256 of every variable's values, the
  scalar maxima included, which HDF5 cannot checksum, and of the stored model) match what is read;
- its values are physically possible (finite maxima, stresses below :data:`MAX_STRESS`, contact force
  below :data:`MAX_FORCE_RATIO` times the static load);
- where the run's intended model is known (the ``rNN.yaml`` the workflow writes beside ``rNN.nc``, or a
  model given by the caller), the model the file carries is that model, key by key.

Every failure is a :class:`CorruptRunError` (a :class:`~railtrack.errors.ModelError`) naming the file
and what is wrong. Files of earlier railtrack versions (no checksums) get the value checks only.
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from railtrack.errors import ModelError

#: global attribute holding the per-variable digests
CHECKSUM_ATTR = "railtrack_checksums"
#: key of the model's digest inside it
MODEL_DIGEST_KEY = "/railtrack_model"
#: a stress above this [Pa] is impossible in a linear elastic track (rail steel yields at about 1 GPa)
MAX_STRESS = 5.0e9
#: a contact force above this many static loads is not a wheel on a track
MAX_FORCE_RATIO = 1000.0


class CorruptRunError(ModelError):
    """A run file that is damaged, inconsistent or not the run it should be."""


def _digest(values) -> str:
    a = np.ma.filled(values, np.nan) if np.ma.isMaskedArray(values) else np.asarray(values)
    a = np.ascontiguousarray(a)
    if a.dtype.kind == "f":
        a = np.where(np.isnan(a), np.nan, a).astype("<f8")  # one NaN bit pattern, one byte order
    elif a.dtype.kind in "iub":
        a = a.astype("<i8")
    h = hashlib.sha256(str(a.shape).encode())
    h.update(a.tobytes())
    return h.hexdigest()[:16]


def value_checksums(variables: dict, model_json: str) -> str:
    """The JSON of ``railtrack_checksums``: ``{variable: digest, ..., "/railtrack_model": digest}``.

    ``variables`` maps names to (dims, values, attrs) as :func:`railtrack.io.netcdf.run_variables` gives them.
    """
    out = {name: _digest(v[1]) for name, v in variables.items()}
    out[MODEL_DIGEST_KEY] = hashlib.sha256(model_json.encode()).hexdigest()[:16]
    return json.dumps(out, sort_keys=True)


def expected_model_beside(path) -> Path | None:
    """The intended model the workflow writes beside a run file (``rNN.yaml`` for ``rNN.nc``), if any.

    Only a file written by :func:`railtrack.io.modelfile.dump_model` (its first line is
    :data:`~railtrack.io.modelfile.MODEL_HEADER`) counts: a user's own ``m.yaml`` beside ``m.nc`` may
    differ from the run by its ``--set`` overrides."""
    from railtrack.io.modelfile import MODEL_HEADER

    p = Path(path).with_suffix(".yaml")
    try:
        with open(p, encoding="utf-8", errors="replace") as fh:
            return p if p.is_file() and fh.readline().rstrip("\n") == MODEL_HEADER else None
    except OSError:
        return None


def _read_model_file(path):
    """A YAML model file as :func:`railtrack.io.modelfile.read_yaml` reads it, parsed by libyaml where PyYAML
    has it: the same loader (YAML 1.2 numbers, repeated keys and alias bombs refused) on the C parser, a tenth
    of the pure-Python parser's time (24 ms of the 90 ms that checking one run file took). A file that is
    not plain UTF-8 YAML of at most MAX_BYTES, or that libyaml refuses, is read by ``read_yaml`` itself, whose
    message names the problem."""
    from railtrack.io.modelfile import MAX_BYTES, read_yaml

    loader = _c_strict_loader()
    if loader is not None:
        try:
            raw = Path(path).read_bytes()
            if len(raw) <= MAX_BYTES and b"\x00" not in raw:
                import yaml

                return yaml.load(raw.decode("utf-8"), Loader=loader)
        except Exception:  # noqa: BLE001 - any problem: read_yaml reads it again and names it
            pass
    return read_yaml(path, "model file")


@functools.cache
def _c_strict_loader():
    """railtrack.io.modelfile.StrictLoader on libyaml's parser (None without libyaml)."""
    import yaml

    from railtrack.io.modelfile import StrictLoader

    if not getattr(yaml, "__with_libyaml__", False):
        return None

    class CStrictLoader(yaml.cyaml.CParser, StrictLoader):
        def __init__(self, stream):
            yaml.cyaml.CParser.__init__(self, stream)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)

    return CStrictLoader


def _canonical(model) -> dict:
    from railtrack.model.parameters import flatten
    from railtrack.model.typed import parse_model

    return flatten(parse_model(model).to_dict())


def _same(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        try:
            return bool(np.isclose(float(a), float(b), rtol=1e-12, atol=0.0))
        except (TypeError, ValueError):
            return False
    return a == b


def _identical(a, b) -> bool:
    """``a`` and ``b`` are the same value, type for type (1 and 1.0 differ, key order does not)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_identical(v, b[k]) for k, v in a.items())
    if isinstance(a, list):
        return len(a) == len(b) and all(_identical(x, y) for x, y in zip(a, b))
    return a == b


def compare_models(carried: dict, expected: dict) -> list[str]:
    """Keys whose values differ between two models (defaults filled in), each as ``key: file X, expected Y``."""
    a = _canonical(carried)
    # the same mapping (a workflow run beside its model file): the same canonical model, without parsing it again
    b = a if _identical(carried, expected) else _canonical(expected)
    return [
        f"{k}: file {a.get(k, '(absent)')!r}, expected {b.get(k, '(absent)')!r}"
        for k in sorted(set(a) | set(b))
        if not _same(a.get(k), b.get(k))
    ]


def _read_all(path):
    """Every variable's values and the global attributes, through netCDF4 (HDF5 checks Fletcher-32 here)."""
    import netCDF4

    label = f"run file {path}"
    if not Path(path).exists():
        raise ModelError(f"{label} does not exist")
    if not Path(path).is_file():
        raise ModelError(f"{label} is not a regular file")
    try:
        with netCDF4.Dataset(path) as nc:
            nc.set_auto_mask(True)
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
            values, var_attrs = {}, {}
            for name, var in nc.variables.items():
                try:
                    values[name] = var[...]
                except (RuntimeError, OSError, ValueError, IndexError) as exc:
                    raise CorruptRunError(
                        f"{label} is corrupt: variable {name!r} does not read back ({exc}; its HDF5 checksum "
                        "or layout is damaged); delete the file and rerun the run"
                    ) from None
                var_attrs[name] = {k: var.getncattr(k) for k in var.ncattrs()}
    except CorruptRunError:
        raise
    except (OSError, RuntimeError, ValueError, KeyError, UnicodeDecodeError) as exc:
        raise CorruptRunError(
            f"{label} cannot be read as a NetCDF-4 file ({exc}); it is damaged or not a run file; "
            "delete it and rerun the run"
        ) from None
    return values, var_attrs, attrs


def _check_values(label, values, var_attrs, model):
    from railtrack.model.responses import RESPONSES

    F0 = abs(float(model.get("wheel", {}).get("static_load", 0.0) or 0.0)) or 1.0e5
    for r in RESPONSES.values():
        for name in (r.maximum, r.variable):
            if name not in values:
                continue
            v = np.ma.filled(np.asarray(values[name], dtype=float), np.nan)
            if name == r.maximum and not np.all(np.isfinite(v)):
                raise CorruptRunError(f"{label}: {name} = {v!r} is not a finite number; the file is damaged")
            unit = var_attrs.get(name, {}).get("units", "")
            limit = MAX_STRESS if unit == "Pa" else MAX_FORCE_RATIO * F0 if unit == "N" else None
            big = np.nanmax(np.abs(v)) if v.size and np.isfinite(v).any() else 0.0
            if limit is not None and big > limit:
                raise CorruptRunError(
                    f"{label}: {name} reaches {big:.3g} {unit}, beyond the physically possible {limit:.3g} {unit} "
                    "for this model; the file is damaged (or not written by railtrack); delete it and rerun the run"
                )


def verify_run(path, expected=None) -> dict:
    """Check a run file (see the module docstring); return the model it carries.

    ``expected``: the run's intended model (a mapping or a YAML model file); by default the
    ``.yaml`` beside the file if there is one. Raises :class:`CorruptRunError`.
    """
    return read_verified(path, expected).model


def read_verified(path, expected=None) -> SimpleNamespace:
    """:func:`verify_run`, keeping what it read: ``model`` (the model the file carries), ``values`` (every
    variable's values, masked where missing), ``var_attrs`` (name -> attributes) and ``attrs`` (the global
    attributes). A reader of the file's numbers takes them from here instead of opening it again."""
    from railtrack.io.netcdf import MODEL_ATTR, model_of

    label = f"run file {path}"
    values, var_attrs, attrs = _read_all(path)
    model_json = attrs.get(MODEL_ATTR)
    sums = attrs.get(CHECKSUM_ATTR)
    if sums is not None:
        try:
            sums = json.loads(sums)
        except (TypeError, ValueError):
            raise CorruptRunError(f"{label}: its {CHECKSUM_ATTR} attribute is damaged") from None
        if not isinstance(model_json, str) or hashlib.sha256(model_json.encode()).hexdigest()[:16] != sums.get(
            MODEL_DIGEST_KEY
        ):
            raise CorruptRunError(
                f"{label}: the stored model ({MODEL_ATTR}) does not match its checksum; the file is damaged"
            )
        bad = [n for n in sums if n != MODEL_DIGEST_KEY and (n not in values or _digest(values[n]) != sums[n])]
        if bad:
            raise CorruptRunError(
                f"{label} is corrupt: the values of {', '.join(bad[:5])} do not match their checksums "
                f"({CHECKSUM_ATTR}); delete the file and rerun the run"
            )
    try:
        model = model_of(SimpleNamespace(attrs=attrs))
    except (ModelError, ValueError, TypeError) as exc:
        raise CorruptRunError(f"{label}: the model it carries cannot be read ({exc})") from None
    _check_values(label, values, var_attrs, model)
    if expected is None:
        expected = expected_model_beside(path)
    if expected is not None:
        where = expected if isinstance(expected, (str, Path)) else "the run's model"
        if isinstance(expected, (str, Path)):
            expected = _read_model_file(expected)
        try:
            diff = compare_models(model, expected)
        except ModelError as exc:
            raise CorruptRunError(f"{label}: the model it carries is not a valid model ({exc})") from None
        if diff:
            raise CorruptRunError(
                f"{label} carries a different model than {where} ({len(diff)} key(s) differ: "
                + "; ".join(diff[:4])
                + "): it is another run's file or from an older configuration; delete it and rerun the run"
            )
    return SimpleNamespace(model=model, values=values, var_attrs=var_attrs, attrs=attrs)
