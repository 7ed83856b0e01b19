// Building a pinocchio::Model from a robot description (pinocchio_model.hpp).
#include "pinocchio_model.hpp"


#include "ismpc/common/plan.hpp"

namespace ismpc {

using estimator::FrameDescription;
using estimator::JointDescription;
using estimator::Placement;

namespace {

pinocchio::SE3 se3_of(const Placement& p) { return pinocchio::SE3(p.rotation, p.translation_m); }

pinocchio::JointModel joint_model_of(const JointDescription& j) {
  if (j.kind == "free_flyer") return pinocchio::JointModelFreeFlyer();
  if (j.kind == "revolute_x") return pinocchio::JointModelRX();
  if (j.kind == "revolute_y") return pinocchio::JointModelRY();
  if (j.kind == "revolute_z") return pinocchio::JointModelRZ();
  if (j.kind == "revolute") return pinocchio::JointModelRevoluteUnaligned(j.axis);
  throw ConfigError("joint '" + j.name + "' is of kind '" + j.kind + "': the native cores know "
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

pinocchio::Model build_pinocchio_model(const estimator::ModelDescription& description) {
  pinocchio::Model model;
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
  return model;
}

}  // namespace ismpc
