# Section catalogue. SI units: kg/m, m^2, m^4, m. Sources in docs/data-sources.md.
rails:
  R65:
    mass_per_length: 64.72        # kg/m
    area: 82.65e-4                # m^2
    second_moment: 3540.0e-8      # m^4, about the horizontal axis
    height: 0.180                 # m
    neutral_axis_to_foot: 0.0813  # m
    source: "GOST 8161-75 table"
  R75:
    mass_per_length: 74.41
    area: 95.04e-4
    second_moment: 4490.0e-8
    height: 0.192
    neutral_axis_to_foot: 0.088
    source: "GOST 16210-77 (A, I, W as quoted in docs/data-sources.md, not verified from the standard)"
  UIC60:
    mass_per_length: 60.21
    area: 76.70e-4
    second_moment: 3040.0e-8
    height: 0.172
    neutral_axis_to_foot: 0.081
    source: "EN 13674-1 60E1 (approximate)"
