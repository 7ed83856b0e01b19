# ROBOTIS OP3 walking on flat ground from a velocity command.
#
# The robot's planner defaults (paper section 8: alpha = 0.4 m/s, T_bar = 0.6 s,
# L_bar = 0.07 m, L_max = 0.15 m) and MPC parameters; 0.12 m/s gives T = 0.6 s (0.45 s single
# + 0.15 s double support) and L = 0.072 m, feet 0.09 m apart, CoM height 0.22 m.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall.
# - min_progress_m 1.4: after the 0.6 s weight shift and a first step on the spot the plan
#   advances 0.072 m per 0.6 s: the support foot is at x ~ 1.7 m at 15 s.
# - max_speed_error_mps 0.06: mean over 7.5-15 s of |CoM x speed - 0.12 m/s|, half the
#   command (0.037 m/s on the VH-IP model).
# - max_com_height_error_m 0.025: max |CoM z - (z_z + h)|, eq. (11): the 5 cm of the HRP-4
#   files scaled to the OP3.
name: op3_walk
robot: op3
duration_s: 15.0

command:
  - {t_s: 0.0, vx_mps: 0.12}

criteria:
  no_fall: true
  min_progress_m: 1.4
  max_speed_error_mps: 0.06
  max_com_height_error_m: 0.025
