# HRP-4-class humanoid: the project's own model (robots/hrp4_model.py, figures in robots/README.md).
# Lengths in m, angles of initial_posture_deg in degrees (converted to rad by load_robot).
name: hrp4
urdf: hrp4.urdf
base_link: base_link
torso_link: torso
left_sole_frame: l_sole
right_sole_frame: r_sole
foot_length_m: 0.22
foot_width_m: 0.12
# Bent-knee stance of the paper's lab (hip -25, knee 50, ankle -25 deg): feet flat, torso upright.
initial_posture_deg:
  R_HIP_P: -25.0
  R_KNEE_P: 50.0
  R_ANKLE_P: -25.0
  L_HIP_P: -25.0
  L_KNEE_P: 50.0
  L_ANKLE_P: -25.0
  R_SHOULDER_R: -8.0
  L_SHOULDER_R: 8.0
  R_ELBOW_P: -20.0
  L_ELBOW_P: -20.0
com_height_m: 0.760          # CoM above the soles in the stance (computed by urdf_gen)
fall_base_height_m: 0.40     # waist frame below this height above the ground: fallen
head_height_m: 1.445         # top of the head above the soles in the stance
# Top commanded forward speed that ran 10 m without a fall in PyBullet (`ismpc sweep-speed`,
# docs/speed.md); `ismpc validate` warns about commands beyond it.
max_speed_mps: 2.7
# Kinematics in a crouch (fmus/kinematics/crouch.py, toe_off.py). With the trunk upright the IK
# reaches the CoM at the end of a 0.28 m-stride single support down to about h = 0.72 m; lower,
# the stance ankle meets its -56.7 deg dorsiflexion limit: the chest (CHEST_P, up to +30 deg)
# leans forward from 0 at lean_start_m to lean_max_deg at lean_full_m. The rear heel lifts in a
# double support that ends with the CoM less than heel_lift_below_m above the rear tread.
crouch:
  lean_start_m: 0.72
  lean_full_m: 0.58
  lean_max_deg: 25.0
  heel_lift_below_m: 0.65
# Drives (orchestrator/plant/actuators.py; figures and sources in robots/README.md). Stall torque:
# the URDF effort limit. No-load speeds: the JVRC-1 model of AIST (an HRP-4-class robot) for the
# legs; 8.9 rad/s (its hip roll/yaw figure) for the trunk, neck and arms. Damping, Coulomb
# friction and reflected rotor inertia: this model's assumptions for brushless motors behind
# harmonic drives of about 1:100-1:160 (see robots/README.md).
actuators:
  default: {no_load_speed_radps: 8.9, damping_Nmsprad: 0.5, friction_Nm: 1.0, rotor_inertia_kgm2: 0.05}
  joints:
    "*_HIP_Y": {no_load_speed_radps: 8.9, damping_Nmsprad: 1.0, friction_Nm: 1.5, rotor_inertia_kgm2: 0.10}
    "*_HIP_R": {no_load_speed_radps: 8.9, damping_Nmsprad: 1.0, friction_Nm: 2.0, rotor_inertia_kgm2: 0.20}
    "*_HIP_P": {no_load_speed_radps: 12.6, damping_Nmsprad: 1.0, friction_Nm: 2.0, rotor_inertia_kgm2: 0.20}
    "*_KNEE_P": {no_load_speed_radps: 14.7, damping_Nmsprad: 1.0, friction_Nm: 2.0, rotor_inertia_kgm2: 0.20}
    "*_ANKLE_P": {no_load_speed_radps: 14.2, damping_Nmsprad: 0.8, friction_Nm: 1.5, rotor_inertia_kgm2: 0.10}
    "*_ANKLE_R": {no_load_speed_radps: 15.2, damping_Nmsprad: 0.8, friction_Nm: 1.5, rotor_inertia_kgm2: 0.10}
    "CHEST_*": {damping_Nmsprad: 1.0, friction_Nm: 2.0, rotor_inertia_kgm2: 0.20}
    "NECK_*": {damping_Nmsprad: 0.1, friction_Nm: 0.2, rotor_inertia_kgm2: 0.01}
# IS-MPC parameters, paper section 7 (mass_kg is filled in from the URDF by load_robot).
mpc:
  delta_s: 0.01
  control_horizon_s: 0.7
  preview_horizon_s: 1.8
  f_min_N: 114.0
  zmp_box_x_m: 0.08
  zmp_box_y_m: 0.08
  kin_box_x_m: 1.0
  kin_box_y_m: 0.12
  lateral_displacement_m: 0.25
  alpha_z: 1.0e-5
  beta_z: 1.0e-5
  alpha_xy: 1.0
  beta_xy: 1.0e+4
  swing_speed_max_mps: 4.0
  kin_max_step_height_m: 0.25
  # the swing leg's momentum in the ZMP (fmus/mpc/swing_momentum.py): the measured CoP's shift per
  # m/s^2 of swing foot acceleration, fitted on hrp4_walk_flat in PyBullet (correlation 0.92)
  swing_zmp_gain_m_per_mps2: 0.0099
# Velocity-driven footstep planner, paper sections 6 and 7.3.
planner:
  alpha: 0.4
  T_bar_s: 0.9
  L_bar_m: 0.3
  L_max_m: 0.35
  double_support_fraction: 0.25
  foot_distance_m: 0.25      # = lateral displacement l
# Arm swing on running steps (paper section 7.2: the gait's frequency, an empirical amplitude):
# shoulder pitch = stance angle +/- gain_radpm * (left sole - right sole along the heading).
arm_swing:
  left_joint: L_SHOULDER_P
  right_joint: R_SHOULDER_P
  gain_radpm: 0.8
# Running stabiliser (fmus/kinematics/stabiliser.py): on the supports from a plan's first running
# step on, the IK's CoM target moves by an offset integrating the measured CoP's error from the
# MPC's ZMP (both relative to their CoM), d offset/dt = zmp_gain_per_s * error - offset / leak_s, |offset| <= max.
run_stabiliser:
  zmp_gain_per_s: 2.0
  leak_s: 0.4
  max_offset_m: 0.05
# Heading correction (fmus/kinematics/heading.py): on the single supports of a plan that runs, the
# measured yaw of the stance sole against its landed pose (the robot turned away from the plan)
# is filtered with this time constant and taken out of the IK's targets, so that the next
# footstep lands where and as planned. Without it the running robot turned by up to 12 deg in
# 5 s and drifted 0.9 m sideways (stairs_walk_run). On the single supports of footsteps reached
# by a flight, the measured stance sole position anchors the IK's world with the same filter
# (each running swing lands ~3 cm short of its target, and the robot ran the plan shifted by
# their sum: 0.3 m behind after 5 s of run_flat).
heading_time_constant_s: 0.1
