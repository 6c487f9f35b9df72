# The paper's centre-point track under one three-axle bogie of the 2M62 (Co'Co', axles 2.1 m apart) at 100 km/h,
# with the bogie frame on its primary suspension (docs/vehicle.md: data, sources and estimates).
# SI units. Every key is listed with its unit and meaning by `railtrack describe`.
track:
  n_bays: 49                       # rear wheel from bay 0.6, load ramp of 16 bays, zone 26-33, rear wheel exits at 33.6
  sleeper_spacing: 0.50            # m, factor B (0.42 .. 0.58)
  rail:
    section: {between: [R65, R75], fraction: 0.5}   # factor C, centre level: properties interpolated
    theory: timoshenko
    elements_per_bay: 4
  pad:
    stiffness: 2.0e+8              # N/m, factor D (1e8 .. 3e8)
    damping: 4.0e+4                # N s/m, factor E (2e4 .. 6e4)
  sleeper:
    model: beam
    mean_area: 0.0405              # m^2, factor A (0.035 .. 0.046)
    elements_per_segment: 2
  ballast:
    stiffness_centre: 2.5e+7       # N/m per m, factor F (1e7 .. 4e7)
    stiffness_end: 6.0e+7          # N/m per m, factor G (4e7 .. 8e7)
    damping: 6.25e+4               # N s/m per m, factor H (2.5e4 .. 1e5)
wheel:
  mass: 1925.0                     # kg, half unsprung mass of a 2M62 wheel-set
  static_load: 9.9e+4              # N, static wheel load F0
  speed: 27.777777777777779        # m/s (100 km/h)
  contact: hertz
  hertz_constant: 9.0e+10          # N/m^1.5
  entry_bay: 9.0                   # reference (leading wheel) path; the rear wheel is 8.4 bays behind
  exit_bay: 42.0
solver:
  method: modal
  n_modes: 158                     # + residual terms (the same band, ~590 Hz, as 116 pairs on 36 bays)
  residual: true
  integrator: exponential
  time_step: 5.0e-5                # s
evaluation:
  first_sleeper: 26                # after the 16-bay load ramp from bay 9 (solver.start: ramp)
  last_sleeper: 33
vehicle:
  wheels:                          # one rail side of the bogie: the wheels of its three axles
    - {offset: 0.0}
    - {offset: 2.1}                # m behind the leading wheel
    - {offset: 4.2}                # bogie wheelbase 4.2 m
  bogie:
    enabled: true                  # frame bounce + pitch on primary springs and dampers (defaults: M62 estimates)
