# ROBOTIS OP3 walking at 0.12 m/s (op3_walk.yaml's command), pushed sideways by (0, 8, 0) N for
# 0.1 s at t = 6 s, with the robot's defaults. 0.8 N s gives the 3.2 kg robot about 0.25 m/s
# sideways, as 100 N for 0.1 s gives HRP-4.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the push is withstood and the robot walks on.
# - min_progress_m 1.4: as op3_walk (0.12 m/s for 15 s less the start).
# - max_speed_error_mps 0.06: over the second half, half the command.
# - max_com_height_error_m 0.025: walking at its reference height.
name: op3_walk_push
robot: op3
duration_s: 15.0

command:
  - {t_s: 0.0, vx_mps: 0.12}

pushes:
  - {t_s: 6.0, duration_s: 0.1, force_N: [0.0, 8.0, 0.0]}

criteria:
  no_fall: true
  min_progress_m: 1.4
  max_speed_error_mps: 0.06
  max_com_height_error_m: 0.025
