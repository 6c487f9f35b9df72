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
  load_case:
    type: object
    description: the moving wheel
    additionalProperties: false
    default: {}
    properties:
      wheel_mass: {type: number, exclusiveMinimum: 0, description: "unsprung wheel mass M_a [kg]", default: 1925.0}
      static_load: {type: number, exclusiveMinimum: 0, description: "static wheel load F0 [N]", default: 99000.0}
      speed_kmh: {type: number, exclusiveMinimum: 0, description: "wheel speed [km/h]", default: 100.0}
      contact: {enum: [hertz, linear, rigid], description: "contact law (rigid needs an Euler-Bernoulli rail)", default: hertz}
      hertz_constant: {type: number, exclusiveMinimum: 0, description: "Hertz constant C_H [N/m^1.5]", default: 9.0e+10}
      contact_stiffness: {type: number, exclusiveMinimum: 0, description: "linear contact stiffness [N/m]", default: 1.2e+9}
  base_model:
    type: object
    description: "all other model keys (track, solver, evaluation), validated by railtrack itself; `railtrack describe` lists them with units and defaults"
    default: {}
  analysis:
    type: object
    description: factorial analysis settings
    additionalProperties: false
    default: {}
    properties:
      responses:
        type: array
        items: {enum: [sigma_rail_seat, sigma_sleeper_centre, sigma_rail, contact_force, wheel_displacement]}
        description: responses analysed
        default: [sigma_rail_seat, sigma_sleeper_centre, sigma_rail, contact_force, wheel_displacement]
      significance: {enum: [me, sme], description: "Lenth margin of error (me) or simultaneous margin (sme)", default: me}
      empirical_terms: {enum: [significant, all, main], description: terms kept in the empirical functions, default: significant}
      confirm: {type: boolean, description: run the best combination of levels through the solver, default: true}
required: [factors]
