"""The study as one NetCDF file for xarray users (``results/study.nc``, CF-1.8).

- dimension ``run``: every run's maxima (one variable per response, in SI units, as in ``responses.csv``),
  with the design as coordinates: the coded level of each factor (``A`` .. ``H``, ``1``) and its physical
  level under the factor's name (``k_pad``, in the model key's unit), the run's kind (factorial or centre)
  and its steadiness flag;
- dimension ``term``: the effects of the analysis (``effects.csv``), ``effect_<response>`` and
  ``coefficient_<response>``, with each term's alias chain and kind as coordinates, and Lenth's margins of
  error as scalars.

The run ids and term names are auxiliary coordinates ``run_id`` and ``term_name`` (CF wants numeric
coordinate variables); ``ds.swap_dims(run="run_id").sel(run_id="r01")`` selects by id.
``ds.sigma_rail_seat.groupby("D").mean()`` averages a response over a factor's levels;
``ds.effect_sigma_rail_seat.sortby(abs(ds.effect_sigma_rail_seat))`` ranks the terms.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from railtrack import __version__
from railtrack.model.responses import RESPONSES

_COLUMN = re.compile(r"^(?P<name>[A-Za-z_][A-Za-z0-9_]*) \[(?P<unit>[^\]]+)\]$")  # design.csv: "k_pad [N/m]"
_UDUNITS = {"N/m per m": "N m-2", "N s/m per m": "N s m-2", "N s/m": "N s m-1", "N/m": "N m-1", "m^2": "m2"}


def _unit(text: str) -> str:
    return _UDUNITS.get(text, text)


def study_dataset(design: pd.DataFrame, responses: pd.DataFrame, effects: pd.DataFrame, factors: dict):
    """The study's tables (design.csv, responses.csv, effects.csv as read by pandas) as one xarray Dataset."""
    import xarray as xr

    design = design.set_index("run") if "run" in design.columns else design
    runs = list(responses.index)
    design = design.loc[runs]
    # the ids as auxiliary coordinates: CF wants a dimension's coordinate variable numeric
    coords = {"run_id": ("run", np.array(runs, dtype=object), {"long_name": "run id of the design"})}
    coords["kind"] = ("run", design["kind"].to_numpy(dtype=object), {"long_name": "factorial or centre run"})
    for letter, factor in factors.items():
        coords[letter] = (
            "run",
            design[letter].to_numpy(dtype=float),
            {"units": "1", "long_name": f"coded level of factor {letter} ({factor['name']}, {factor['key']})"},
        )
    for column in design.columns:
        if (m := _COLUMN.match(column)) and pd.api.types.is_numeric_dtype(design[column]):
            coords[m["name"]] = (
                "run",
                design[column].to_numpy(dtype=float),
                {"units": _unit(m["unit"]), "long_name": f"physical level of {m['name']}"},
            )
    data = {}
    for name, r in RESPONSES.items():
        if name in responses:
            data[name] = (
                "run",
                responses[name].to_numpy(dtype=float),
                {"units": r.unit, "long_name": f"maximum of {r.long_name} (the run's max_{name})"},
            )
    if "steady" in responses:
        data["steady"] = (
            "run",
            responses["steady"].astype(bool).to_numpy().astype("i1"),
            {
                "units": "1",
                "long_name": "zone maxima steady within evaluation.steady_tolerance (steady_flags of responses.csv)",
                "flag_values": np.array([0, 1], dtype="i1"),
                "flag_meanings": "not_steady steady",
            },
        )
    terms = [t for t in dict.fromkeys(effects["term"]) if t != "mean"]
    first = effects.drop_duplicates("term").set_index("term").loc[terms]
    coords["term_name"] = ("term", np.array(terms, dtype=object), {"long_name": "effect term (factor letters)"})
    coords["aliases"] = (
        "term",
        first["aliases"].astype(str).to_numpy(dtype=object),
        {"long_name": "alias chain of the term (defining relation of the fraction)"},
    )
    coords["term_kind"] = (
        "term",
        first["kind"].astype(str).to_numpy(dtype=object),
        {"long_name": "main or interaction"},
    )
    for name, rows in effects.groupby("response", sort=False):
        rows = rows.set_index("term")
        unit = RESPONSES[name].unit if name in RESPONSES else "1"
        data[f"effect_{name}"] = (
            "term",
            rows["effect"].reindex(terms).to_numpy(dtype=float),
            {"units": unit, "long_name": f"effect of the term on {name} (mean at +1 minus mean at -1)"},
        )
        data[f"coefficient_{name}"] = (
            "term",
            rows["coefficient"].reindex(terms).to_numpy(dtype=float),
            {"units": unit, "long_name": f"coefficient of the term in the empirical function of {name}"},
        )
        data[f"mean_{name}"] = (
            (),
            float(rows.loc["mean", "coefficient"]),
            {"units": unit, "long_name": f"mean of {name} over the factorial runs"},
        )
        data[f"lenth_me_{name}"] = (
            (),
            float(rows["lenth_me"].iloc[0]),
            {"units": unit, "long_name": f"Lenth margin of error of the effects on {name}"},
        )
    ds = xr.Dataset(
        {k: xr.Variable(*v) for k, v in data.items()}, coords={k: xr.Variable(*v) for k, v in coords.items()}
    )
    ds.attrs = {
        "title": "railtrack: fractional-factorial track design study",
        "Conventions": "CF-1.8",
        "source": f"railtrack {__version__}",
        "comment": "maxima of every run (dimension run) and the effects of the analysis (dimension term); SI units",
    }
    for name in ds.coords:  # CF: coordinates have no missing values, so no _FillValue
        ds[name].encoding["_FillValue"] = None
        if ds[name].dtype == object:  # text as CF character arrays (the CF checker refuses vlen strings)
            ds[name].encoding.update(dtype="S1", char_dim_name=f"{name}_strlen")
    return ds


def write_study(design_csv, responses_csv, effects_csv, factors: dict, path):
    """Write :func:`study_dataset` of the study's CSV tables to ``path`` atomically."""
    from railtrack.io.netcdf import write_atomic

    ds = study_dataset(
        pd.read_csv(design_csv), pd.read_csv(responses_csv, index_col="run"), pd.read_csv(effects_csv), factors
    )
    return write_atomic(ds, path)
