"""One NetCDF file per run: histories, maxima and every input as attributes (CF-1.8).

The model is stored once, as the JSON global attribute ``railtrack_model`` (read it back with
:func:`model_of`; it round-trips exactly), its units as ``railtrack_model_units``; the solver
statistics as ``railtrack_info`` (:func:`info_of`) and, where scalar, also flat as ``info_<key>``.
CF allows only letters, digits and underscores in attribute names, so there are no dotted names.

:func:`to_dataset` gives the run as an xarray Dataset; :func:`write_run` writes the same
file straight through netCDF4, without importing xarray and pandas (a third of a
second of every ``railtrack simulate`` process otherwise).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from railtrack import __version__
from railtrack.dynamics.stresses import maxima, section_columns, wheel_zone_maxima, zone, zone_histories
from railtrack.errors import ModelError
from railtrack.io.atomic import atomic_path
from railtrack.io.verify import CHECKSUM_ATTR, value_checksums
from railtrack.model.parameters import flatten, spec_leaf
from railtrack.model.responses import RESPONSES


def _attr(value):
    if value is None:
        return "none"
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (int, float, str, np.integer, np.floating)):
        return value
    return json.dumps(value)


MODEL_ATTR = "railtrack_model"
MODEL_UNITS_ATTR = "railtrack_model_units"
INFO_ATTR = "railtrack_info"


def model_of(ds) -> dict:
    """The model (nested dict, exactly as run) stored in a run's dataset.

    Files of earlier railtrack versions held one dotted attribute per model key (``track.sleeper_spacing``);
    their model is rebuilt from those (booleans come back as 0/1, None as "none").
    """
    if MODEL_ATTR in ds.attrs:
        return json.loads(ds.attrs[MODEL_ATTR])
    model = {}
    for key, value in ds.attrs.items():
        if "." in key and not key.endswith(".units") and not key.startswith("info."):
            *path, leaf = key.split(".")
            node = model
            for part in path:
                node = node.setdefault(part, {})
            node[leaf] = value.item() if isinstance(value, np.generic) else value
    if not model:
        raise ModelError(f"the dataset holds no railtrack model (no {MODEL_ATTR!r} attribute)")
    return model


def zone_limits(ds) -> tuple[float, float]:
    """Wheel positions [m] of the evaluated zone's first and last sleeper."""
    spacing = model_of(ds)["track"]["sleeper_spacing"]
    return float(ds.sleeper.values.min() * spacing), float(ds.sleeper.values.max() * spacing)


def info_of(ds) -> dict:
    """The solver statistics (``InteractionResult.info``) stored in a run's dataset."""
    return json.loads(ds.attrs[INFO_ATTR])


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def to_dataset(result):
    """Convert an :class:`~railtrack.dynamics.result.InteractionResult` to an xarray Dataset.

    Histories are thinned to ``evaluation.output_time_step``; the maxima (scalar
    variables ``max_*``) come from every time step.
    """
    import xarray as xr

    coords, data, attrs = run_variables(result)
    ds = xr.Dataset(
        {k: xr.Variable(*v) for k, v in data.items()}, coords={k: xr.Variable(*v) for k, v in coords.items()}
    )
    ds.attrs = attrs
    for name in ds.coords:  # xarray would give float coordinates a NaN _FillValue when writing: CF has none
        ds[name].encoding["_FillValue"] = None
    return ds


def _history_attrs(name):
    """``units`` and ``long_name`` of the history of response ``name`` (from the registry)."""
    r = RESPONSES[name]
    return {"units": r.unit, "long_name": r.long_name}


def run_variables(result):
    """The run's variables as plain arrays: ``coords``, ``data`` (name -> (dims, values, attrs)) and
    the global attributes (see :func:`to_dataset`)."""
    model = result.model.to_dict()  # the plain mapping (railtrack.model.typed.Model.to_dict)
    dt = result.info["time_step"]
    stride = max(1, int(round(model["evaluation"]["output_time_step"] / dt)))
    sl = slice(None, None, stride)
    sleepers, bays, _ = zone(result)
    mx = maxima(result)
    F0 = model["wheel"]["static_load"]
    coords = {
        "time": ("time", result.time[sl], {"units": "s", "long_name": "time since the wheel left its entry position"}),
        "sleeper": (
            "sleeper",
            sleepers,
            {"units": "1", "long_name": "sleeper number counted from the clamped rail end (sleeper j at x = j S)"},
        ),
        "bay": ("bay", bays, {"units": "1", "long_name": "bay number (bay j between sleepers j-1 and j)"}),
    }
    data = {
        "wheel_position": (
            ("time",),
            result.wheel_position[sl],
            {"units": "m", "long_name": "wheel position along the rail from the clamped end"},
        ),
        RESPONSES["wheel_displacement"].variable: (
            ("time",),
            result.wheel_displacement[sl],
            _history_attrs("wheel_displacement"),
        ),
        "rail_displacement": (
            ("time",),
            result.rail_displacement[sl],
            {"units": "m", "long_name": "rail deflection under the wheel, downwards positive"},
        ),
        RESPONSES["contact_force"].variable: (
            ("time",),
            result.contact_force[sl],
            _history_attrs("contact_force"),
        ),
        "static_wheel_displacement": (
            ("time",),
            result.static["wheel_displacement"][sl],
            {"units": "m", "long_name": "static displacement of the wheel under F0 at the same position"},
        ),
        "wheel_displacement_normalised": (
            ("time",),
            (result.wheel_displacement / result.static["wheel_displacement"])[sl],
            {"units": "1", "long_name": "wheel displacement / static displacement"},
        ),
        "contact_force_normalised": (
            ("time",),
            result.contact_force[sl] / F0,
            {"units": "1", "long_name": "contact force / static wheel load F0"},
        ),
        "irregularity": (
            ("time",),
            result.irregularity[sl],
            {"units": "m", "long_name": "rail dip plus wheel radius loss at the contact, downwards positive"},
        ),
        "in_contact": (
            ("time",),
            (result.contact_force[sl] > 0).astype("i1"),
            {
                "units": "1",
                "long_name": "wheel-rail contact state",
                "flag_values": np.array([0, 1], dtype="i1"),
                "flag_meanings": "contact_lost in_contact",
            },
        ),
    }
    for name, (idx, arr) in zone_histories(result).items():
        r = RESPONSES[name]
        dim, v = r.dimension, r.variable
        static = result.static[name][:, section_columns(result, dim, idx)].max(axis=0)
        sign = ", tension positive" if r.kind == "stress" else ""
        data[v] = (("time", dim), arr[sl], {"units": r.unit, "long_name": r.long_name + sign})
        data[f"static_{v}"] = (
            (dim,),
            static,
            {"units": r.unit, "long_name": f"largest static {v} under F0 anywhere on the wheel path"},
        )
        data[f"{v}_normalised"] = (
            ("time", dim),
            arr[sl] / static,
            {"units": "1", "long_name": f"{v} / static_{v}"},
        )
        m = mx[name]
        data[r.maximum] = (
            (),
            m["value"],
            {
                "units": r.unit,
                "long_name": f"maximum of {v} over time and the evaluated zone",
                **_where_attrs(m, dim),
            },
        )
    for r in RESPONSES.values():
        if r.kind != "wheel":
            continue
        m = mx[r.name]
        data[r.maximum] = (
            (),
            m["value"],
            {
                "units": r.unit,
                "long_name": f"maximum {r.variable} with the wheel in the evaluated zone",
                **_where_attrs(m),
            },
        )
    data["min_contact_force"] = (
        (),
        mx["min_contact_force"]["value"],
        {"units": "N", "long_name": "minimum contact force with the wheel in the evaluated zone (0: loss of contact)"},
    )
    if result.vehicle is not None:
        _vehicle_variables(result, sl, coords, data)
    _auxiliary_coordinates(coords, data)
    attrs = {
        "title": "railtrack: moving wheel-set mass on a flexible half track",
        "Conventions": "CF-1.8",
        "source": f"railtrack {__version__}",
        "railtrack_version": __version__,
        "references": "G. Bureika, R. Subacius, Mathematical model of dynamic interaction between wheel-set and rail track; J.C.O. Nielsen, Vehicle System Dynamics 23 (1994) 115-132",
    }
    attrs[MODEL_ATTR] = json.dumps(model)
    attrs[MODEL_UNITS_ATTR] = json.dumps({k: u for k in flatten(model) if (u := spec_leaf(k).unit)})
    attrs[INFO_ATTR] = json.dumps(result.info, default=_json_default)
    for key, value in result.info.items():
        if isinstance(value, (bool, int, float, str, np.integer, np.floating)):
            attrs[f"info_{key}"] = _attr(value)
    attrs[CHECKSUM_ATTR] = value_checksums({**coords, **data}, attrs[MODEL_ATTR])  # checked by railtrack.io.verify
    return coords, data, attrs


def _where_attrs(m, dim=None) -> dict:
    """Where and when a maximum occurs, as attributes of its ``max_*`` variable. Not named ``time``,
    ``sleeper`` or ``bay``: xarray users would take an attribute named like a coordinate for one."""
    where = {f"{dim}_of_maximum": m["section"]} if dim else {}
    return {
        **where,
        "time_of_maximum": m["time"],
        "wheel_position_at_maximum": m["position"],
        "normalised": m["normalised"],
    }


#: variables that label the histories rather than being results: auxiliary coordinates (CF), so that
#: xarray shows them with the time or wheel dimension (``ds.contact_force.plot(x="wheel_position")``)
AUXILIARY_COORDINATES = ("wheel_position", "vehicle_wheel_position", "wheel_offset", "wheel_static_load", "wheel_mass")


def _auxiliary_coordinates(coords, data) -> None:
    """Move the :data:`AUXILIARY_COORDINATES` of the run from ``data`` to ``coords``."""
    for name in AUXILIARY_COORDINATES:
        if name in data:
            coords[name] = data.pop(name)


def _coordinates_attr(dims, coords) -> str | None:
    """The CF ``coordinates`` attribute of a variable on ``dims``: the auxiliary coordinates on its dimensions."""
    names = [n for n, (d, _, _) in coords.items() if not isinstance(d, str) or d != n]
    names = [n for n in names if set((coords[n][0],) if isinstance(coords[n][0], str) else coords[n][0]) <= set(dims)]
    return " ".join(names) or None


def _vehicle_variables(result, sl, coords, data):
    """Per-wheel histories of a vehicle run (``vehicle.wheels``) on a ``wheel`` dimension.

    The single-wheel variables keep their names and layout and hold the first listed wheel.
    """
    veh = result.vehicle
    n_w = veh["contact_force"].shape[1]
    coords["wheel"] = (
        "wheel",
        np.arange(1, n_w + 1),
        {"units": "1", "long_name": "wheel number as listed in vehicle.wheels"},
    )
    for name in ("wheel_position", "wheel_displacement", "rail_displacement", "contact_force"):
        dims, _, var_attrs = data[name]
        var_attrs["comment"] = "first wheel of the vehicle; every wheel: vehicle_" + name
        data["vehicle_" + name] = (
            ("time", "wheel"),
            veh[name][sl],
            {
                **{k: v for k, v in var_attrs.items() if k != "comment"},
                "long_name": var_attrs["long_name"] + ", per wheel",
            },
        )
    data["vehicle_in_contact"] = (
        ("time", "wheel"),
        (veh["contact_force"][sl] > 0).astype("i1"),
        {**data["in_contact"][2], "long_name": "wheel-rail contact state, per wheel"},
    )
    data["in_contact"][2]["comment"] = "first wheel of the vehicle; every wheel: vehicle_in_contact"
    data["wheel_offset"] = (
        ("wheel",),
        veh["offset"],
        {"units": "m", "long_name": "wheel offset behind the vehicle's reference position"},
    )
    data["wheel_static_load"] = (("wheel",), veh["static_load"], {"units": "N", "long_name": "static wheel load"})
    data["wheel_mass"] = (("wheel",), veh["mass"], {"units": "kg", "long_name": "unsprung wheel mass"})
    data["max_vehicle_contact_force"] = (
        ("wheel",),
        wheel_zone_maxima(result),
        {"units": "N", "long_name": "maximum contact force of each wheel while it is in the evaluated zone"},
    )


def write_run(result, path) -> Path:
    """Write the run's NetCDF file (the content of :func:`to_dataset`) atomically with netCDF4."""
    import netCDF4

    coords, data, attrs = run_variables(result)
    with atomic_path(path) as tmp, netCDF4.Dataset(tmp, "w", format="NETCDF4") as nc:
        for name, (dims, values, _) in coords.items():
            if dims == name:  # a dimension coordinate (time, sleeper, bay, wheel)
                nc.createDimension(dims, len(values))
        for name, (dims, values, var_attrs) in {**coords, **data}.items():
            values = np.asarray(values)
            dims = (dims,) if isinstance(dims, str) else dims
            # NaN marks a missing value in a result (as xarray writes floats); coordinates have none (CF)
            fill = np.nan if values.dtype.kind == "f" and name not in coords else False
            # Fletcher-32: HDF5 refuses to read a damaged chunk (railtrack.io.verify); scalars cannot be chunked
            var = nc.createVariable(name, values.dtype, dims, fill_value=fill, fletcher32=values.ndim > 0)
            aux = _coordinates_attr(dims, coords) if name not in coords else None
            var.setncatts({**var_attrs, **({"coordinates": aux} if aux else {})})
            var[...] = values
        nc.setncatts(attrs)
    return Path(path)


def write_atomic(ds, path) -> Path:
    """Write ``ds`` to ``path`` atomically (see :mod:`railtrack.io.atomic`)."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
    return Path(path)
