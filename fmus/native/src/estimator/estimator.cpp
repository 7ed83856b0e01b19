#include "ismpc/estimator/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ismpc/common/plan.hpp"

namespace ismpc::estimator {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

StateEstimator::StateEstimator(LegKinematics legs, double period_s, double force_noise_std_N,
                               HorizontalModel horizontal)
    : legs_(std::move(legs)), period_s_(period_s), force_noise_std_N_(force_noise_std_N), horizontal_(horizontal) {
  if (!(period_s > 0))
    throw ConfigError("the estimator's period must be positive, got " + std::to_string(period_s));
  if (!(force_noise_std_N >= 0))
    throw ConfigError("force_noise_std_N must be >= 0, got " + std::to_string(force_noise_std_N));
  touch_threshold_N_ = std::max(kContactForceMinN, 3.0 * force_noise_std_N);
  load_threshold_N_ = std::max(touch_threshold_N_, kLoadFraction * legs_.mass_kg() * kGravityMps2);
}

Axes3 StateEstimator::accel_std_mps2() const {
  const Axes3 model = accel_std_mps2_of(horizontal_);
  const double force = std::sqrt(2.0) * force_noise_std_N_ / legs_.mass_kg();
  Axes3 out = model;
  for (std::size_t i = 0; i < 3; ++i) {
    const bool newton = horizontal_ == HorizontalModel::force || i == 2;  // the measured force's axes
    if (newton) out[i] = std::hypot(model[i], force);
  }
  return out;
}

const Estimate& StateEstimator::reset(const SensorReadings& readings, const Eigen::Vector3d& base_position_m) {
  const KinematicEstimate kin =
      legs_.reset(base_position_m, readings.imu_orientation_quat_xyzw, readings.joint_positions_rad);
  filter_.emplace(period_s_, legs_.mass_kg(), kin.com_position_m, Eigen::Vector3d::Zero(), accel_std_mps2(),
                  kPositionStdM, horizontal_, kDisturbanceStdMps2);
  weighing_ = Weighing{};
  weighing_->z0_m = kin.com_position_m[2];
  return keep(readings, kin, contacts(readings, kin));
}

const Estimate& StateEstimator::update(const SensorReadings& readings) {
  if (!estimate_) throw ConfigError("StateEstimator.update before reset(): reset it on the robot's feet");
  if (readings.t_s <= estimate_->t_s + 1e-9) return *estimate_;
  const Offsets offsets = legs_.offsets(readings.imu_orientation_quat_xyzw, readings.joint_positions_rad);
  PerSide<double> load{};
  PerSide<bool> touching{};
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  for (std::size_t s = 0; s < 2; ++s) {
    const double normal_N = readings.force_N[s][2];
    load[s] = normal_N > load_threshold_N_ ? normal_N : 0.0;
    touching[s] = normal_N > touch_threshold_N_;
    if (touching[s]) force_N = force_N + offsets.rotations[s] * readings.force_N[s];
  }
  const Eigen::Vector3d no_cop = Eigen::Vector3d::Constant(kNaN);  // (the CoP needs the soles' positions)
  const Eigen::Vector3d guess = filter_->predicted_position_m(no_cop, force_N);
  const KinematicEstimate kin = legs_.locate(offsets, load, guess);
  const Contacts c = contacts(readings, kin);
  force_N.setZero();
  for (std::size_t s = 0; s < 2; ++s)
    if (touching[s]) force_N = force_N + c.forces_N[s];
  weigh(readings.t_s, force_N[2], kin);
  filter_->predict(c.zmp_m, force_N);
  if (kin.any_anchored()) filter_->update(kin.com_position_m);
  return keep(readings, kin, c);
}

void StateEstimator::weigh(double t_s, double vertical_force_N, const KinematicEstimate& kin) {
  if (!weighing_) return;
  Weighing& w = *weighing_;
  const double t = period_s_;
  if (t_s <= kWeighS + 1e-9) {
    w.integral_Ns2 += w.impulse_Ns * t + vertical_force_N * t * t / 2;
    w.impulse_Ns += vertical_force_N * t;
    if (kin.any_anchored()) {
      w.seen = true;
      w.t_end_s = t_s;
      w.integral_end_Ns2 = w.integral_Ns2;
      w.z_end_m = kin.com_position_m[2];
    }
    return;
  }
  const Weighing done = w;
  weighing_.reset();
  if (!done.seen) return;
  const double divisor = done.z_end_m - done.z0_m + kGravityMps2 * std::pow(done.t_end_s, 2) / 2;
  const double mass_kg = divisor > 0 ? done.integral_end_Ns2 / divisor : 0.0;
  if (0.5 < mass_kg / legs_.mass_kg() && mass_kg / legs_.mass_kg() < 2.0) filter_->mass_kg = mass_kg;
}

StateEstimator::Contacts StateEstimator::contacts(const SensorReadings& readings, const KinematicEstimate& kin) const {
  Contacts c;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t s = 0; s < 2; ++s) {
    const Eigen::Matrix3d& rot = kin.sole_rotations[s];
    c.forces_N[s] = rot * readings.force_N[s];
    c.normals_N[s] = readings.force_N[s][2];
    const Eigen::Vector2d& cop = readings.cop_m[s];
    if (c.normals_N[s] > touch_threshold_N_ && cop.allFinite()) {
      const Eigen::Vector3d point = kin.sole_positions_m[s] + rot * Eigen::Vector3d(cop[0], cop[1], 0.0);
      if (point.allFinite()) {
        weighted = weighted + c.normals_N[s] * point;
        total = total + c.normals_N[s];
      }
    }
  }
  c.zmp_m = total > 0 ? Eigen::Vector3d(weighted / total) : Eigen::Vector3d::Constant(kNaN);
  return c;
}

const Estimate& StateEstimator::keep(const SensorReadings& readings, const KinematicEstimate& kin, const Contacts& c) {
  Estimate e;
  e.t_s = readings.t_s;
  e.com_position_m = filter_->position_m();
  e.com_velocity_mps = filter_->velocity_mps();
  e.kinematic_com_m = kin.any_anchored() ? kin.com_position_m : Eigen::Vector3d::Constant(kNaN);
  e.zmp_m = c.zmp_m;
  e.base_position_m = kin.base_position_m;
  e.base_orientation_quat_xyzw = readings.imu_orientation_quat_xyzw;
  for (std::size_t s = 0; s < 2; ++s) {
    const bool ground = legs_.anchors()[s].has_value();
    e.contact[s] = ground;
    e.sole_position_m[s] = ground ? kin.sole_positions_m[s] : Eigen::Vector3d::Constant(kNaN);
    e.sole_yaw_rad[s] = ground ? kin.sole_yaw_rad(static_cast<int>(s)) : kNaN;
    e.sole_contact = e.sole_contact || c.normals_N[s] > touch_threshold_N_;
  }
  e.stance = kin.anchored;
  estimate_ = e;
  return *estimate_;
}

}  // namespace ismpc::estimator
