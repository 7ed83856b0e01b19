# Paper section 7.1: HRP-4 walking on flat ground with a variable CoM height.
#
# Explicit footsteps 0.15 m apart along x, 0.5 s single + 0.2 s double support each.
# Reference CoM height over the ZMP: 0.70 m for the first four footsteps, 0.77 m for the
# next four, then 0.02 m lower at every footstep down to 0.58 m, held for the last three.
# The text says "at each of the following five steps ... decreased by 0.02 m until reaching
# 0.58 m", but five 0.02 m decrements from 0.77 m end at 0.67 m: this file keeps both the
# 0.02 m per step and the final 0.58 m (ten descending footsteps, the last one by 0.01 m).
#
# Lateral placement: the text gives "+/-0.18 m on y" with a kinematic box d_a,y = 0.12 m around
# a lateral displacement l = 0.25 m (section 7), which do not fit together (NOTES.md). This
# file reads 0.18 m as the distance between consecutive footsteps: feet at +/-0.09 m about the
# centre line (under the hips, which are at +/-0.0875 m), the first one the left foot. l is set
# to the same 0.18 m (mpc.lateral_displacement_m) so that constraint (15) is centred on the
# planned stride (|dy| within 0.18 +/- 0.06 m), and planner.foot_distance_m = 0.18 m puts the
# standing feet at the start and at the end at +/-0.09 m too.
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: the whole 20-footstep walk without a fall.
# - min_progress_m 2.7: the plan ends standing at x = 3.0 m (20 x 0.15 m); the CoM gets
#   there by t = 16 s; 2.7 m leaves 0.3 m (two footsteps) for a CoM behind the feet; a gait
#   that stalls, or falls, stays short of it.
# - max_com_height_error_m 0.05: max |CoM z - (z_z + h)|, the reference of eq. (11) (the
#   0.70 -> 0.77 -> 0.58 m profile, in steps): 0.016 m on the VH-IP model; a robot that
#   keeps its stance height (0.76 m) misses the 0.58 m end by 0.18 m.
name: walk_variable_height
robot: hrp4
duration_s: 17.0
com_height_m: 0.70

footsteps:
  - {x_m: 0.15, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.70}
  - {x_m: 0.30, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.70}
  - {x_m: 0.45, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.70}
  - {x_m: 0.60, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.70}
  - {x_m: 0.75, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.77}
  - {x_m: 0.90, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.77}
  - {x_m: 1.05, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.77}
  - {x_m: 1.20, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.77}
  - {x_m: 1.35, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.75}
  - {x_m: 1.50, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.73}
  - {x_m: 1.65, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.71}
  - {x_m: 1.80, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.69}
  - {x_m: 1.95, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.67}
  - {x_m: 2.10, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.65}
  - {x_m: 2.25, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.63}
  - {x_m: 2.40, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.61}
  - {x_m: 2.55, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.59}
  - {x_m: 2.70, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.58}
  - {x_m: 2.85, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.58}
  - {x_m: 3.00, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk, com_height_m: 0.58}

planner:
  foot_distance_m: 0.18        # standing feet at +/-0.09 m, like the footsteps
mpc:
  lateral_displacement_m: 0.18 # l of eq. (15) = the planned lateral stride

criteria:
  no_fall: true
  min_progress_m: 2.7
  max_com_height_error_m: 0.05
