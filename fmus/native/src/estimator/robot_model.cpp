// The only translation unit that includes Pinocchio (header-only: no Pinocchio or Boost library
// is linked).
#include "ismpc/estimator/robot_model.hpp"

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/multibody.hpp>

#include "ismpc/common/plan.hpp"

namespace ismpc::estimator {

struct RobotModel::Impl {
  pinocchio::Model model;
  pinocchio::Data data;
};

namespace {

pinocchio::SE3 se3_of(const Placement& p) { return pinocchio::SE3(p.rotation, p.translation_m); }

pinocchio::JointModel joint_model_of(const JointDescription& j) {
  if (j.kind == "free_flyer") return pinocchio::JointModelFreeFlyer();
  if (j.kind == "revolute_x") return pinocchio::JointModelRX();
  if (j.kind == "revolute_y") return pinocchio::JointModelRY();
  if (j.kind == "revolute_z") return pinocchio::JointModelRZ();
  if (j.kind == "revolute") return pinocchio::JointModelRevoluteUnaligned(j.axis);
  throw ConfigError("joint '" + j.name + "' is of kind '" + j.kind + "': the native estimator knows "
                    "free_flyer, revolute_x, revolute_y, revolute_z and revolute");
}

pinocchio::FrameType frame_type_of(const FrameDescription& f) {
  if (f.kind == "op") return pinocchio::OP_FRAME;
  if (f.kind == "joint") return pinocchio::JOINT;
  if (f.kind == "fixed_joint") return pinocchio::FIXED_JOINT;
  if (f.kind == "body") return pinocchio::BODY;
  if (f.kind == "sensor") return pinocchio::SENSOR;
  throw ConfigError("frame '" + f.name + "' is of kind '" + f.kind + "': one of op, joint, fixed_joint, body, sensor");
}

}  // namespace

RobotModel::RobotModel(const ModelDescription& description) : impl_(std::make_unique<Impl>()) {
  pinocchio::Model& model = impl_->model;
  for (const JointDescription& j : description.joints) {
    if (j.parent < 0 || j.parent >= model.njoints)
      throw ConfigError("joint '" + j.name + "' has the parent " + std::to_string(j.parent) +
                        ", not a joint before it");
    const pinocchio::JointIndex id = model.addJoint(static_cast<pinocchio::JointIndex>(j.parent),
                                                    joint_model_of(j), se3_of(j.placement), j.name);
    model.inertias[id] = pinocchio::Inertia(j.mass_kg, j.com_m, pinocchio::Symmetric3(j.inertia_kgm2));
  }
  for (const FrameDescription& f : description.frames) {
    if (f.parent_joint < 0 || f.parent_joint >= model.njoints || f.parent_frame < 0 ||
        f.parent_frame >= model.nframes)
      throw ConfigError("frame '" + f.name + "' has a parent joint or frame the model does not have");
    model.addFrame(pinocchio::Frame(f.name, static_cast<pinocchio::JointIndex>(f.parent_joint),
                                    static_cast<pinocchio::FrameIndex>(f.parent_frame), se3_of(f.placement),
                                    frame_type_of(f)),
                   false);
  }
  impl_->data = pinocchio::Data(model);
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
