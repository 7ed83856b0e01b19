#include "ismpc/fmi/robot_json.hpp"

#include "ismpc/common/plan.hpp"

namespace ismpc::fmi {

const json::Value& member(const json::Value& v, const std::string& key, const std::string& where) {
  const json::Value* m = v.find(key);
  if (m == nullptr) throw ConfigError(where + " has no " + key);
  return *m;
}

Eigen::Vector3d vector3_of(const json::Value& v, const std::string& where) {
  const auto& a = v.array(where);
  if (a.size() != 3) throw ConfigError(where + " must have 3 numbers");
  return {a[0].number(where), a[1].number(where), a[2].number(where)};
}

Eigen::Matrix3d matrix3_of(const json::Value& v, const std::string& where) {
  const auto& a = v.array(where);
  if (a.size() != 9) throw ConfigError(where + " must have 9 numbers (row-major 3x3)");
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = a[static_cast<std::size_t>(i)].number(where);
  return m;
}

Eigen::VectorXd vector_of(const json::Value& v, const std::string& where) {
  const auto& a = v.array(where);
  Eigen::VectorXd out(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) out[static_cast<Eigen::Index>(i)] = a[i].number(where);
  return out;
}

estimator::ModelDescription model_of(const json::Value& robot, const std::string& where) {
  estimator::ModelDescription d;
  for (const json::Value& j : member(robot, "joints", where).array(where + ".joints")) {
    const std::string at = where + ".joints[" + std::to_string(d.joints.size()) + "]";
    d.joints.push_back({member(j, "name", at).string(at), member(j, "kind", at).string(at),
                        static_cast<int>(member(j, "parent", at).number(at)), vector3_of(member(j, "axis", at), at),
                        {matrix3_of(member(j, "rotation", at), at), vector3_of(member(j, "translation_m", at), at)},
                        member(j, "mass_kg", at).number(at), vector3_of(member(j, "com_m", at), at),
                        matrix3_of(member(j, "inertia_kgm2", at), at)});
  }
  for (const json::Value& f : member(robot, "frames", where).array(where + ".frames")) {
    const std::string at = where + ".frames[" + std::to_string(d.frames.size()) + "]";
    d.frames.push_back({member(f, "name", at).string(at), member(f, "kind", at).string(at),
                        static_cast<int>(member(f, "parent_joint", at).number(at)),
                        static_cast<int>(member(f, "parent_frame", at).number(at)),
                        {matrix3_of(member(f, "rotation", at), at), vector3_of(member(f, "translation_m", at), at)}});
  }
  return d;
}

const json::Value& robot_entry(const json::Value& robots, const std::string& robot, const std::string& resource) {
  const json::Value* entry = robots.find(robot);
  if (entry == nullptr) {
    std::string valid;
    for (const auto& [name, _] : robots.object(resource)) valid += (valid.empty() ? "" : ", ") + name;
    throw ConfigError("unknown robot '" + robot + "'; valid robots: " + valid);
  }
  return *entry;
}

}  // namespace ismpc::fmi
