# HRP-4 walking on flat ground from a velocity command: the default scenario (what `ismpc run`
# runs without a file).
#
# The velocity-driven planner of paper section 6 with the robot's defaults (alpha = 0.4 m/s,
# T_bar = 0.9 s, L_bar = 0.3 m, L_max = 0.35 m, as in section 7.3): 0.3 m/s gives T = 0.94 s
# and L = 0.282 m, walking, feet 0.25 m apart; reference CoM height the robot's stance 0.76 m.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall.
# - min_progress_m 2.6: after a 1 s weight shift and a first step on the spot the plan
#   advances 0.282 m per 0.94 s; at 12 s the support foot is at x ~ 3.1 m; a stalled or
#   falling gait stays short.
# - max_speed_error_mps 0.14: mean over 6-12 s of |CoM x speed - 0.3 m/s|; the CoM speed
#   swings within each step (0.076 m/s on the VH-IP model itself); a robot walking at half
#   the commanded speed fails it.
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, the reference of eq. (11); 0 on the
#   VH-IP model at a constant h, a sagging or bouncing robot exceeds 5 cm.
name: hrp4_walk_flat
robot: hrp4
duration_s: 12.0

command:
  - {t_s: 0.0, vx_mps: 0.3}

criteria:
  no_fall: true
  min_progress_m: 2.6
  max_speed_error_mps: 0.14
  max_com_height_error_m: 0.05
