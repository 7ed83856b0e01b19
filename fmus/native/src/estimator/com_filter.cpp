#include "ismpc/estimator/com_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ismpc::estimator {

HorizontalModel horizontal_model_of(const std::string& name) {
  if (name == "force") return HorizontalModel::force;
  if (name == "pendulum") return HorizontalModel::pendulum;
  throw std::invalid_argument("horizontal must be one of ['force', 'pendulum'], got '" + name + "'");
}

const char* horizontal_model_name(HorizontalModel model) {
  return model == HorizontalModel::pendulum ? "pendulum" : "force";
}

Axes3 accel_std_mps2_of(HorizontalModel model) {
  return model == HorizontalModel::pendulum ? Axes3{3.0, 3.0, 0.1} : Axes3{0.1, 0.1, 0.1};
}

Transition pendulum_transition(double lambda_1ps2, double period_s) {
  const double lam = std::max(lambda_1ps2, 0.0), t = period_s;
  const double wt2 = lam * t * t;
  double ch, sh_w, ch1_lam;
  if (wt2 < 1e-8) {  // series: exact to the rounding
    ch = 1.0 + wt2 / 2;
    sh_w = t * (1.0 + wt2 / 6);
    ch1_lam = t * t / 2 * (1.0 + wt2 / 12);
  } else {
    const double w = std::sqrt(lam);
    ch = std::cosh(w * t);
    sh_w = std::sinh(w * t) / w;
    ch1_lam = (ch - 1.0) / lam;
  }
  Transition out;
  out.f << ch, sh_w, lam * sh_w, ch;
  out.g << ch1_lam, sh_w;
  return out;
}

AxisKalman::AxisKalman(double period_s, double position_m, double velocity_mps, double accel_std_mps2,
                       double position_std_m, double disturbance_std_mps2)
    : period_s_(period_s), state_(position_m, velocity_mps, 0.0) {
  const double t = period_s_;
  cov_ = Eigen::Vector3d(std::pow(position_std_m, 2), std::pow(0.01, 2), 0.0).asDiagonal();
  const double a2 = std::pow(accel_std_mps2, 2);
  q_.setZero();
  q_(0, 0) = a2 * (std::pow(t, 4) / 4);
  q_(0, 1) = q_(1, 0) = a2 * (std::pow(t, 3) / 2);
  q_(1, 1) = a2 * std::pow(t, 2);
  q_(2, 2) = std::pow(disturbance_std_mps2, 2) * t;
  r_ = std::pow(position_std_m, 2);
}

void AxisKalman::predict(double lambda_1ps2, double u_mps2) {
  const Transition tr = pendulum_transition(lambda_1ps2, period_s_);
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f.topLeftCorner<2, 2>() = tr.f;
  f.block<2, 1>(0, 2) = tr.g;  // the disturbance acts as the input does
  const Eigen::Vector3d state = f * state_;
  state_ = state;
  state_.head<2>() += tr.g * u_mps2;
  const Eigen::Matrix3d cov = f * cov_ * f.transpose() + q_;
  cov_ = cov;
}

void AxisKalman::forget_disturbance() {
  state_[2] = 0.0;
  cov_.row(2).setZero();
  cov_.col(2).setZero();
}

void AxisKalman::update(double position_m) {
  const double innovation = position_m - state_[0];
  const double s = cov_(0, 0) + r_;
  const Eigen::Vector3d gain = cov_.col(0) / s;
  state_ += gain * innovation;
  const Eigen::Matrix3d cov = cov_ - gain * cov_.row(0);
  cov_ = 0.5 * (cov + cov.transpose());
}

double AxisKalman::predicted_position_m(double lambda_1ps2, double u_mps2) const {
  const Transition tr = pendulum_transition(lambda_1ps2, period_s_);
  return (tr.f(0, 0) * state_[0] + tr.f(0, 1) * state_[1]) + tr.g[0] * (u_mps2 + state_[2]);
}

ComFilter::ComFilter(double period_s, double mass_kg_in, const Eigen::Vector3d& com_position_m,
                     const Eigen::Vector3d& com_velocity_mps, const Axes3& accel_std_mps2,
                     double position_std_m, HorizontalModel horizontal, double disturbance_std_mps2)
    : mass_kg(mass_kg_in),
      horizontal_(horizontal),
      axes_{AxisKalman(period_s, com_position_m[0], com_velocity_mps[0], accel_std_mps2[0], position_std_m,
                       disturbance_std_mps2),
            AxisKalman(period_s, com_position_m[1], com_velocity_mps[1], accel_std_mps2[1], position_std_m,
                       disturbance_std_mps2),
            AxisKalman(period_s, com_position_m[2], com_velocity_mps[2], accel_std_mps2[2], position_std_m, 0.0)} {}

std::array<ComFilter::Input, 3> ComFilter::inputs(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N) const {
  const double vertical_N = std::max(force_N[2], 0.0);
  const bool supported = cop_m.allFinite() && vertical_N > 0.0;
  std::array<Input, 3> out{};
  if (horizontal_ == HorizontalModel::force) {
    for (int i = 0; i < 2; ++i) out[i] = {0.0, vertical_N > 0.0 ? force_N[i] / mass_kg : 0.0};
  } else {
    double lam = 0.0;
    if (supported) {
      const double height_m = axes_[2].state()[0] - cop_m[2];
      lam = height_m > 0 ? std::min(vertical_N / (mass_kg * height_m), kMaxLambda1ps2) : 0.0;
    }
    for (int i = 0; i < 2; ++i) out[i] = {lam, supported ? -lam * cop_m[i] : 0.0};
  }
  out[2] = {0.0, vertical_N / mass_kg - kGravityMps2};
  return out;
}

void ComFilter::predict(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N) {
  const bool airborne = !(force_N[2] > 0.0);
  const std::array<Input, 3> in = inputs(cop_m, force_N);
  for (std::size_t i = 0; i < 3; ++i) {
    if (airborne) axes_[i].forget_disturbance();  // before the prediction (no d in it) and after
    axes_[i].predict(in[i].lambda_1ps2, in[i].u_mps2);
    if (airborne) axes_[i].forget_disturbance();
  }
}

Eigen::Vector3d ComFilter::predicted_position_m(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N) const {
  const std::array<Input, 3> in = inputs(cop_m, force_N);
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = axes_[i].predicted_position_m(in[i].lambda_1ps2, in[i].u_mps2);
  return out;
}

void ComFilter::update(const Eigen::Vector3d& com_position_m) {
  for (std::size_t i = 0; i < 3; ++i) axes_[i].update(com_position_m[i]);
}

Eigen::Vector3d ComFilter::position_m() const {
  return {axes_[0].state()[0], axes_[1].state()[0], axes_[2].state()[0]};
}

Eigen::Vector3d ComFilter::velocity_mps() const {
  return {axes_[0].state()[1], axes_[1].state()[1], axes_[2].state()[1]};
}

}  // namespace ismpc::estimator
