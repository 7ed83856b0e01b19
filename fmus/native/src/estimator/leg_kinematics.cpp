#include "ismpc/estimator/leg_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ismpc/common/plan.hpp"

namespace ismpc::estimator {

const char* side_name(int side) { return side == kLeft ? "left" : "right"; }

double KinematicEstimate::sole_yaw_rad(int side) const {
  const Eigen::Matrix3d& rot = sole_rotations[static_cast<std::size_t>(side)];
  return std::atan2(rot(1, 0), rot(0, 0));
}

LegKinematics::LegKinematics(RobotModel model, const std::string& left_sole_frame,
                             const std::string& right_sole_frame, const std::vector<std::string>& joint_names,
                             double foot_length_m, double foot_width_m, std::optional<Terrain> terrain)
    : model_(std::move(model)), mass_kg_(model_.mass_kg()), terrain_(std::move(terrain)) {
  frames_ = {model_.frame_id(left_sole_frame), model_.frame_id(right_sole_frame)};
  for (const std::string& joint : joint_names) q_index_.push_back(model_.q_index(joint));
  const double half_l = 0.5 * foot_length_m, half_w = 0.5 * foot_width_m;
  int k = 0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) corners_m_.col(k++) = Eigen::Vector3d(sx * half_l, sy * half_w, 0.0);
}

Offsets LegKinematics::offsets(const Eigen::Vector4d& quat_xyzw, const Eigen::VectorXd& joints_rad) {
  if (joints_rad.size() != static_cast<Eigen::Index>(q_index_.size()))
    throw ConfigError("the leg kinematics read " + std::to_string(joints_rad.size()) + " joint angles for " +
                      std::to_string(q_index_.size()) + " joints");
  Eigen::VectorXd q = model_.neutral();
  q.segment<4>(3) = quat_xyzw / quat_xyzw.norm();
  for (std::size_t i = 0; i < q_index_.size(); ++i) q[q_index_[i]] = joints_rad[static_cast<Eigen::Index>(i)];
  model_.forward(q);
  Offsets out;
  out.com_m = model_.com_m();
  for (std::size_t s = 0; s < 2; ++s) {
    const Placement p = model_.frame_placement(frames_[s]);
    out.soles_m[s] = p.translation_m;
    out.rotations[s] = p.rotation;
  }
  return out;
}

KinematicEstimate LegKinematics::reset(const Eigen::Vector3d& base_position_m, const Eigen::Vector4d& quat_xyzw,
                                       const Eigen::VectorXd& joints_rad) {
  const Offsets o = offsets(quat_xyzw, joints_rad);
  KinematicEstimate out{base_position_m, base_position_m + o.com_m, {}, o.rotations, {true, true}};
  for (std::size_t s = 0; s < 2; ++s) {
    out.sole_positions_m[s] = base_position_m + o.soles_m[s];
    anchors_[s] = anchor(out.sole_positions_m[s], o.rotations[s]);
  }
  return out;
}

KinematicEstimate LegKinematics::locate(const Offsets& o, const PerSide<double>& load_N,
                                        const Eigen::Vector3d& com_guess_m) {
  const bool guessed = com_guess_m.allFinite();
  const PerSide<bool> loaded{load_N[0] > 0.0, load_N[1] > 0.0};
  PerSide<Eigen::Vector3d> origins;
  for (std::size_t s = 0; s < 2; ++s) {
    if (!anchors_[s]) continue;
    origins[s] = origin(*anchors_[s], o.rotations[s]);
    const bool held = guessed && (origins[s] - o.soles_m[s] + o.com_m - com_guess_m).norm() <= kHoldGateM;
    if (!loaded[s] && !held) anchors_[s].reset();
  }
  const PerSide<bool> kept{anchors_[0].has_value(), anchors_[1].has_value()};
  const PerSide<bool> bearing{kept[0] && loaded[0], kept[1] && loaded[1]};
  const bool any_bearing = bearing[0] || bearing[1];
  Eigen::Vector3d base = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (kept[0] || kept[1]) {  // load-weighted over the loaded anchors; all alike when none bears load now
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    double total = 0.0;
    bool first = true;
    for (std::size_t s = 0; s < 2; ++s) {
      if (!(any_bearing ? bearing[s] : kept[s])) continue;
      const double w = any_bearing ? load_N[s] : 1.0;
      const Eigen::Vector3d term = w * (origins[s] - o.soles_m[s]);
      weighted = first ? term : Eigen::Vector3d(weighted + term);
      total = first ? w : total + w;
      first = false;
    }
    base = weighted / total;
  } else if (guessed) {
    base = com_guess_m - o.com_m;
  }
  for (std::size_t s = 0; s < 2; ++s)
    if (loaded[s] && !anchors_[s] && base.allFinite())
      anchors_[s] = anchor(base + o.soles_m[s], o.rotations[s]);  // touchdown: where it is now
  KinematicEstimate out{base, base + o.com_m, {base + o.soles_m[0], base + o.soles_m[1]}, o.rotations, kept};
  return out;
}

Eigen::Matrix<double, 3, 4> LegKinematics::corners_from_origin(const Eigen::Matrix3d& rotation) const {
  return rotation * corners_m_;
}

Eigen::Vector3d LegKinematics::anchor(const Eigen::Vector3d& origin_m, const Eigen::Matrix3d& rotation) const {
  return {origin_m[0], origin_m[1], origin_m[2] + corners_from_origin(rotation).row(2).minCoeff()};
}

Eigen::Vector3d LegKinematics::origin(const Eigen::Vector3d& anchor_m, const Eigen::Matrix3d& rotation) const {
  const Eigen::Matrix<double, 3, 4> corners = corners_from_origin(rotation);
  if (terrain_) {
    std::optional<double> top;
    for (int i = 0; i < 4; ++i) {
      const std::optional<double> h = ground_height_m(*terrain_, anchor_m[0] + corners(0, i), anchor_m[1] + corners(1, i));
      if (h) top = top ? std::max(*top, *h - corners(2, i)) : *h - corners(2, i);
    }
    if (top) return {anchor_m[0], anchor_m[1], *top};
  }
  return {anchor_m[0], anchor_m[1], anchor_m[2] - corners.row(2).minCoeff()};
}

}  // namespace ismpc::estimator
