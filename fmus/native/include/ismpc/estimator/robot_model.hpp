// The robot's kinematic tree as plain data, and its forward kinematics (Pinocchio, header-only,
// behind this interface: only robot_model.cpp includes it). The description is the Python
// pinocchio.Model's, which ismpc/fmus/estimator/model_data.py extracts from the robot's URDF
// (no URDF parser here). Lengths in m, masses in kg, placements in the parent's frame.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace ismpc::estimator {

struct Placement {  // a rigid transform: x_parent = rotation x_child + translation_m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
};

// One joint of the tree (joint 0, the universe, is implicit: the description starts at joint 1).
// kind: "free_flyer", "revolute_x", "revolute_y", "revolute_z" or "revolute" (about axis).
struct JointDescription {
  std::string name, kind;
  int parent = 0;                                   // the parent joint's index (0: the universe)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // "revolute" only
  Placement placement;                              // the joint frame in its parent joint's
  double mass_kg = 0;                               // the bodies the joint carries, all together
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();  // their CoM, joint frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the CoM, joint axes
};

// kind: "op", "joint", "fixed_joint", "body" or "sensor" (Pinocchio's frame types).
struct FrameDescription {
  std::string name, kind;
  int parent_joint = 0, parent_frame = 0;
  Placement placement;  // in the parent joint's frame
};

struct ModelDescription {
  std::vector<JointDescription> joints;  // in the tree's order: a parent before its children
  std::vector<FrameDescription> frames;  // from frame 1 (frame 0, the universe, is implicit)
};

// Forward kinematics of a description: the whole-body CoM and the frames' placements in the
// world at a configuration q (Pinocchio's layout: a free flyer's x, y, z, quaternion x, y, z, w).
class RobotModel {
 public:
  explicit RobotModel(const ModelDescription& description);  // ConfigError on an invalid one
  ~RobotModel();
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;

  int nq() const;
  double mass_kg() const;
  Eigen::VectorXd neutral() const;
  int frame_id(const std::string& name) const;    // ConfigError if the model has no such frame
  int q_index(const std::string& joint) const;    // first configuration index; ConfigError if none

  // The kinematics at q: then com_m() and frame_placement() are those of q.
  void forward(const Eigen::VectorXd& q);
  Eigen::Vector3d com_m() const;
  Placement frame_placement(int frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ismpc::estimator
