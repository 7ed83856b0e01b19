# Paper section 7.2 (push recovery, Supplementary Video S1): HRP-4 running on flat ground
# and pushed twice while running, by (50, 75, 0) N and then (0, 75, 0) N, each for 0.1 s.
# "By adapting the footstep positions the robot can withstand the disturbances and proceed
# with the running gait. The same pushes would destabilize the robot if step adaptation was
# removed": run this file with `--set mpc.footstep_adaptation=false` to see that.
#
# The gait is run_flat.yaml's (keep the two footstep lists identical): one walking footstep,
# then 0.3 m running steps of 0.3 s support and 0.15 s flight at h = 0.70 m, then three
# walking footsteps to stop. Running lasts from t = 2.4 s to 11.4 s; the pushes come at
# t = 5.15 s and t = 8.3 s, each inside a single support phase (5.10-5.40 s, 8.25-8.55 s),
# 3 s apart so that the first one is absorbed before the second.
# Each gives the 38 kg robot about 7.5 N s / 38 kg = 0.2 m/s sideways (and the first also
# 0.13 m/s forward); the lateral kinematic box leaves +/-0.06 m of footstep adaptation.
#
# In PyBullet (README, Physics; --controllers inprocess) the file passes at frictions 0.98-1.02
# (6.74-6.77 m); with --set mpc.footstep_adaptation=false those five runs pass too: the stiff
# stance leg absorbs the pushes and the MPC, open loop horizontally, does not see them. On the
# model plant the file passes, and fails without adaptation. Pulling the MPC's lateral velocity
# toward the measured one (gains 0.1-0.5) gave no clean contrast either: at 0.5 the pinned runs
# fall 1.2-1.6 s after the first push, but adapted runs and pinned run_flat fall too (README).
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

pushes:                        # on the base, world frame, while running
  - {t_s: 5.15, duration_s: 0.1, force_N: [50.0, 75.0, 0.0]}
  - {t_s: 8.3, duration_s: 0.1, force_N: [0.0, 75.0, 0.0]}

planner:
  foot_distance_m: 0.18        # standing feet at +/-0.09 m, like the footsteps
mpc:
  lateral_displacement_m: 0.18 # l of eq. (15) = the planned lateral stride

criteria:
  no_fall: true
  min_progress_m: 6.0
  max_com_height_error_m: 0.18
