# HRP-4 walking up and down a staircase of three 0.08 m steps from a velocity command.
#
# Velocity-driven planner (paper section 6) with the robot's defaults: 0.3 m/s gives
# T = 0.94 s and L = 0.282 m, walking; footstep k of the plan is at x = 0.282 k m (k = 0 the
# first support foot, at the start). Each tread is 0.564 m = 2 L long with its edges half-way
# between planned footsteps: one footstep of each foot per tread, every swing climbs or
# descends one 0.08 m riser, each foot clears both tread edges by 0.031 m (the foot is
# 0.22 m long; a shorter stride than the foot could not cross a riser).
#   floor     x < 0.705 m          z = 0
#   steps up  [0.705, 1.269], [1.269, 1.833]   z = 0.08, 0.16
#   top       [1.833, 2.961]                   z = 0.24 (four footsteps)
#   steps down [2.961, 3.525], [3.525, 4.089]  z = 0.16, 0.08
#   floor     x > 4.089 m          z = 0 (reached at t ~ 15 s)
# The reference CoM height is 0.68 m, below the 0.76 m stance, so that the stance knee can bend
# further when the CoM goes down a riser; the swing apex is 0.09 m above the higher tread.
# Before each step down the rear foot lifts its heel about its toe edge (toe_off), from the
# instant the ZMP passes that edge to its lift-off.
# In PyBullet the robot climbs, crosses the top tread, descends the three risers and walks on
# the floor: 5.0 m in 18 s, CoM height error 0.015 m, speed error 0.085 m/s; the soles on the
# ground stay within 0.5 deg of their planned tilt (no rocking about a sole edge).
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: up, across and down without a fall (a toe caught on a riser or a missed
#   tread ends the run).
# - min_progress_m 4.3: at 18 s the support foot is at x ~ 5.1 m, on the floor past the last
#   riser; a gait stopped on the stairs (x < 4.09 m) fails.
# - max_speed_error_mps 0.14: mean over 9-18 s, the descent and the floor (0.077 m/s on
#   the VH-IP model, 0.085 m/s in PyBullet).
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, the reference of eq. (11), which
#   steps with the treads while the CoM moves smoothly: 0.015 m on the VH-IP model and in
#   PyBullet.
name: hrp4_stairs
robot: hrp4
duration_s: 18.0
com_height_m: 0.68           # below the stance 0.76 m: knee room for the steps down

terrain:
  patches:
    - {x_m: [-1.0, 0.705], y_m: [-1.0, 1.0], z_m: 0.0}
    - {x_m: [0.705, 1.269], y_m: [-1.0, 1.0], z_m: 0.08}
    - {x_m: [1.269, 1.833], y_m: [-1.0, 1.0], z_m: 0.16}
    - {x_m: [1.833, 2.961], y_m: [-1.0, 1.0], z_m: 0.24}
    - {x_m: [2.961, 3.525], y_m: [-1.0, 1.0], z_m: 0.16}
    - {x_m: [3.525, 4.089], y_m: [-1.0, 1.0], z_m: 0.08}
    - {x_m: [4.089, 8.0], y_m: [-1.0, 1.0], z_m: 0.0}

command:
  - {t_s: 0.0, vx_mps: 0.3}

planner:
  swing_height_m: 0.09         # swing apex above the higher tread: toes clear the risers

criteria:
  no_fall: true
  min_progress_m: 4.3
  max_speed_error_mps: 0.14
  max_com_height_error_m: 0.05
