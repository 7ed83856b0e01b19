# Explicit running footsteps written as a user would, with the robot's defaults: no planner,
# MPC or plant key (compare run_flat.yaml, which sets the paper's 0.18 m foot distance). One
# walking footstep, then twenty running footsteps 0.3 m apart with 0.3 s single support and
# 0.15 s flight (0.67 m/s), then three walking footsteps to stop; feet at +/-0.125 m (HRP-4's
# default foot distance 0.25 m).
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: twenty running steps with flights and the stop, without a fall.
# - min_progress_m 6.0: the plan ends standing at x = 6.8 m; a gait that falls in the first
#   flights stays far short of it.
# - max_com_height_error_m 0.16: the running bounce (0.12 m on the VH-IP model itself).
name: hrp4_run_footsteps
robot: hrp4
duration_s: 15.0

footsteps:
  - {x_m: 0.15, y_m: 0.125, single_support_s: 0.5, transition_s: 0.2, mode: walk}
  - {x_m: 0.45, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 0.75, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.05, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.35, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.65, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.95, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.25, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.55, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.85, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.15, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.45, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.75, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.05, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.35, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.65, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.95, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.25, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.55, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.85, y_m: -0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 6.15, y_m: +0.125, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 6.45, y_m: -0.125, single_support_s: 0.4, transition_s: 0.2, mode: walk}
  - {x_m: 6.65, y_m: +0.125, single_support_s: 0.5, transition_s: 0.2, mode: walk}
  - {x_m: 6.80, y_m: -0.125, single_support_s: 0.5, transition_s: 0.2, mode: walk}

criteria:
  no_fall: true
  min_progress_m: 6.0
  max_com_height_error_m: 0.16
