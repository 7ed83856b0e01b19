# HRP-4 running, then stopping and standing: walking at 0.3 m/s, running at 1.0 m/s from
# t = 4 s, the command 0 at t = 8 s; the robot must come back to walking and stand until 12 s,
# with the robot's defaults.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the run, the deceleration through the run-to-walk switch, and standing.
# - min_progress_m 4.6: the plan ends at 5.5 m (1.2 m walking, the run and the steps of the stop,
#   which the planner ramps down at the robot's max_command_accel_mps2, 0.5 m/s^2, over 2 s).
# - max_speed_error_mps 0.32: over the second half, 2 s of running at 1.0 m/s and 4 s of
#   standing; the planned 2 s ramp down from 1.0 m/s alone is 0.17 of it (0.28 measured on the
#   MPC's own model), and a robot that does not stop is at 0.67 (one standing still fails
#   min_progress_m).
# - max_com_height_error_m 0.16: the running bounce, as in hrp4_walk_to_run.
name: hrp4_run_stop
robot: hrp4
duration_s: 12.0

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 4.0, vx_mps: 1.0}
  - {t_s: 8.0, vx_mps: 0.0}

criteria:
  no_fall: true
  min_progress_m: 4.6
  max_speed_error_mps: 0.32
  max_com_height_error_m: 0.16
