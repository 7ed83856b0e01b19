// A Kalman filter on the CoM state of each axis (position, velocity; horizontally a disturbance
// acceleration too): the C++ twin of ismpc/fmus/estimator/com_filter.py (its docstring has the
// models). Lengths in m, world frame, z up.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>

namespace ismpc::estimator {

constexpr double kGravityMps2 = 9.81;
constexpr double kPositionStdM = 0.002;        // measurement noise of the kinematic CoM
constexpr double kDisturbanceStdMps2 = 5.0;    // random walk of the horizontal disturbance (a push), m/s^2 per sqrt(s)
constexpr double kMaxLambda1ps2 = 400.0;       // lambda bound of the pendulum model

using Axes3 = std::array<double, 3>;

// The horizontal model: "pendulum" (the VH-IP on the measured CoP) or "force" (Newton's law on
// the measured horizontal force, the default).
enum class HorizontalModel { pendulum, force };
HorizontalModel horizontal_model_of(const std::string& name);  // std::invalid_argument if unknown
const char* horizontal_model_name(HorizontalModel model);
// The process noise (x, y, z) of each horizontal model, m/s^2.
Axes3 accel_std_mps2_of(HorizontalModel model);

// state(T) = f state(0) + g u over a period T, for x'' = lambda x + u with lambda >= 0.
struct Transition {
  Eigen::Matrix2d f;
  Eigen::Vector2d g;
};
Transition pendulum_transition(double lambda_1ps2, double period_s);

// One axis: state (position m, velocity m/s, disturbance acceleration m/s^2) and its covariance.
class AxisKalman {
 public:
  AxisKalman(double period_s, double position_m, double velocity_mps, double accel_std_mps2,
             double position_std_m, double disturbance_std_mps2);
  void predict(double lambda_1ps2, double u_mps2);
  void forget_disturbance();            // the disturbance to 0, known exactly (a flight)
  void update(double position_m);       // fuse a position measurement
  double predicted_position_m(double lambda_1ps2, double u_mps2) const;

  const Eigen::Vector3d& state() const { return state_; }
  const Eigen::Matrix3d& cov() const { return cov_; }
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  Eigen::Vector3d state_;
  Eigen::Matrix3d cov_, q_;
  double r_;
};

// The three axes: x and y on the horizontal model with a disturbance each, z on the measured
// vertical force. A CoP with a NaN coordinate is no CoP (a flight); forces are the total ground
// force, N, world frame.
class ComFilter {
 public:
  ComFilter(double period_s, double mass_kg, const Eigen::Vector3d& com_position_m,
            const Eigen::Vector3d& com_velocity_mps, const Axes3& accel_std_mps2,
            double position_std_m, HorizontalModel horizontal, double disturbance_std_mps2);

  void predict(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N);
  Eigen::Vector3d predicted_position_m(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N) const;
  void update(const Eigen::Vector3d& com_position_m);

  Eigen::Vector3d position_m() const;
  Eigen::Vector3d velocity_mps() const;
  const AxisKalman& axis(int i) const { return axes_[static_cast<std::size_t>(i)]; }
  HorizontalModel horizontal() const { return horizontal_; }
  double mass_kg = 0;   // the filter's mass (the estimator weighs the robot)

 private:
  struct Input {
    double lambda_1ps2, u_mps2;
  };
  std::array<Input, 3> inputs(const Eigen::Vector3d& cop_m, const Eigen::Vector3d& force_N) const;

  HorizontalModel horizontal_;
  std::array<AxisKalman, 3> axes_;
};

}  // namespace ismpc::estimator
