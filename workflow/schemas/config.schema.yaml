$schema: "https://json-schema.org/draft/2020-12/schema"
description: railtrack study configuration (SI units unless a key names another unit)
type: object
additionalProperties: false
properties:
  design:
    type: object
    description: two-level (fractional) factorial design over the factors
    additionalProperties: false
    default: {}
    properties:
      generators:
        type: array
        items: {type: string, pattern: "^-?[A-Z]=-?[A-Z]+$"}
        description: generators of the fraction such as "F=ABC"; empty for the full factorial
        default: ["F=ABC", "G=ABD", "H=BCDE"]
      center_points:
        type: integer
        minimum: 0
        description: number of centre runs (all factors at coded 0)
        default: 1
      resolution:
        type: [integer, "null"]
        minimum: 3
        description: minimum resolution the design must have (error if it has less)
        default: 4
      fold_over:
        type: [string, "null"]
        pattern: "^(full|[A-Z]+)$"
        description: "run the fold-over of the design instead (all its runs plus the mirror-image runs): full (all signs reversed) or the factor letter(s) whose signs are reversed; null for the design itself"
        default: null
  factors:
    type: object
    description: the factors by letter (A, B, ...), in design order
    minProperties: 2
    propertyNames: {pattern: "^[A-Z]$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [name, key, low, high]
      properties:
        name: {type: string, description: symbol of the factor (e.g. k_pad)}
        key: {type: string, description: "dotted model key the factor sets (e.g. track.pad.stiffness)"}
        low: {type: [number, string], description: "low (-1) level in the key's SI unit, or a rail name"}
        high: {type: [number, string], description: "high (+1) level in the key's SI unit, or a rail name"}
        source: {type: string, description: one-line source of the levels, default: ""}
  base_model:
    $ref: model.schema.yaml
    description: "the model of every run before the factors set their keys (wheel, vehicle, track, irregularity, solver, evaluation; SI units): the model schema generated from railtrack's model specification (docs/model-keys.md; `railtrack describe`)"
    default: {}
  analysis:
    type: object
    description: factorial analysis settings
    additionalProperties: false
    default: {}
    properties:
      responses:
        type: array
        items: {enum: [sigma_rail_seat, sigma_sleeper_centre, sigma_rail, contact_force, wheel_displacement, pad_force]}
        description: responses analysed
        default: [sigma_rail_seat, sigma_sleeper_centre, sigma_rail, contact_force, wheel_displacement]
      significance: {enum: [me, sme], description: "Lenth margin of error (me) or simultaneous margin (sme)", default: me}
      empirical_terms: {enum: [significant, all, main], description: terms kept in the empirical functions, default: significant}
      confirm: {type: boolean, description: run the best combination of levels through the solver, default: true}
      box_optimum: {type: boolean, description: "with confirm: the best point inside the box [-1, 1]^k of the empirical functions beside a run at it (results/box_optimum.csv; one run, for the combined criterion)", default: true}
  discretisation:
    type: object
    description: "the discretisation uncertainty of each response: design runs again with a wider mode band and a finer mesh"
    additionalProperties: false
    default: {}
    properties:
      runs:
        type: array
        items: {type: string}
        description: "factorial design runs rerun refined (where the discretisation error is largest); empty: no uncertainty measured"
        default: []
      mode_factor:
        type: number
        minimum: 1.1
        maximum: 4
        description: "the wider mode band: solver.n_modes (or solver.max_frequency) times this"
        default: 1.5
      mesh_factor:
        type: integer
        minimum: 2
        maximum: 4
        description: "the finer mesh: track.rail.elements_per_bay and track.sleeper.elements_per_segment times this"
        default: 2
  speed_sweep:
    type: object
    description: "opt-in target speed_sweep: selected points of the design over a list of speeds"
    additionalProperties: false
    default: {}
    properties:
      speeds_kmh:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        description: wheel speeds of the sweep [km/h]
        default: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160]
      points:
        type: array
        minItems: 1
        items: {enum: [centre, best, worst]}
        description: "design points swept: centre (all factors 0), best (combined-criterion row of results/optimum.csv; runs the study first), worst (the study run with the largest normalised stress; runs the study first)"
        default: [centre]
      constant_step_length:
        type: boolean
        description: "scale solver.time_step and evaluation.output_time_step by base_model.wheel.speed / speed (the study's distance per step at every speed)"
        default: true
      max_time_step:
        type: number
        exclusiveMinimum: 0
        description: "largest solver time step of a sweep run [s] (caps the scaled step at low speed)"
        default: 5.0e-4
  alias_check:
    type: object
    description: "opt-in target alias_check: the full 2^k factorial against the design's estimates"
    additionalProperties: false
    default: {}
    properties:
      reuse_study_runs:
        type: boolean
        description: "take the design's own runs (results/runs) for the full-factorial points they share instead of running them again"
        default: true
  corner_search:
    type: object
    description: "opt-in target corner_search: each criterion's best corner of the 2^k, by a local search with the solver from the predicted best corner"
    additionalProperties: false
    default: {}
    properties:
      max_rounds:
        type: integer
        minimum: 1
        maximum: 256
        description: "rounds of parallel runs the search may take before it stops with an error (each round flips one factor of every criterion's corner)"
        default: 20
  solver_check:
    type: object
    description: "opt-in target solver_check: every design run again with the direct Newmark solver, its maxima and the study's conclusions against the modal runs'"
    additionalProperties: false
    default: {}
    properties:
      time_step:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-3
        description: "time step of the direct runs [s], at most 1e-3 s (each run's own guards then check the step against its speed and mesh); 2.5e-5 s leaves the small sigma_sleeper_centre of the design's corners within 0.1 % of a converged step (5e-5 s: 0.7 %)"
        default: 2.5e-5
      tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        description: "largest accepted |modal - direct| / |direct| of a run's maximum, at most 0.1 (the project's 0.5 % of modal against direct)"
        default: 0.005
  followup:
    type: object
    description: "opt-in target followup: three-level design on the most important factors and a full quadratic model"
    additionalProperties: false
    default: {}
    properties:
      factors:
        oneOf:
          - {const: auto}
          - {type: array, minItems: 1, items: {type: string, pattern: "^[A-Z]$"}}
        description: "factor letters of the follow-up, or auto: the n_factors largest max over the stresses of |main effect| / mean (results/effects.csv; runs the study first)"
        default: auto
      n_factors: {type: integer, minimum: 1, maximum: 6, description: number of factors chosen by auto, default: 3}
      kind:
        enum: [ccd, three_level]
        description: "ccd: face-centred central composite (alpha = 1, 2^k + 2k + center_points runs); three_level: the 3^k full factorial"
        default: ccd
      center_points: {type: integer, minimum: 1, description: centre runs of the ccd, default: 1}
      others:
        enum: [best, centre]
        description: "level of the other factors: best (combined-criterion row of results/optimum.csv; runs the study first) or centre (coded 0)"
        default: best
      grid: {type: integer, minimum: 3, description: "grid points per factor of the optimum search in the box [-1, 1]^k", default: 21}
required: [factors]
