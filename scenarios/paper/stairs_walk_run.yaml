# Paper section 7.3: HRP-4 walking and running in a world of stairs, with an overhang.
#
# Velocity-driven plan (section 6) with the paper's planner parameters alpha = 0.4 m/s,
# T_bar = 0.9 s, L_bar = 0.3 m, L_max = 0.35 m; command 0.3 m/s, raised to 1.15 m/s at 16 s.
# 0.3 m/s gives T = 0.943 s (0.94 s with the 0.01 s time quantum) and L = 0.282 m: walking;
# 1.15 m/s gives T = 0.426 s (0.43 s) and L = 0.49 m > L_max: running. The paper reports
# 0.74 s + 0.2 s (walk) and 0.24 s + 0.2 s (run) phase splits; this file keeps the robot's
# double_support_fraction 0.25 (0.70 s + 0.24 s walking, 0.32 s + 0.11 s running).
#
# Terrain (the paper gives no dimensions): two 0.1 m risers up and two down, then the
# overhang, all while walking; the command switch and the run come on the flat floor after it.
# Treads are 0.564 m = 2 L long with their edges half-way between the planned footsteps
# (x = 0.282 k m), so each tread holds one footstep of each foot, every swing climbs or
# descends one riser, and each foot clears both tread edges by 0.031 m.
#   floor   x < 0.705 m           z = 0
#   tread 1 x in [0.705, 1.269]   z = 0.1
#   tread 2 x in [1.269, 1.833]   z = 0.2 (top)
#   tread 3 x in [1.833, 2.397]   z = 0.1
#   floor   x > 2.397 m           z = 0 (running from x = 4.5 m, t = 16.04 s, to the end)
# The overhang over x in [2.7, 3.2] m has its bottom at 1.33 m: the head (0.685 m above the
# CoM) at h = 0.70 m would reach 1.385 m, so the robot must crouch; the planner caps h at
# 1.33 - 0.75 (head clearance with 0.065 m margin) = 0.58 m under it and blends back to
# 0.70 m over two steps before and after (footsteps 7-13, stood up before the switch). The
# crouch thus begins on tread 3: h is 0.66 m and 0.62 m for the last two steps down, and the
# robot lands on the floor at h = 0.58 m. HRP-4's legs reach this crouch at the 0.28 m stride
# only with the chest leaned forward (up to 25 deg, robots/hrp4/robot.yaml `crouch`) and the
# rear heel lifted at the end of each crouched double support: upright and flat-footed, the
# stance and rear ankles meet their -56.7 deg dorsiflexion limit.
# In PyBullet with ideal drives and ground-truth state (--controllers inprocess, friction 1) the
# robot walked up, over the top, down and under the overhang to the switch at 16 s and ran to the
# end: 19.63 m, every criterion met; the heading correction (robots/hrp4/robot.yaml
# heading_time_constant_s) kept it on its line (without it the robot turned by 12 deg, drifted
# 0.9 m sideways and ran at 0.93 m/s). In the drive-limited plant on the state estimate it falls
# at 5.82 s, on the stairs (the base below 0.4 m): README "Status", docs/physics.md.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall, no_overhang_contact: stairs, crouch and walk-to-run transition without a fall,
#   and the head passes below the overhang.
# - min_progress_m 17.0: the plan covers ~4.5 m walking by 16 s, then ~1.15 m/s x 14 s =
#   16 m running, ~20.5 m in all; a gait that never reaches the commanded running speed
#   (e.g. stuck at 0.8 m/s) or falls stays short of 17 m.
# - max_speed_error_mps 0.2: over 15-30 s, mostly running at 1.15 m/s; allows for the
#   speed swing within each running step and the transient after the switch at 16 s
#   (0.079 m/s on the VH-IP model).
# - max_com_height_error_m 0.14: max |CoM z - (z_z + h)|, the reference of eq. (11), which
#   steps with the treads and the crouch; with the running bounce the VH-IP model itself
#   reaches 0.094 m; 5 cm more for the physics. A collapsing or stumbling robot exceeds it.
name: stairs_walk_run
robot: hrp4
duration_s: 30.0
com_height_m: 0.70

terrain:
  patches:
    - {x_m: [-1.0, 0.705], y_m: [-1.0, 1.0], z_m: 0.0}
    - {x_m: [0.705, 1.269], y_m: [-1.0, 1.0], z_m: 0.1}
    - {x_m: [1.269, 1.833], y_m: [-1.0, 1.0], z_m: 0.2}
    - {x_m: [1.833, 2.397], y_m: [-1.0, 1.0], z_m: 0.1}
    - {x_m: [2.397, 26.0], y_m: [-1.0, 1.0], z_m: 0.0}
  overhangs:
    - {x_m: [2.7, 3.2], y_m: [-1.0, 1.0], z_m: [1.33, 1.5]}

command:
  - {t_s: 0.0, vx_mps: 0.3}
  - {t_s: 16.0, vx_mps: 1.15}
planner:
  alpha: 0.4
  T_bar_s: 0.9
  L_bar_m: 0.3
  L_max_m: 0.35
  max_command_accel_mps2: 0    # the paper's plan: the command's steps are planned at once

criteria:
  no_fall: true
  no_overhang_contact: true
  min_progress_m: 17.0
  max_speed_error_mps: 0.2
  max_com_height_error_m: 0.14
