# ROBOTIS OP3-class humanoid: the project's own model (robots/op3_model.py, figures in robots/README.md).
# Lengths in m, angles of initial_posture_deg in degrees (converted to rad by load_robot).
name: op3
urdf: op3.urdf
base_link: base_link
torso_link: torso
left_sole_frame: l_sole
right_sole_frame: r_sole
foot_length_m: 0.127
foot_width_m: 0.078
# Bent-knee stance (hip -a, knee 2a, ankle -a) whose CoM is at the paper's 0.22 m.
initial_posture_deg:
  l_hip_pitch: -38.7
  l_knee: 77.4
  l_ank_pitch: -38.7
  r_hip_pitch: -38.7
  r_knee: 77.4
  r_ank_pitch: -38.7
  l_sho_roll: 6.0
  r_sho_roll: -6.0
  l_el: -20.0
  r_el: -20.0
com_height_m: 0.220          # CoM above the soles in the stance (computed by urdf_gen)
fall_base_height_m: 0.12     # waist frame below this height above the ground: fallen
head_height_m: 0.462         # top of the head above the soles in the stance
# Drives (orchestrator/plant/actuators.py; figures and sources in robots/README.md): ROBOTIS
# Dynamixel XM430-W350 at 12 V: stall torque 4.1 N m, no-load speed 46 rpm (4.8 rad/s); friction
# 0.03 N m (MuJoCo Menagerie's identified OP3 figure); rotor inertia 0.009 kg m^2, an estimate (a
# coreless rotor of about 7e-8 kg m^2 times the 353.5:1 gear ratio squared). Viscous damping
# 0.1 N m s/rad: the motor's back-EMF is the torque-speed line already.
actuators:
  default: {stall_torque_Nm: 4.1, no_load_speed_radps: 4.8, damping_Nmsprad: 0.1, friction_Nm: 0.03,
            rotor_inertia_kgm2: 0.009}
# IS-MPC parameters, paper section 8 (mass_kg is filled in from the URDF by load_robot).
mpc:
  delta_s: 0.025
  control_horizon_s: 0.7
  preview_horizon_s: 1.8
  f_min_N: 5.0
  zmp_box_x_m: 0.05
  zmp_box_y_m: 0.05
  kin_box_x_m: 0.3
  kin_box_y_m: 0.05
  lateral_displacement_m: 0.1
  alpha_z: 1.0e-5
  beta_z: 1.0e-5
  alpha_xy: 1.0
  beta_xy: 1.0e+4
  swing_speed_max_mps: 1.0
  kin_max_step_height_m: 0.08
# Velocity-driven footstep planner, paper section 8.
planner:
  alpha: 0.4
  T_bar_s: 0.6
  L_bar_m: 0.07
  L_max_m: 0.15
  double_support_fraction: 0.25
  foot_distance_m: 0.09
