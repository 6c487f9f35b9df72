# Peer benchmark case (railFE / ROSE-style moving-mass model): UIC60 rail on 41 rigid half
# sleepers at 0.6 m, discrete pads and ballast, a 1500 kg wheel under 75 kN at 100 km/h with a
# linear contact spring, 12 m of wheel travel. SI units; `railtrack describe` lists every key.
track:
  n_bays: 41
  sleeper_spacing: 0.6             # m
  rail:
    section: UIC60
    theory: timoshenko
    elements_per_bay: 4
  pad:
    stiffness: 1.2e+8              # N/m
    damping: 3.0e+4                # N s/m
  sleeper:
    model: rigid
    rigid_mass: 125.0              # kg, half sleeper
  ballast:
    rigid_stiffness: 1.4e+8        # N/m per half sleeper
    rigid_damping: 5.0e+4          # N s/m per half sleeper
    end_sleeper_stiffness_factor: 1.0
wheel:
  mass: 1500.0                     # kg
  static_load: 7.5e+4              # N
  speed: 27.777777777777779        # m/s (100 km/h)
  contact: linear
  contact_stiffness: 1.028e+9      # N/m
  entry_bay: 10.5                  # x = 6.3 m
  exit_bay: 30.5                   # x = 18.3 m: 12 m of travel
solver:
  method: modal
  n_modes: 80
  residual: true
  integrator: exponential
  start: rest                      # the peer codes start from the static state: the same case, transient included
  time_step: 5.0e-5                # s
evaluation:
  first_sleeper: 15
  last_sleeper: 26
