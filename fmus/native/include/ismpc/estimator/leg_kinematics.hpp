// Leg kinematics: the base position, the sole poses and the whole-body CoM from the IMU
// orientation, the encoders and the feet bearing load. The C++ twin of
// ismpc/fmus/estimator/leg_kinematics.py (its docstring has the rules). Positions in m, world
// frame, z up; rotations world from frame; sides indexed 0 (left) and 1 (right).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ismpc/common/terrain.hpp"
#include "ismpc/estimator/robot_model.hpp"

namespace ismpc::estimator {

constexpr double kHoldGateM = 0.005;  // an unloaded foot stays anchored this close to the expected CoM
constexpr int kLeft = 0, kRight = 1;
const char* side_name(int side);

template <typename T>
using PerSide = std::array<T, 2>;

// The CoM and the sole frames relative to the base link origin, world axes.
struct Offsets {
  Eigen::Vector3d com_m;
  PerSide<Eigen::Vector3d> soles_m;
  PerSide<Eigen::Matrix3d> rotations;
};

// Leg kinematics at one instant; base_position_m and com_position_m are NaN without any anchor
// or guess.
struct KinematicEstimate {
  Eigen::Vector3d base_position_m, com_position_m;
  PerSide<Eigen::Vector3d> sole_positions_m;  // sole frame origins
  PerSide<Eigen::Matrix3d> sole_rotations;
  PerSide<bool> anchored{};                   // the feet the base was placed from

  bool any_anchored() const { return anchored[0] || anchored[1]; }
  double sole_yaw_rad(int side) const;        // heading about world z of the sole's x axis
};

class LegKinematics {
 public:
  // The terrain map the anchored feet rest on (none: each on its lowest corner at the height it
  // landed at); the sole a foot_length_m x foot_width_m rectangle centred on its frame's origin.
  LegKinematics(RobotModel model, const std::string& left_sole_frame, const std::string& right_sole_frame,
                const std::vector<std::string>& joint_names, double foot_length_m, double foot_width_m,
                std::optional<Terrain> terrain);

  double mass_kg() const { return mass_kg_; }
  // For the base orientation quat_xyzw (normalised here) and the joint angles (joint_names order).
  Offsets offsets(const Eigen::Vector4d& quat_xyzw, const Eigen::VectorXd& joints_rad);
  // Standing on both feet with the base link origin at base_position_m.
  KinematicEstimate reset(const Eigen::Vector3d& base_position_m, const Eigen::Vector4d& quat_xyzw,
                          const Eigen::VectorXd& joints_rad);
  // The estimate for this instant's offsets: load_N the normal force on each foot (0: no load),
  // com_guess_m where the CoM is expected (NaN: no guess).
  KinematicEstimate locate(const Offsets& offsets, const PerSide<double>& load_N, const Eigen::Vector3d& com_guess_m);
  // The anchors: (x, y of the sole origin, ground height), none for a foot off the ground.
  const PerSide<std::optional<Eigen::Vector3d>>& anchors() const { return anchors_; }

 private:
  Eigen::Matrix<double, 3, 4> corners_from_origin(const Eigen::Matrix3d& rotation) const;
  Eigen::Vector3d anchor(const Eigen::Vector3d& origin_m, const Eigen::Matrix3d& rotation) const;
  Eigen::Vector3d origin(const Eigen::Vector3d& anchor_m, const Eigen::Matrix3d& rotation) const;

  RobotModel model_;
  double mass_kg_;
  PerSide<int> frames_;
  std::vector<int> q_index_;
  std::optional<Terrain> terrain_;
  Eigen::Matrix<double, 3, 4> corners_m_;  // the sole's corners in its frame
  PerSide<std::optional<Eigen::Vector3d>> anchors_;
};

}  // namespace ismpc::estimator
