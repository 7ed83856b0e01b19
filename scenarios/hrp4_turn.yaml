# HRP-4 walking along a curve: a velocity command with a yaw rate (paper section 5: footsteps
# of varying orientation couple x and y through the rotation, one QP).
#
# Flat ground, 0.3 m/s forward throughout (T = 0.94 s, L = 0.282 m); from 3 s to 10.85 s a
# yaw rate of 0.2 rad/s, a turn of radius 1.5 m: each step started in that window turns the
# next footstep by 0.2 x 0.94 = 0.188 rad; eight steps, 1.50 rad (86 deg) in all; then
# straight on along the new heading (about +y).
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the turning steps (feet yawed by up to 11 deg from one step to the next).
# - min_progress_m 1.8: x covers the straight start (~0.8 m) and the turn (~1.5 m, the
#   radius), ~2.3 m; a gait that falls or stalls stays short.
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, eq. (11), as hrp4_walk_flat.
# No speed criterion: it compares the CoM's world x speed with vx, which is along the heading,
# so a correct turn would fail it.
name: hrp4_turn
robot: hrp4
duration_s: 14.0

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 3.0, vx_mps: 0.3, yaw_rate_radps: 0.2}
  - {t_s: 10.85, vx_mps: 0.3}

criteria:
  no_fall: true
  min_progress_m: 1.8
  max_com_height_error_m: 0.05
