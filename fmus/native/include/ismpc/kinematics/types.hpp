// Plain data the kinematic controller's modules share: sole poses, the gait phase and the
// plant's feedback (ismpc/fmus/kinematics/swing.py's FootPose, controller.py's PhaseInfo,
// stabiliser.py's SupportFeedback). World frame, z up; lengths in m, angles in rad.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <limits>

namespace ismpc::kinematics {

// Sole pose: the sole centre (m, world), the heading about world z (rad) and the pitch of the
// ground under the sole (rad, a ramp rising along +x). Its rotation is R_y(-slope) R_z(yaw).
struct FootPose {
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0, slope_rad = 0;

  bool operator==(const FootPose& o) const {
    return x_m == o.x_m && y_m == o.y_m && z_m == o.z_m && yaw_rad == o.yaw_rad && slope_rad == o.slope_rad;
  }
  bool operator!=(const FootPose& o) const { return !(*this == o); }
};

// R_y(-slope) R_z(yaw): the sole normal is the normal of a ramp rising along +x by slope_rad.
Eigen::Matrix3d sole_rotation(double yaw_rad, double slope_rad);

// The FMI codes of the kinematics FMU's phase and support_side inputs.
enum class GaitPhase { single = 0, double_support = 1, flight = 2 };
enum class Support { both = 0, left = 1, right = 2, none = 3 };

// The MPC's view of the gait phase: checked against the plan's timing (within one tick) and
// reported in ControllerOutput::phase_agrees; the plan alone drives the feet.
struct PhaseInfo {
  GaitPhase phase = GaitPhase::double_support;
  Support support = Support::both;  // the MPC's support side; in the plan's flights any side agrees
  double time_left_s = 0;
};

// What the plant measured at the tick (world frame) beside the MPC's ZMP and CoM at the same
// instant: the running stabiliser, the heading correction and the flight attitude feedback.
// NaN marks what was not measured (a CoP in a flight, a sole off the ground).
struct SupportFeedback {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d com_position_m = Eigen::Vector3d::Zero();      // measured CoM (x, y used)
  Eigen::Vector3d cop_m = Eigen::Vector3d::Constant(nan);        // measured centre of pressure
  Eigen::Vector3d zmp_ref_m = Eigen::Vector3d::Constant(nan);    // the MPC's ZMP
  Eigen::Vector3d com_ref_position_m = Eigen::Vector3d::Zero();  // the MPC's CoM at the same instant
  std::array<double, 2> sole_yaw_rad{nan, nan};                  // measured (left, right) sole heading
  std::array<Eigen::Vector2d, 2> sole_position_m{Eigen::Vector2d::Constant(nan),
                                                 Eigen::Vector2d::Constant(nan)};  // (left, right) x, y
  double base_pitch_rad = nan;  // measured base pitch about world y, nose-down positive
};

}  // namespace ismpc::kinematics
