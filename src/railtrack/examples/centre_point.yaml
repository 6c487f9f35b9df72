# The paper's centre-point track (all eight factors at coded level 0) under the 2M62 wheel at 100 km/h.
# SI units. Every key is listed with its unit and meaning by `railtrack describe`.
track:
  n_bays: 36                       # wheel from bay 2, load ramp of 16 bays, zone 20-27, exit 29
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
solver:
  method: modal
  n_modes: 116                     # + residual terms (up to ~590 Hz, as 80 pairs on 25 bays)
  residual: true
  integrator: exponential
  time_step: 5.0e-5                # s
evaluation:
  first_sleeper: 20                # after the 16-bay load ramp from bay 2 (solver.start: ramp)
  last_sleeper: 27
