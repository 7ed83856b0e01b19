// Bindings of the whole-body IK core (ismpc/kinematics/whole_body_ik.hpp) for
// ismpc.fmus.kinematics.ik.
//
// A robot model crosses as model_description()'s (joints, frames); poses as (rotation 3x3,
// translation); the kinematics as a tuple (com, com_jacobian, left rotation, left translation,
// left jacobian, right ..., torso rotation, torso jacobian, waist rotation, waist jacobian), with
// None for what was not computed; ik.py turns it into its TaskKinematics.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <vector>

#include "ismpc/kinematics/whole_body_ik.hpp"
#include "robot_description.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ismpc {
namespace {

using kinematics::IkTargets;
using kinematics::IkWeights;
using kinematics::Pose;
using kinematics::TaskKinematics;
using kinematics::WholeBodyIk;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

IkWeights weights_of(const nb::dict& d) {
  IkWeights w;
  const std::pair<const char*, double*> fields[] = {
      {"com", &w.com}, {"foot_position", &w.foot_position}, {"foot_rotation", &w.foot_rotation},
      {"torso", &w.torso}, {"waist", &w.waist}, {"posture", &w.posture}, {"damping", &w.damping},
      {"error_damping", &w.error_damping}, {"max_step_rad", &w.max_step_rad}};
  for (const auto& [key, field] : fields)
    if (d.contains(key)) *field = nb::cast<double>(d[key]);
  return w;
}

Pose pose(const Matrix3d& rotation, const Vector3d& translation_m) {
  Pose p;
  p.rotation = rotation;
  p.translation_m = translation_m;
  return p;
}

nb::object matrix_or_none(const MatrixXd& m) { return m.size() ? nb::cast(m) : nb::none(); }

nb::tuple kinematics_tuple(const TaskKinematics& k) {
  return nb::make_tuple(k.com_m, matrix_or_none(k.com_jacobian), k.left_sole.rotation, k.left_sole.translation_m,
                        matrix_or_none(k.left_sole_jacobian), k.right_sole.rotation, k.right_sole.translation_m,
                        matrix_or_none(k.right_sole_jacobian), k.torso_rotation, matrix_or_none(k.torso_jacobian),
                        k.waist_rotation ? nb::cast(*k.waist_rotation) : nb::none(),
                        matrix_or_none(k.waist_jacobian));
}

}  // namespace
}  // namespace ismpc

void bind_kinematic_controller(nb::module_& m);

void bind_kinematics(nb::module_& m) {
  using namespace ismpc;
  bind_kinematic_controller(m);
  nb::class_<WholeBodyIk>(m, "WholeBodyIk", "The whole-body differential IK (whole_body_ik.hpp)")
      .def("__init__",
           [](WholeBodyIk* self, const std::vector<JointT>& joints, const std::vector<FrameT>& frames,
              const std::string& left, const std::string& right, const std::string& torso,
              const VectorXd& lower_rad, const VectorXd& upper_rad, const VectorXd& reference_posture_rad,
              const nb::dict& weights, std::optional<std::string> waist) {
             new (self) WholeBodyIk(description_of(joints, frames), left, right, torso, lower_rad, upper_rad,
                                    reference_posture_rad, weights_of(weights), waist);
           },
           "joints"_a, "frames"_a, "left_sole_frame"_a, "right_sole_frame"_a, "torso_frame"_a, "lower_rad"_a,
           "upper_rad"_a, "reference_posture_rad"_a, "weights"_a, "waist_frame"_a.none(),
           "model_description()'s (joints, frames), the task frames, the actuated joints' limits, "
           "IkWeights' fields by name")
      .def_prop_ro("lower_rad", &WholeBodyIk::lower_rad)
      .def_prop_ro("upper_rad", &WholeBodyIk::upper_rad)
      .def_prop_rw("reference_posture_rad", &WholeBodyIk::reference_posture_rad,
                   &WholeBodyIk::set_reference_posture_rad)
      .def("kinematics", [](WholeBodyIk& ik, const VectorXd& q, bool jacobians) {
             return kinematics_tuple(ik.kinematics(q, jacobians));
           }, "q"_a, "jacobians"_a = true)
      .def(
          "solve",
          [](WholeBodyIk& ik, const VectorXd& q, const Vector3d& com_m, const Matrix3d& left_rotation,
             const Vector3d& left_m, const Matrix3d& right_rotation, const Vector3d& right_m,
             const Matrix3d& torso_rotation, std::optional<VectorXd> posture_rad,
             std::optional<Matrix3d> waist_rotation, double left_weight, double right_weight,
             const std::vector<int>& fixed_joints, int max_iterations, double tolerance_m, double tolerance_rad) {
            IkTargets t;
            t.com_position_m = com_m;
            t.left_sole = pose(left_rotation, left_m);
            t.right_sole = pose(right_rotation, right_m);
            t.torso_rotation = torso_rotation;
            t.posture_rad = posture_rad;
            t.waist_rotation = waist_rotation;
            t.left_weight = left_weight;
            t.right_weight = right_weight;
            t.fixed_joints = fixed_joints;
            const kinematics::IkResult r = ik.solve(q, t, max_iterations, tolerance_m, tolerance_rad);
            const kinematics::TaskErrors& e = r.errors;
            return nb::make_tuple(r.q,
                                  nb::make_tuple(e.com_m, e.left_sole_m, e.left_sole_rad, e.right_sole_m,
                                                 e.right_sole_rad, e.torso_rad, e.posture_rad, e.waist_rad),
                                  r.iterations, r.converged, kinematics_tuple(r.kinematics));
          },
          "q"_a, "com_m"_a, "left_rotation"_a, "left_m"_a, "right_rotation"_a, "right_m"_a, "torso_rotation"_a,
          "posture_rad"_a.none(), "waist_rotation"_a.none(), "left_weight"_a, "right_weight"_a,
          "fixed_joints"_a, "max_iterations"_a, "tolerance_m"_a, "tolerance_rad"_a,
          "IK iterations from q: (q, errors as TaskErrors' fields, iterations, converged, kinematics)")
      .def(
          "velocities",
          [](const WholeBodyIk& ik, const MatrixXd& com_jacobian, const MatrixXd& left_jacobian,
             const MatrixXd& right_jacobian, const MatrixXd& torso_jacobian, std::optional<MatrixXd> waist_jacobian,
             const Vector3d& com_velocity_mps, const Eigen::Matrix<double, 6, 1>& left_twist,
             const Eigen::Matrix<double, 6, 1>& right_twist, double left_weight, double right_weight,
             const std::vector<int>& fixed_joints, std::optional<VectorXd> fixed_rates_radps) {
            TaskKinematics k;
            k.com_jacobian = com_jacobian;
            k.left_sole_jacobian = left_jacobian;
            k.right_sole_jacobian = right_jacobian;
            k.torso_jacobian = torso_jacobian;
            if (waist_jacobian) k.waist_jacobian = *waist_jacobian;
            return ik.velocities(k, com_velocity_mps, left_twist, right_twist, left_weight, right_weight,
                                 fixed_joints, fixed_rates_radps);
          },
          "com_jacobian"_a, "left_jacobian"_a, "right_jacobian"_a, "torso_jacobian"_a, "waist_jacobian"_a.none(),
          "com_velocity_mps"_a, "left_twist"_a, "right_twist"_a, "left_weight"_a, "right_weight"_a,
          "fixed_joints"_a, "fixed_rates_radps"_a.none(),
          "the generalised velocity realising the task velocities at the kinematics of these Jacobians");
}
