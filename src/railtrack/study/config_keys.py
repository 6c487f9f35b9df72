"""Every key of a study configuration, declared once: its default, unit, allowed values and meaning.

A study config (``config/config.yaml`` and the configfiles merged on top of it) has one section
per dataclass below, each key a field declared with :func:`railtrack.model.declare.key`, as the
model keys are (:mod:`railtrack.model.keys`). :mod:`railtrack.study.config_spec` generates the
workflow's JSON schema (``workflow/schemas/config.schema.yaml``, against which Snakemake validates
the config and fills in the defaults) and ``docs/config-keys.md`` from these declarations; a
section's description is its class docstring. ``base_model`` refers to the model schema, which
:mod:`railtrack.model.spec` generates from the model keys. A new key: one field here, then
``python -m railtrack.study.config_spec --write``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, fields

from railtrack.model import declare
from railtrack.model.declare import Param, key, section
from railtrack.model.responses import RESPONSES

#: a factor letter
LETTER = "^[A-Z]$"


def _list(item: Param, default, unit: str, doc: str, min_items: int | None = None):
    """A key holding a list of ``item`` values."""
    return key("list", default, unit, doc, items=item, min_items=min_items)


def _item(kind: str, **bounds) -> Param:
    """The declaration of one item of a list key."""
    return Param(kind, None, "", "", **bounds)


@dataclass(frozen=True)
class Design:
    """two-level (fractional) factorial design over the factors"""

    generators: tuple = _list(
        _item("string", pattern="^-?[A-Z]=-?[A-Z]+$"),
        [],
        "",
        'generators of the fraction such as "F=ABC"; empty for the full factorial',
    )
    center_points: int = key("integer", 0, "1", "number of centre runs (all factors at coded 0)", minimum=0)
    resolution: int = key(
        "integer",
        None,
        "1",
        "minimum resolution the design must have (error if it has less); null: any",
        minimum=3,
        nullable=True,
    )
    fold_over: str = key(
        "string",
        None,
        "",
        "run the fold-over of the design instead (all its runs plus the mirror-image runs): full (all signs "
        "reversed) or the factor letter(s) whose signs are reversed; null for the design itself",
        pattern="^(full|[A-Z]+)$",
        nullable=True,
    )


@dataclass(frozen=True)
class Factor:
    """one factor: the model key it sets and its two levels"""

    # declare.key: the field ``key`` shadows the function inside this class

    name: str = declare.key("string", None, "", "symbol of the factor (e.g. k_pad)", required=True)
    key: str = declare.key(
        "string", None, "", "dotted model key the factor sets (e.g. track.pad.stiffness)", required=True
    )
    low: float = declare.key(
        "schema",
        None,
        "SI unit of the key",
        "low (-1) level, or a rail name",
        schema={"type": ["number", "string"]},
        allowed_text="number or rail name",
        required=True,
    )
    high: float = declare.key(
        "schema",
        None,
        "SI unit of the key",
        "high (+1) level, or a rail name",
        schema={"type": ["number", "string"]},
        allowed_text="number or rail name",
        required=True,
    )
    source: str = declare.key("string", "", "", "one-line source of the levels")


@dataclass(frozen=True)
class Analysis:
    """factorial analysis settings"""

    responses: tuple = _list(
        _item("choice", choices=tuple(RESPONSES)),  # every response of the registry (railtrack.model.responses)
        ["sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail", "contact_force", "wheel_displacement"],
        "",
        "responses analysed",
    )
    significance: str = key(
        "choice", "me", "", "Lenth margin of error (me) or simultaneous margin (sme)", choices=("me", "sme")
    )
    empirical_terms: str = key(
        "choice",
        "significant",
        "",
        "terms kept in the empirical functions",
        choices=("significant", "all", "main"),
    )
    confirm: bool = key("bool", True, "", "run each criterion's best combination of levels through the solver")
    box_optimum: bool = key(
        "bool",
        True,
        "",
        "with confirm: the best point inside the box [-1, 1]^k of the empirical functions beside a run at it "
        "(results/box_optimum.csv; one run, for the combined criterion)",
    )


@dataclass(frozen=True)
class Discretisation:
    """the discretisation uncertainty of each response: design runs again with a wider mode band and a finer mesh"""

    runs: tuple = _list(
        _item("string"),
        [],
        "",
        "factorial design runs rerun refined (where the discretisation error is largest); empty: no uncertainty "
        "measured",
    )
    mode_factor: float = key(
        "number",
        1.5,
        "1",
        "the wider mode band: solver.n_modes (or solver.max_frequency) times this; periodic runs: solver.periodic_samples",
        minimum=1.1,
        maximum=4,
    )
    mesh_factor: int = key(
        "integer",
        2,
        "1",
        "the finer mesh: track.rail.elements_per_bay and track.sleeper.elements_per_segment times this; periodic runs "
        "(exact members, no mesh): solver.periodic_bays",
        minimum=2,
        maximum=4,
    )


@dataclass(frozen=True)
class SpeedSweep:
    """opt-in target speed_sweep (`snakemake -c2 speed_sweep` -> results/speed/sweep.csv, sweep.png): selected points of the design over a list of speeds"""

    speeds_kmh: tuple = _list(
        _item("number", minimum=0, exclusive_minimum=True),
        [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160],
        "km/h",
        "wheel speeds of the sweep",
        min_items=1,
    )
    points: tuple = _list(
        _item("choice", choices=("centre", "best", "worst")),
        ["centre"],
        "",
        "design points swept: centre (all factors 0), best (combined-criterion row of results/optimum.csv; runs "
        "the study first), worst (the study run with the largest normalised stress; runs the study first)",
        min_items=1,
    )
    constant_step_length: bool = key(
        "bool",
        True,
        "",
        "scale solver.time_step and evaluation.output_time_step by base_model.wheel.speed / speed (the study's "
        "distance per step at every speed)",
    )
    max_time_step: float = key(
        "number",
        5.0e-4,
        "s",
        "largest solver time step of a sweep run (caps the scaled step at low speed); every sweep run's step is "
        "checked against the solver's step guards when the config is read",
        minimum=0,
        exclusive_minimum=True,
    )


@dataclass(frozen=True)
class AliasCheck:
    """opt-in target alias_check (`snakemake -c2 alias_check` -> results/alias_check/): the full 2^k factorial against the design's estimates"""

    reuse_study_runs: bool = key(
        "bool",
        True,
        "",
        "take the design's own runs (results/runs) for the full-factorial points they share instead of running "
        "them again",
    )


@dataclass(frozen=True)
class CornerSearch:
    """opt-in target corner_search (`snakemake -c2 corner_search` -> results/corners/): each criterion's best corner of the 2^k, by a local search with the solver from the predicted best corner"""

    max_rounds: int = key(
        "integer",
        20,
        "1",
        "rounds of parallel runs the search may take before it stops with an error (each round flips one factor "
        "of every criterion's corner)",
        minimum=1,
        maximum=256,
    )


@dataclass(frozen=True)
class SolverCheck:
    """opt-in target solver_check (`snakemake -c2 solver_check` -> results/solver_check/): every design run again with the direct Newmark solver, its maxima and the study's conclusions against the modal runs'"""

    time_step: float = key(
        "number",
        2.5e-5,
        "s",
        "time step of the direct runs, at most 1e-3 s; every direct run's step and size are checked against the "
        "solver's guards and the machine's memory when the config is read. 2.5e-5 s leaves the small "
        "sigma_sleeper_centre of the design's corners within 0.1 % of a converged step (5e-5 s: 0.7 %)",
        minimum=0,
        exclusive_minimum=True,
        maximum=1.0e-3,
    )
    tolerance: float = key(
        "number",
        0.005,
        "1",
        "largest accepted |modal - direct| / |direct| of a run's maximum, at most 0.1 (the project's 0.5 % of "
        "modal against direct)",
        minimum=0,
        exclusive_minimum=True,
        maximum=0.1,
    )


@dataclass(frozen=True)
class Followup:
    """opt-in target followup (`snakemake -c2 followup` -> results/followup/): three-level design on the most important factors and a full quadratic model"""

    factors: tuple = key(
        "schema",
        "auto",
        "",
        "factor letters of the follow-up, or auto: the n_factors largest max over the stresses of |main effect| "
        "/ mean (results/effects.csv; runs the study first)",
        schema={
            "oneOf": [
                {"const": "auto"},
                {"type": "array", "minItems": 1, "items": {"type": "string", "pattern": LETTER}},
            ]
        },
        allowed_text="auto or a list of factor letters",
    )
    n_factors: int = key("integer", 3, "1", "number of factors chosen by auto", minimum=1, maximum=6)
    kind: str = key(
        "choice",
        "ccd",
        "",
        "ccd: face-centred central composite (alpha = 1, 2^k + 2k + center_points runs); three_level: the 3^k "
        "full factorial",
        choices=("ccd", "three_level"),
    )
    center_points: int = key("integer", 1, "1", "centre runs of the ccd", minimum=1)
    others: str = key(
        "choice",
        "best",
        "",
        "level of the other factors: best (combined-criterion row of results/optimum.csv; runs the study first) "
        "or centre (coded 0)",
        choices=("best", "centre"),
    )
    grid: int = key(
        "integer",
        21,
        "1",
        "grid points per factor of the optimum search in the box [-1, 1]^k; grid^k is bounded by the search's "
        "budget (railtrack.doe.response_surface.MAX_GRID_POINTS), checked when the config is read",
        minimum=3,
    )


def by_letter(cls, doc: str, min_items: int) -> dict:
    """Declare a mapping from factor letters to sections ``cls`` (the factors)."""
    return field(metadata={"by_letter": cls, "doc": doc, "min_items": min_items})


def schema_ref(path: str, doc: str):
    """Declare a section validated by another generated schema (``base_model``: the model schema)."""
    return key("schema", {}, "", doc, schema={"$ref": path}, allowed_text="a model (docs/model-keys.md)")


@dataclass(frozen=True)
class StudyConfig:
    """railtrack study configuration (SI units unless a key names another unit)"""

    design: Design = section(Design)
    factors: dict = by_letter(Factor, "the factors by letter (A, B, ...), in design order", min_items=2)
    base_model: dict = schema_ref(
        "model.schema.yaml",
        "the model of every run before the factors set their keys (wheel, vehicle, track, irregularity, solver, "
        "evaluation; SI units): the model schema generated from railtrack's model specification "
        "(docs/model-keys.md; `railtrack describe`)",
    )
    analysis: Analysis = section(Analysis)
    discretisation: Discretisation = section(Discretisation)
    speed_sweep: SpeedSweep = section(SpeedSweep)
    alias_check: AliasCheck = section(AliasCheck)
    corner_search: CornerSearch = section(CornerSearch)
    solver_check: SolverCheck = section(SolverCheck)
    followup: Followup = section(Followup)


#: the sections a config must have (the study itself: its factors)
REQUIRED_SECTIONS = ("factors",)


def section_doc(cls) -> str:
    """A section's description: its class docstring on one line."""
    return " ".join((cls.__doc__ or "").split())


def with_defaults(config: dict) -> dict:
    """A copy of ``config`` with every declared default filled in, as Snakemake's ``validate`` fills them
    from the generated schema (for code that reads a config file without the workflow, e.g. the tests)."""
    out = copy.deepcopy(config)
    for f in fields(StudyConfig):
        if "section" in f.metadata:
            sub = out.setdefault(f.name, {})
            for g in fields(f.metadata["section"]):
                sub.setdefault(g.name, copy.deepcopy(g.metadata["param"].default))
        elif "param" in f.metadata:
            out.setdefault(f.name, copy.deepcopy(f.metadata["param"].default))
    for factor in (out.get("factors") or {}).values():
        if isinstance(factor, dict):
            for g in fields(Factor):
                p = g.metadata["param"]
                if not p.required:
                    factor.setdefault(g.name, copy.deepcopy(p.default))
    return out
