# HRP-4 crouching to walk under an overhang (paper sections 6 and 7.3: the reference CoM height
# is "locally modified in order to let the robot pass below the overhanging obstacle").
#
# Flat ground, 0.3 m/s (T = 0.94 s, L = 0.282 m, the robot's planner defaults), nominal CoM
# height the robot's stance 0.76 m. The overhang over x in [1.6, 2.4] m has its bottom at
# 1.40 m: the head top (0.685 m above the CoM) at 0.76 m would reach 1.445 m, 4.5 cm into
# it. The planner caps h at 1.40 - 0.75 (head clearance with a 0.065 m margin) = 0.65 m for
# the steps under it and blends from and back to 0.76 m over two steps before and after.
# 0.65 m is a crouch the legs reach with flat feet at this stride (with the trunk upright the
# ankle pitch limit of -56.7 deg bounds it near 0.64 m); the chest leans forward 12.5 deg at it
# (robots/hrp4/robot.yaml `crouch`: 0 at h = 0.72 m to 25 deg at 0.58 m); a deeper crouch also
# lifts the rear heel in the double support (paper/stairs_walk_run crouches to 0.58 m).
# In PyBullet: 3.78 m, CoM height error 0.007 m, no overhang contact.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall, no_overhang_contact: the head passes below the overhang (a robot that does not
#   crouch, or crouches too little, touches it).
# - min_progress_m 3.2: at 14 s the support foot is at x ~ 3.8 m, past the overhang.
# - max_speed_error_mps 0.14: mean over 7-14 s, the crouched steps and standing up again.
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, the reference of eq. (11), which
#   goes 0.76 -> 0.65 -> 0.76 m; a robot that does not crouch misses it by 0.11 m.
name: hrp4_overhang
robot: hrp4
duration_s: 14.0

terrain:
  overhangs:
    - {x_m: [1.6, 2.4], y_m: [-1.0, 1.0], z_m: [1.40, 1.55]}

command:
  - {t_s: 0.0, vx_mps: 0.3}

criteria:
  no_fall: true
  no_overhang_contact: true
  min_progress_m: 3.2
  max_speed_error_mps: 0.14
  max_com_height_error_m: 0.05
