# Paper section 8: the experiment on the ROBOTIS OP3: walking on the floor, under an
# overhanging obstacle (lowering the CoM) and onto slightly elevated ground.
#
# Velocity-driven plan (section 6) with the paper's alpha = 0.4 m/s, T_bar = 0.6 s,
# L_bar = 0.07 m, L_max = 0.15 m and a reference velocity of 0.12 m/s: T = 0.596 s (0.6 s with
# the 0.025 s time quantum), L = 0.072 m, walking; feet 0.09 m apart (the robot's default).
# The paper's MPC parameters for the OP3 (delta 0.025 s, f_min 5 N, d_z 0.05 m, d_a 0.3 x
# 0.05 m, l 0.1 m) are the robot's defaults; reference CoM height 0.22 m (the robot's).
#
# Terrain (the paper gives no dimensions): the floor, an overhang over x in [0.6, 0.8] m, and
# from x = 1.3 m ground raised by 0.02 m ("slightly elevated").
# The overhang's bottom is at 0.46 m: the head top (0.242 m above the CoM) at h = 0.22 m
# would reach 0.462 m, so the robot must crouch below h = 0.218 m to pass; the planner lowers
# h to 0.46 - 0.255 (head clearance) = 0.205 m under it, and back up after.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall, no_overhang_contact: the walk, the crouch and the step up without a fall, and
#   the head passes below the overhang.
# - min_progress_m 2.3: the plan covers 0.12 m/s over the ~24 s after the first weight
#   shift, ~2.8 m, ending on the raised ground; a gait stopped at the overhang or at the
#   step (x < 1.3 m), or a fall, fails.
# - max_speed_error_mps 0.06: mean speed error over the last 12.5 s, half the commanded
#   0.12 m/s: the CoM must keep walking at about the commanded speed.
# - max_com_height_error_m 0.025: max |CoM z - (z_z + h)|, the reference of eq. (11)
#   (0.22 m, the crouch and back): 0.003 m on the VH-IP model; the 5 cm of the HRP-4 files
#   scaled to the OP3; a robot that does not crouch misses it by 0.06 m.
name: op3_experiment
robot: op3
duration_s: 25.0

terrain:
  patches:
    - {x_m: [-0.5, 1.3], y_m: [-0.5, 0.5], z_m: 0.0}
    - {x_m: [1.3, 4.0], y_m: [-0.5, 0.5], z_m: 0.02}
  overhangs:
    - {x_m: [0.6, 0.8], y_m: [-0.5, 0.5], z_m: [0.46, 0.6]}

command:
  - {t_s: 0.0, vx_mps: 0.12}
planner:
  alpha: 0.4
  T_bar_s: 0.6
  L_bar_m: 0.07
  L_max_m: 0.15

criteria:
  no_fall: true
  no_overhang_contact: true
  min_progress_m: 2.3
  max_speed_error_mps: 0.06
  max_com_height_error_m: 0.025
