# HRP-4 pushed sideways while walking (footstep adaptation, paper sections 5.3 and 7.2).
#
# Flat ground, 0.3 m/s (T = 0.94 s: 0.70 s single + 0.24 s double support, L = 0.282 m).
# At t = 5.0 s, in the single support on the right foot (4.76-5.46 s), the base is pushed
# by 60 N toward +y for 0.1 s: 6 N s on 38 kg, 0.16 m/s sideways, which moves the capture
# point by about 0.16 / sqrt(9.81 / 0.76) = 0.044 m, more than the 0.04 m half-width of the
# ZMP region: the swinging left foot has to land further out (the kinematic box leaves
# 0.06 m), as the paper's running pushes of 75 N (7.5 N s) do at a larger scale.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: recovers from the push and walks on.
# - min_progress_m 3.2: as hrp4_walk_flat over 14 s (support foot at x ~ 3.8 m); the push is
#   lateral.
# - max_speed_error_mps 0.14: mean over 7-14 s, after the recovery (as hrp4_walk_flat).
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, eq. (11), as hrp4_walk_flat.
name: hrp4_push_walk
robot: hrp4
duration_s: 14.0

command:
  - {t_s: 0.0, vx_mps: 0.3}

pushes:
  - {t_s: 5.0, duration_s: 0.1, force_N: [0.0, 60.0, 0.0]}

criteria:
  no_fall: true
  min_progress_m: 3.2
  max_speed_error_mps: 0.14
  max_com_height_error_m: 0.05
