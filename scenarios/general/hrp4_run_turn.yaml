# HRP-4 running along a curve: walking at 0.3 m/s, running at 1.0 m/s from t = 4 s, turning at
# 0.15 rad/s from t = 6 s (paper section 5: the footsteps' headings follow the yaw rate), with
# the robot's defaults.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the switch to running and the curve without a fall.
# - min_progress_m 5.0: the CoM's distance from its start along the path's chord: a robot that
#   falls in the first flights or in the curve stays short of it.
# - max_com_height_error_m 0.16: the running bounce, as in hrp4_walk_to_run.
# (No speed criterion: the world x speed is not the commanded vx along a curve.)
name: hrp4_run_turn
robot: hrp4
duration_s: 10.0

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 4.0, vx_mps: 1.0}
  - {t_s: 6.0, vx_mps: 1.0, yaw_rate_radps: 0.15}

criteria:
  no_fall: true
  min_progress_m: 5.0
  max_com_height_error_m: 0.16
