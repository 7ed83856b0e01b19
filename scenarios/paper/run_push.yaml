# Paper section 7.2 (push recovery, Supplementary Video S1): HRP-4 running on flat ground
# and pushed twice while running, by (50, 75, 0) N and then (0, 75, 0) N, each for 0.1 s.
# "By adapting the footstep positions the robot can withstand the disturbances and proceed
# with the running gait. The same pushes would destabilize the robot if step adaptation was
# removed": run this file with `--set mpc.footstep_adaptation=false` to see that.
#
# The gait is run_flat.yaml's (keep the two footstep lists identical): one walking footstep,
# then 0.3 m running steps of 0.3 s support and 0.15 s flight at h = 0.70 m, then three
# walking footsteps to stop. Running lasts from t = 2.4 s to 11.4 s; the pushes come at
# t = 5.42 s and t = 8.57 s, each inside a flight (5.40-5.55 s, 8.55-8.70 s), 3 s apart so
# that the first one is absorbed before the second.
# Each gives the 38 kg robot about 7.5 N s / 38 kg = 0.2 m/s sideways (and the first also
# 0.13 m/s forward); the lateral kinematic box leaves +/-0.06 m of footstep adaptation.
#
# Why in a flight (measured in PyBullet, docs/physics.md):
# the MPC integrates its own model, so it reacts to a push only through a measurement. A push
# in a single support (tried at 5.15 s and 8.3 s) is absorbed by the stiff stance leg within
# that stance: at the next flight the measured lateral velocity is again within 0.03 m/s of
# the MPC's, so the MPC never sees it and pinned footsteps pass as well (5 of 5 frictions). In
# a flight no stance leg can take the push: the robot lands with the velocity it gave, and the
# plant's flight_com_vy_gain (1 by default, not set here) sets the MPC's lateral velocity to the
# measured one on each flight tick (clean: no force but gravity acts then). With it, at frictions 0.98-1.02, all five runs pass,
# with --set mpc.footstep_adaptation=false all five fall (6.8-7.4 s: QP-xy turns infeasible in
# the first push's flight and falls back), and run_flat with pinned footsteps
# passes all five: the pushes make the difference, as in the paper (measured before the plant
# had drive limits and sensors; docs/physics.md has today's numbers). Along x the same gain is 0: the measured forward velocity of each flight differs from the MPC's by about 0.07 m/s, a
# steady offset that pinned footsteps cannot follow (run_push pinned then falls before the
# first push at 2 of 5 frictions). On the model plant the file passes, and fails without
# adaptation.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: withstands both pushes to the end (on the model plant, without footstep adaptation it falls).
# - min_progress_m 6.0: as run_flat (the plan ends standing at x = 6.8 m); the pushes are
#   mostly lateral, so a recovering robot loses little forward progress.
# - max_com_height_error_m 0.18: as run_flat (0.121 m on the VH-IP model), with 2 cm more
#   for the recovery steps.
name: run_push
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

pushes:                        # on the base, world frame, in running flights
  - {t_s: 5.42, duration_s: 0.1, force_N: [50.0, 75.0, 0.0]}
  - {t_s: 8.57, duration_s: 0.1, force_N: [0.0, 75.0, 0.0]}

planner:
  foot_distance_m: 0.18        # standing feet at +/-0.09 m, like the footsteps
mpc:
  lateral_displacement_m: 0.18 # l of eq. (15) = the planned lateral stride

criteria:
  no_fall: true
  min_progress_m: 6.0
  max_com_height_error_m: 0.18
