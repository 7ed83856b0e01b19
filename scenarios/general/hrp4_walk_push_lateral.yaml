# HRP-4 walking at 0.3 m/s on flat ground, pushed by (0, 100, 0) N, sideways, for 0.1 s at t = 5 s (in a
# single support), with the robot's defaults: the MPC sees the push through the state estimate
# and adapts the footsteps.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the push is withstood and the robot walks on.
# - min_progress_m 3.2: 0.3 m/s for 14 s less the start; a robot that stops or falls misses it.
# - max_speed_error_mps 0.14: mean |CoM speed - command| over the second half.
# - max_com_height_error_m 0.05: walking at its reference height, recovery steps included.
name: hrp4_walk_push_lateral
robot: hrp4
duration_s: 14.0

command:
  - {t_s: 0.0, vx_mps: 0.3}

pushes:
  - {t_s: 5.0, duration_s: 0.1, force_N: [0.0, 100.0, 0.0]}

criteria:
  no_fall: true
  min_progress_m: 3.2
  max_speed_error_mps: 0.14
  max_com_height_error_m: 0.05
