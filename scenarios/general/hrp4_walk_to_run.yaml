# A user's first running test: HRP-4 walks at 0.3 m/s and the command steps to 1.0 m/s at
# t = 4 s, on flat ground, with the robot's defaults (no planner, MPC or plant key). The
# velocity planner (paper section 6) turns the faster command into running steps with flights.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the switch from walking to running and 6 s of running without a fall.
# - min_progress_m 5.2: 1.2 m walking, the ramp to 1.0 m/s (the planner follows the command's step
#   at the robot's max_command_accel_mps2, 0.5 m/s^2) and about 4.5 m running (the plan: 5.78 m); a
#   robot that falls in the first flights, or never speeds up, stays far short of it.
# - max_speed_error_mps 0.2: mean |CoM speed - command| over the second half, at most a fifth of
#   the 1.0 m/s asked.
# - max_com_height_error_m 0.16: running bounces the CoM around its reference by up to 0.12 m on
#   the VH-IP model itself.
name: hrp4_walk_to_run
robot: hrp4
duration_s: 10.0

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 4.0, vx_mps: 1.0}

criteria:
  no_fall: true
  min_progress_m: 5.2
  max_speed_error_mps: 0.2
  max_com_height_error_m: 0.16
