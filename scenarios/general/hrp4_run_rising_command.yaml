# HRP-4 speeding up as a joystick would ask it: walking at 0.3 m/s, then the command rises by
# 0.2 m/s every 0.5 s from t = 3 s to 1.3 m/s, on flat ground, with the robot's defaults.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: walking, the rise through the walk-to-run switch and running at 1.3 m/s.
# - min_progress_m 7.0: 0.9 m walking, about 1.8 m while speeding up and 6 m at 1.3 m/s.
# - max_speed_error_mps 0.25: over the second half (1.3 m/s asked), at most a fifth of it.
# - max_com_height_error_m 0.16: the running bounce, as in hrp4_walk_to_run.
name: hrp4_run_rising_command
robot: hrp4
duration_s: 10.0

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 3.0, vx_mps: 0.5}
  - {t_s: 3.5, vx_mps: 0.7}
  - {t_s: 4.0, vx_mps: 0.9}
  - {t_s: 4.5, vx_mps: 1.1}
  - {t_s: 5.0, vx_mps: 1.3}

criteria:
  no_fall: true
  min_progress_m: 7.0
  max_speed_error_mps: 0.25
  max_com_height_error_m: 0.16
