# Centre-point track with a random vertical rail profile from the German high-disturbance spectrum
# (wavelengths 0.1-10 m, seed 7) under the 2M62 wheel at 100 km/h, Hertz contact.
track:
  rail: {section: {between: [R65, R75], fraction: 0.5}}
wheel: {speed: 27.777777777777779, contact: hertz}
irregularity: {kind: random, spectrum: german_high, min_wavelength: 0.1, max_wavelength: 10.0, seed: 7}
solver: {n_modes: 120, time_step: 2.0e-5}
