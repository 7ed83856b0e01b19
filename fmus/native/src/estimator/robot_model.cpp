// The estimator's forward kinematics on a pinocchio::Model (Pinocchio header-only: no Pinocchio
// or Boost library is linked).
#include "ismpc/estimator/robot_model.hpp"

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>

#include "ismpc/common/plan.hpp"
#include "../common/pinocchio_model.hpp"

namespace ismpc::estimator {

struct RobotModel::Impl {
  pinocchio::Model model;
  pinocchio::Data data;
};

RobotModel::RobotModel(const ModelDescription& description) : impl_(std::make_unique<Impl>()) {
  impl_->model = build_pinocchio_model(description);
  impl_->data = pinocchio::Data(impl_->model);
}

RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

int RobotModel::nq() const { return impl_->model.nq; }

double RobotModel::mass_kg() const { return pinocchio::computeTotalMass(impl_->model); }

Eigen::VectorXd RobotModel::neutral() const { return pinocchio::neutral(impl_->model); }

int RobotModel::frame_id(const std::string& name) const {
  if (!impl_->model.existFrame(name)) throw ConfigError("the robot model has no frame '" + name + "'");
  return static_cast<int>(impl_->model.getFrameId(name));
}

int RobotModel::q_index(const std::string& joint) const {
  if (!impl_->model.existJointName(joint)) throw ConfigError("the robot model has no joint '" + joint + "'");
  return impl_->model.idx_qs[impl_->model.getJointId(joint)];
}

void RobotModel::forward(const Eigen::VectorXd& q) {
  if (q.size() != impl_->model.nq)
    throw ConfigError("a configuration of " + std::to_string(q.size()) + " values for a model of nq " +
                      std::to_string(impl_->model.nq));
  pinocchio::centerOfMass(impl_->model, impl_->data, q, false);
  pinocchio::updateFramePlacements(impl_->model, impl_->data);
}

Eigen::Vector3d RobotModel::com_m() const { return impl_->data.com[0]; }

Placement RobotModel::frame_placement(int frame) const {
  const pinocchio::SE3& p = impl_->data.oMf.at(static_cast<std::size_t>(frame));
  Placement out;
  out.rotation = p.rotation();
  out.translation_m = p.translation();
  return out;
}

}  // namespace ismpc::estimator
