// The state estimator: one control period's sensor readings in, the estimate the controllers
// read out (leg kinematics, then the CoM filter). The C++ twin of
// ismpc/fmus/estimator/estimator.py (its docstring has the steps). World frame, m, z up.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "ismpc/estimator/com_filter.hpp"
#include "ismpc/estimator/leg_kinematics.hpp"

namespace ismpc::estimator {

constexpr double kContactForceMinN = 1e-6;  // the PyBullet plant's contact threshold
constexpr double kLoadFraction = 0.05;      // a foot bears load above this fraction of the weight
constexpr double kWeighS = 0.5;             // the robot weighs itself over its first kWeighS, from rest

// The sensors the estimator reads at t_s (the joint velocities and the IMU's rates it does not).
struct SensorReadings {
  double t_s = 0;
  Eigen::VectorXd joint_positions_rad;         // the leg kinematics' joint_names order
  Eigen::Vector4d imu_orientation_quat_xyzw;   // base link frame in the world
  PerSide<Eigen::Vector3d> force_N;            // ground on each foot, its sole frame, period mean
  PerSide<Eigen::Vector2d> cop_m;              // (x, y) on each sole, its frame; NaN without force
};

// The estimated state at t_s (the readings' time); NaN where unknown.
struct Estimate {
  double t_s = 0;
  Eigen::Vector3d com_position_m, com_velocity_mps;
  Eigen::Vector3d kinematic_com_m;   // the leg kinematics' CoM, before the filter (NaN in a flight)
  Eigen::Vector3d zmp_m;             // the feet's centre of pressure; NaN without force
  Eigen::Vector3d base_position_m;
  Eigen::Vector4d base_orientation_quat_xyzw;
  PerSide<bool> contact{};           // the foot stands on the ground (anchored)
  bool sole_contact = false;         // a foot's sensor read a force in the period
  PerSide<double> sole_yaw_rad{};    // NaN for a foot off the ground
  PerSide<Eigen::Vector3d> sole_position_m;
  PerSide<bool> stance{};            // the feet the base was placed from
};

class StateEstimator {
 public:
  // force_noise_std_N >= 0 sets the contact threshold and the filter's process noise.
  StateEstimator(LegKinematics legs, double period_s, double force_noise_std_N, HorizontalModel horizontal);

  // Standing still on both feet, the base link origin at base_position_m.
  const Estimate& reset(const SensorReadings& readings, const Eigen::Vector3d& base_position_m);
  // The estimate for one period's readings; readings that do not advance leave it as it was.
  const Estimate& update(const SensorReadings& readings);

  double period_s() const { return period_s_; }
  double touch_threshold_N() const { return touch_threshold_N_; }
  double load_threshold_N() const { return load_threshold_N_; }
  const std::optional<ComFilter>& filter() const { return filter_; }
  const std::optional<Estimate>& estimate() const { return estimate_; }

 private:
  struct Contacts {
    PerSide<Eigen::Vector3d> forces_N;  // world frame
    PerSide<double> normals_N;
    Eigen::Vector3d zmp_m;              // NaN without force
  };
  // The weighing over the first kWeighS: the double integral of the vertical force, the CoM
  // height at the start and the last period of the window with a foot anchored.
  struct Weighing {
    double impulse_Ns = 0, integral_Ns2 = 0, z0_m = 0;
    bool seen = false;
    double t_end_s = 0, integral_end_Ns2 = 0, z_end_m = 0;
  };
  Axes3 accel_std_mps2() const;
  Contacts contacts(const SensorReadings& readings, const KinematicEstimate& kin) const;
  void weigh(double t_s, double vertical_force_N, const KinematicEstimate& kin);
  const Estimate& keep(const SensorReadings& readings, const KinematicEstimate& kin, const Contacts& c);

  LegKinematics legs_;
  double period_s_, force_noise_std_N_, touch_threshold_N_, load_threshold_N_;
  HorizontalModel horizontal_;
  std::optional<ComFilter> filter_;
  std::optional<Weighing> weighing_;
  std::optional<Estimate> estimate_;
};

}  // namespace ismpc::estimator
