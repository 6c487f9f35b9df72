# Centre-point track with a random vertical rail profile from the German high-disturbance spectrum
# (wavelengths 0.1-10 m, seed 7) under the 2M62 wheel at 100 km/h, Hertz contact.
track:
  n_bays: 25
  rail: {section: {between: [R65, R75], fraction: 0.5}}
wheel: {speed: 27.777777777777779, contact: hertz, exit_bay: 22.0}
irregularity: {kind: random, spectrum: german_high, min_wavelength: 0.1, max_wavelength: 10.0, seed: 7}
solver: {n_modes: 120, time_step: 2.0e-5, start: rest}
# a load case, not a steady moving-load response: the wheel starts loaded (solver.start: rest) and the
# evaluated zone is sleepers 8-18 of the paper's geometry
evaluation: {first_sleeper: 8, last_sleeper: 18}
