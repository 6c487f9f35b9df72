# Centre-point track under a 2M62 wheel with a 60 mm rounded flat (depth l^2/16R = 0.43 mm) at 100 km/h:
# Hertz contact, loss and recovery of contact reported. `railtrack simulate config/models/wheel_flat.yaml -o flat.nc`
track:
  n_bays: 25
  rail: {section: {between: [R65, R75], fraction: 0.5}}
wheel:
  speed: 27.777777777777779      # m/s (100 km/h)
  contact: hertz
  radius: 0.525                  # m
  flat_length: 0.060             # m: loses contact once per revolution (3.30 m)
  exit_bay: 22.0
  flat_start: 4.0                # m rolled from the entry (x = 1 m + 4 m = 5 m, inside the evaluated zone)
solver: {n_modes: 200, time_step: 2.0e-5, start: rest}   # the impact needs more modes: 200 pairs agree with the direct solver to 0.1 %
# a load case, not a steady moving-load response: the wheel starts loaded (solver.start: rest) and the
# evaluated zone is sleepers 8-18 of the paper's geometry
evaluation: {first_sleeper: 8, last_sleeper: 18}
