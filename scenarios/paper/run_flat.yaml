# Paper section 7.2: HRP-4 running on flat ground.
#
# Explicit footsteps, as in the paper: "an initial walking step is performed in preparation for
# running", then footsteps 0.3 m apart along x with 0.3 s single support and 0.15 s flight
# (0.67 m/s), reference CoM height h = 0.70 m throughout. Here: the footstep at x = 0.15 m is
# reached and left by walking (0.5 s single + 0.2 s double support, as in 7.1), twenty running
# footsteps follow (x = 0.45 .. 6.15 m, running from t = 2.4 s to 11.4 s), then three walking
# footsteps (strides 0.3, 0.2, 0.15 m) stop the robot, which stands at x = 6.8 m from
# t = 13.4 s. Feet at +/-0.09 m with l = 0.18 m, as in walk_variable_height.yaml (see there).
# The paper's arm swing in running belongs to the kinematic controller (HRP-4's arm_swing in
# robots/hrp4/robot.yaml), not to this file.
#
# In PyBullet (README, Physics), with --controllers inprocess, the file passes: the twenty running
# steps and the stop without a fall, 6.75-6.78 m at frictions 0.97-1.03 (the heading correction
# anchors the IK's world at the measured stance sole, so the robot stays on the plan; the MPC's
# vertical velocity pulled to the measured one on running stances, plant.running_stance_vz_gain
# 0.6 by default, keeps 19 of the 20 flights airborne, 13 without it).
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: twenty running steps with flight phases and the stop, without a fall.
# - min_progress_m 6.0: the CoM ends near x = 6.8 m; a gait that falls or stalls in the
#   first running steps stays far short of it.
# - max_com_height_error_m 0.16: max |CoM z - (z_z + h)|, the reference of eq. (11):
#   running moves the CoM up and down around it (absorption, generation, flight) by up to
#   0.121 m on the VH-IP model itself; 4 cm more for the physics. A collapsing or
#   stumbling robot exceeds it.
name: run_flat
robot: hrp4
duration_s: 15.0
com_height_m: 0.70

footsteps:
  # reached and left by walking: a double support follows its single support
  - {x_m: 0.15, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}
  # running: 0.3 m apart, 0.3 s support then 0.15 s flight
  - {x_m: 0.45, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 0.75, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.05, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.35, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.65, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.95, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.25, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.55, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 2.85, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.15, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.45, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 3.75, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.05, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.35, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.65, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 4.95, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.25, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.55, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 5.85, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 6.15, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  # stopping: walking steps of decreasing length
  - {x_m: 6.45, y_m: -0.09, single_support_s: 0.4, transition_s: 0.2, mode: walk}
  - {x_m: 6.65, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}
  - {x_m: 6.80, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}

planner:
  foot_distance_m: 0.18        # standing feet at +/-0.09 m, like the footsteps
mpc:
  lateral_displacement_m: 0.18 # l of eq. (15) = the planned lateral stride

criteria:
  no_fall: true
  min_progress_m: 6.0
  max_com_height_error_m: 0.16
