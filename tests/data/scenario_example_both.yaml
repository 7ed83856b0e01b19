name: stairs-walk-run        # optional; default: the file's stem
robot: hrp4                  # hrp4 | op3
duration_s: 30.0             # simulated time
seed: 0                      # optional; every random choice derives from it

terrain:                     # optional; default: flat ground at z = 0
  patches:                   # horizontal patches (world of stairs): the top
    - {x_m: [-1.0, 2.0], y_m: [-1.5, 1.5], z_m: 0.0}   # face of a box
    - {x_m: [2.0, 2.3],  y_m: [-1.5, 1.5], z_m: 0.06}
  ramps:                     # tilted rectangles: height z_m at x_m[0],
    - {x_m: [4.0, 5.0], y_m: [-1.5, 1.5], z_m: 0.0, slope_deg: 8.0}  # rising along +x
  overhangs:                 # boxes above the path; the robot must pass
    - {x_m: [6.0, 6.6], y_m: [-1.5, 1.5], z_m: [1.25, 1.6]}  # below, untouched

# The gait comes from exactly one of `command` or `footsteps`.
command:                     # velocity-driven planner (paper section 6);
  - {t_s: 0.0, vx_mps: 0.3}  # piecewise constant from t_s on; optional
  - {t_s: 16.0, vx_mps: 1.15, com_height_m: 0.70}  # vy_mps, yaw_rate_radps
planner:                     # optional overrides of the robot's defaults
  alpha: 0.4
  T_bar_s: 0.9
  L_bar_m: 0.3
  L_max_m: 0.35

footsteps:                   # explicit plan; each is the step that lands on
  - {x_m: 0.15, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.70}
  - {x_m: 0.30, y_m: 0.09, yaw_rad: 0.0, single_support_s: 0.3, transition_s: 0.15, mode: run}
                             # transition_s is double support (walk) or flight
                             # (run); z comes from the terrain; com_height_m
                             # and yaw_rad are optional

com_height_m: 0.70           # optional default reference CoM height over the ZMP

pushes:                      # external forces on the robot's base
  - {t_s: 6.0, duration_s: 0.1, force_N: [50, 75, 0]}

criteria:                    # all optional; the scenario passes when all hold
  no_fall: true              # only the feet touch the ground and the base
                             # stays above a robot-specific height, to the end
  min_progress_m: 6.0        # CoM x at the end minus CoM x at the start
  no_overhang_contact: true
  max_com_height_error_m: 0.05   # plant CoM height vs. the MPC's reference
  max_speed_error_mps: 0.15      # mean |CoM x speed - commanded vx| over the
                                 # last half of the run (command scenarios)

mpc: {}                      # optional overrides (delta_s, horizons, weights, solver)
plant: {}                    # optional overrides (physics rate, friction, gui)
