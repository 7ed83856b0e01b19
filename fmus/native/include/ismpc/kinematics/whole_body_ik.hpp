// Whole-body differential inverse kinematics on a floating-base model: the C++ twin of
// ismpc/fmus/kinematics/ik.py (its docstring states the problem). Tasks in the world frame: the
// CoM (3), the left and right sole poses (6 each), the torso orientation (3), optionally the
// waist (base link) orientation (3), and a posture term pulling the actuated joints toward a
// reference in the null space of the tasks. Each Gauss-Newton step solves a damped weighted
// least-squares problem within the joint limits (ProxQP when the unconstrained step leaves
// them). Positions in m, rotations in rad, Jacobians in LOCAL_WORLD_ALIGNED with nv columns.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ismpc/estimator/robot_model.hpp"

namespace ismpc::kinematics {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Pose = estimator::Placement;  // rotation (world from frame) and translation_m

// Task weights of the least-squares cost, per m^2 or rad^2 of error (ik_types.py's IkWeights).
struct IkWeights {
  double com = 1.0, foot_position = 10.0, foot_rotation = 1.0, torso = 0.1, waist = 0.001;
  double posture = 1e-4, damping = 1e-6, error_damping = 1.0, max_step_rad = 0.5;
};

struct IkTargets {
  Eigen::Vector3d com_position_m;
  Pose left_sole, right_sole;
  Eigen::Matrix3d torso_rotation;
  std::optional<VectorXd> posture_rad;               // none: the reference posture
  std::optional<Eigen::Matrix3d> waist_rotation;     // none: the torso's target
  double left_weight = 1.0, right_weight = 1.0;      // scales of the sole task weights
  std::vector<int> fixed_joints;                     // actuated joints (solver order) left in place
};

struct TaskErrors {
  double com_m = 0, left_sole_m = 0, left_sole_rad = 0, right_sole_m = 0, right_sole_rad = 0;
  double torso_rad = 0, posture_rad = 0, waist_rad = 0;
  double max_position_m() const;
  double max_rotation_rad() const;
};

struct TaskKinematics {
  Eigen::Vector3d com_m;
  MatrixXd com_jacobian;  // 3 x nv (empty without Jacobians)
  Pose left_sole, right_sole;
  MatrixXd left_sole_jacobian, right_sole_jacobian;  // 6 x nv: linear, angular (world)
  Eigen::Matrix3d torso_rotation;
  MatrixXd torso_jacobian;  // 3 x nv angular
  std::optional<Eigen::Matrix3d> waist_rotation;
  MatrixXd waist_jacobian;  // 3 x nv angular (empty without a waist task)
};

struct IkResult {
  VectorXd q;
  TaskErrors errors;
  int iterations = 0;
  bool converged = false;
  TaskKinematics kinematics;  // at q, with Jacobians
};

class WholeBodyIk {
 public:
  // The model must have a free-flyer root and revolute actuated joints; ConfigError names a frame
  // the model lacks. lower_rad, upper_rad: the actuated joints' position limits (the description
  // has none); reference_posture_rad: one value per actuated joint (clipped to the limits).
  WholeBodyIk(const estimator::ModelDescription& model, const std::string& left_sole_frame,
              const std::string& right_sole_frame, const std::string& torso_frame,
              const VectorXd& lower_rad, const VectorXd& upper_rad, const VectorXd& reference_posture_rad,
              const IkWeights& weights, const std::optional<std::string>& waist_frame);
  ~WholeBodyIk();
  WholeBodyIk(WholeBodyIk&&) noexcept;

  int nq() const;
  int nv() const;
  const VectorXd& lower_rad() const;
  const VectorXd& upper_rad() const;
  const VectorXd& reference_posture_rad() const;
  void set_reference_posture_rad(const VectorXd& posture_rad);  // clipped to the limits

  TaskKinematics kinematics(const VectorXd& q, bool jacobians = true);
  TaskErrors errors(const VectorXd& q, const IkTargets& targets, const TaskKinematics& kin) const;
  // One Gauss-Newton step from q (kin: its kinematics with Jacobians); the new configuration's
  // actuated joints are within their limits.
  VectorXd step(const VectorXd& q, const IkTargets& targets, const TaskKinematics& kin);
  // Up to max_iterations steps, until the position and rotation errors are within tolerance.
  IkResult solve(const VectorXd& q, const IkTargets& targets, int max_iterations, double tolerance_m,
                 double tolerance_rad);
  // Generalised velocity (nv) realising the task velocities, torso and waist at rest: weighted
  // damped least squares with the IK weights, no limits (a feed-forward for joint servos). Sole
  // twists are (linear m/s, angular rad/s) in world axes; fixed_joints (actuated joints, solver
  // order) move at fixed_rates_radps (none: at rest), the others make up for them.
  VectorXd velocities(const TaskKinematics& kin, const Eigen::Vector3d& com_velocity_mps,
                      const Eigen::Matrix<double, 6, 1>& left_sole_twist,
                      const Eigen::Matrix<double, 6, 1>& right_sole_twist, double left_weight = 1.0,
                      double right_weight = 1.0, const std::vector<int>& fixed_joints = {},
                      const std::optional<VectorXd>& fixed_rates_radps = std::nullopt) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ismpc::kinematics
