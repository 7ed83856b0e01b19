// The kinematic controller: the MPC's CoM reference and the footstep plan to joint position
// targets, once per MPC tick; the C++ twin of ismpc/fmus/kinematics/controller.py (its
// docstring describes the behaviour: swing feet from the plan's timing, re-planned when the MPC
// adapts the landing footstep, riser clearance, toe-off, crouch lean, running stabiliser,
// heading correction, flight attitude feedback and arm swing, then a few whole-body IK
// iterations). Built from plain data: no Python, no URDF parser.
//
// Joint vectors are in the IK's joint order (joint_names(): the model description's actuated
// joints, after the free-flyer root); configurations in Pinocchio's layout (base x, y, z,
// quaternion x, y, z, w, then the joints), velocities nv long, base twist first.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/estimator/robot_model.hpp"
#include "ismpc/kinematics/params.hpp"
#include "ismpc/kinematics/types.hpp"
#include "ismpc/kinematics/whole_body_ik.hpp"

namespace ismpc::kinematics {

// The robot as the controller needs it (the URDF's content, extracted elsewhere: in Python by
// ismpc/fmus/estimator/model_data.py's model_description and the URDF's joint limits).
struct KinematicRobot {
  estimator::ModelDescription model;  // free-flyer root, revolute actuated joints
  Eigen::VectorXd lower_rad, upper_rad;  // actuated joints' position limits, IK joint order
  std::map<std::string, double> initial_posture_rad;  // by joint name; missing joints 0 (clipped to the limits)
  std::string left_sole_frame, right_sole_frame, torso_frame;
};

// What reset() and step() give.
struct ControllerOutput {
  Eigen::VectorXd joint_positions_rad;     // IK joint order
  Eigen::VectorXd joint_velocities_radps;  // feed-forward realising the task velocities
  TaskErrors errors;
  Eigen::VectorXd q;  // IK configuration (nq)
  Eigen::VectorXd v;  // its generalised velocity (nv)
  FootPose left_sole, right_sole;  // sole targets given to the IK
  bool left_on_ground = true, right_on_ground = true;
  int ik_iterations = 0;
  bool phase_agrees = true;  // the PhaseInfo given (if any) matches the plan's timing
};

// Optional starting state of reset() (controller.py's reset keyword arguments).
struct ResetOptions {
  std::optional<FootPose> left_sole, right_sole;     // none: standing_feet()'s, or the measured state's
  std::optional<Eigen::VectorXd> joint_positions_rad;  // IK joint order; none: the initial posture
  std::optional<Pose> base_in_world;                 // with joint_positions_rad: a measured state
  std::optional<Eigen::Vector3d> com_position_m;     // none: the posture's CoM over the feet midpoint
  double t_s = 0.0;
  int max_iterations = 100;
};

class KinematicController {
 public:
  // ConfigError names an invalid setting, a frame or a joint the model lacks.
  KinematicController(const KinematicRobot& robot, const KinematicParams& params);
  ~KinematicController();
  KinematicController(KinematicController&&) noexcept;
  KinematicController& operator=(KinematicController&&) noexcept;

  const KinematicParams& params() const;
  const std::vector<std::string>& joint_names() const;
  double delta_s() const;
  // The joint vector (IK order) of a posture by name; missing joints 0, ConfigError for an
  // unknown name.
  Eigen::VectorXd posture_vector(const std::map<std::string, double>& joint_positions_rad) const;
  // Sole poses of a posture (none: the initial one) standing on flat ground at z = 0, the feet
  // midpoint at the origin: (left, right).
  std::pair<FootPose, FootPose> standing_feet(const std::optional<Eigen::VectorXd>& posture_rad = {});

  // Start standing on both feet; the IK converges on the feet, the upright torso and the CoM.
  ControllerOutput reset(const ResetOptions& start = {});
  // Joint targets at t_s for the CoM reference (m, m/s) and the plan. next_footstep: the MPC's
  // adapted landing footstep of the step after the current one (none: the plan's); feedback:
  // the plant's measurement at the previous tick. PlanError if time goes backwards,
  // ConfigError before reset().
  ControllerOutput step(double t_s, const Eigen::Vector3d& com_ref_position_m,
                        const Eigen::Vector3d& com_ref_velocity_mps, const Plan& plan,
                        const std::optional<FootPose>& next_footstep = {},
                        const std::optional<PhaseInfo>& phase = {},
                        const std::optional<SupportFeedback>& feedback = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ismpc::kinematics
