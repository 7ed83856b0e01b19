// Robot data in the FMUs' JSON resources (written by ismpc/fmus/fmi/native_build.py): the
// kinematic tree of a robot's URDF as ismpc/fmus/estimator/model_data.py describes it (matrices
// row-major), and the lookups the FMUs share to read it. Every error is a ConfigError naming the
// entry (`where`).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "ismpc/estimator/robot_model.hpp"
#include "ismpc/fmi/json.hpp"

namespace ismpc::fmi {

const json::Value& member(const json::Value& v, const std::string& key, const std::string& where);
Eigen::Vector3d vector3_of(const json::Value& v, const std::string& where);
Eigen::Matrix3d matrix3_of(const json::Value& v, const std::string& where);  // 9 numbers, row-major
Eigen::VectorXd vector_of(const json::Value& v, const std::string& where);   // any length

// The model description of an entry with "joints" and "frames" lists.
estimator::ModelDescription model_of(const json::Value& robot, const std::string& where);

// The entry of `robot` in a resource holding one object per robot; the error lists the robots.
const json::Value& robot_entry(const json::Value& robots, const std::string& robot, const std::string& resource);

}  // namespace ismpc::fmi
