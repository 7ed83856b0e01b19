# HRP-4 running over two ramps of +4 and -4 deg: paper section 9.1's plan and terrain layout
# (scenarios/paper/run_ramps.yaml) with the ramps at half the paper's slope.
#
# Same velocity-driven plan: command 0.35 m/s, 1.1 m/s from 4 s (running: 0.29 s support +
# 0.10 s flight, 0.429 m strides), 0.35 m/s from 9.2 s. Same terrain layout, with the ramps and
# the top 0.858 m = 2 L long, edges half-way between the planned running footsteps:
#   floor       x < 3.0085 m                z = 0
#   ramp up     x in [3.0085, 3.8665]       +4 deg, z = 0 -> 0.059997 m
#   top         x in [3.8665, 4.7245]       z = 0.059997 m
#   ramp down   x in [4.7245, 5.5825]       -4 deg, z = 0.059997 -> 0
#   floor       x > 5.5825 m                z = 0
#
# In PyBullet (README, Physics) it passes at the frictions 0.98-1.02 (8.80-8.85 m), through the
# tilted-surface model of section 9 in world coordinates (fmus/mpc/horizontal.py); the stance
# ankle still meets its -56.7 deg dorsiflexion limit late in the up-ramp stances. The same plan
# with +/-5 deg ramps passes at five frictions of five, with +/-6 deg at three, and with the
# paper's +/-8 deg at one (run_ramps.yaml, with its plant feedback settings, at four).
#
# Criteria: as run_ramps.yaml (no_fall, min_progress_m 8.0, max_speed_error_mps 0.2 over
# 8-16 s, max_com_height_error_m 0.14 about z_z + h).
name: hrp4_run_ramps_4deg
robot: hrp4
duration_s: 16.0
com_height_m: 0.70

terrain:
  patches:
    - {x_m: [-1.0, 3.0085], y_m: [-1.0, 1.0], z_m: 0.0}
    - {x_m: [3.8665, 4.7245], y_m: [-1.0, 1.0], z_m: 0.059997}
    - {x_m: [5.5825, 14.0], y_m: [-1.0, 1.0], z_m: 0.0}
  ramps:
    - {x_m: [3.0085, 3.8665], y_m: [-1.0, 1.0], z_m: 0.0, slope_deg: 4.0}
    - {x_m: [4.7245, 5.5825], y_m: [-1.0, 1.0], z_m: 0.059997, slope_deg: -4.0}

command:
  - {t_s: 0.0, vx_mps: 0.35}
  - {t_s: 4.0, vx_mps: 1.1}
  - {t_s: 9.2, vx_mps: 0.35}
planner:
  alpha: 0.4
  T_bar_s: 0.7
  L_bar_m: 0.3
  L_max_m: 0.35
  max_command_accel_mps2: 0    # the paper's plan: the command's steps are planned at once

criteria:
  no_fall: true
  min_progress_m: 8.0
  max_speed_error_mps: 0.2
  max_com_height_error_m: 0.14
