// A robot model as it crosses the binding: the (joints, frames) tuples of
// ismpc.fmus.estimator.model_data.model_description.
#pragma once

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <tuple>
#include <vector>

#include "ismpc/estimator/robot_model.hpp"

namespace ismpc {

using JointT = std::tuple<std::string, std::string, int, Eigen::Vector3d, Eigen::Matrix3d, Eigen::Vector3d, double,
                          Eigen::Vector3d, Eigen::Matrix3d>;
using FrameT = std::tuple<std::string, std::string, int, int, Eigen::Matrix3d, Eigen::Vector3d>;

inline estimator::ModelDescription description_of(const std::vector<JointT>& joints,
                                                  const std::vector<FrameT>& frames) {
  estimator::ModelDescription d;
  for (const auto& [name, kind, parent, axis, rotation, translation, mass, com, inertia] : joints)
    d.joints.push_back({name, kind, parent, axis, {rotation, translation}, mass, com, inertia});
  for (const auto& [name, kind, parent_joint, parent_frame, rotation, translation] : frames)
    d.frames.push_back({name, kind, parent_joint, parent_frame, {rotation, translation}});
  return d;
}

}  // namespace ismpc
