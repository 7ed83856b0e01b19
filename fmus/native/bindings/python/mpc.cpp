// Bindings of the IS-MPC core (ismpc/mpc/*.hpp) for ismpc.fmus.mpc.controller.
//
// The parameters cross as a dict of MpcParams' fields, the plan as the planner submodule's Plan,
// the CoM as two 3-sequences; a tick's output as a dict of MpcOutput's fields (numbers, strings,
// nested lists), which ismpc.fmus.mpc.controller turns into its MpcOutput.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <optional>
#include <vector>

#include "ismpc/mpc/controller.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ismpc {
namespace {

mpc::MpcParams params_of(const nb::dict& d) {
  mpc::MpcParams p;
  auto real = [&](const char* key, double& field) {
    if (d.contains(key)) field = nb::cast<double>(d[key]);
  };
  real("mass_kg", p.mass_kg); real("delta_s", p.delta_s); real("control_horizon_s", p.control_horizon_s);
  real("preview_horizon_s", p.preview_horizon_s); real("f_min_N", p.f_min_N);
  real("zmp_box_x_m", p.zmp_box_x_m); real("zmp_box_y_m", p.zmp_box_y_m);
  real("kin_box_x_m", p.kin_box_x_m); real("kin_box_y_m", p.kin_box_y_m);
  real("lateral_displacement_m", p.lateral_displacement_m); real("alpha_z", p.alpha_z);
  real("beta_z", p.beta_z); real("alpha_xy", p.alpha_xy); real("beta_xy", p.beta_xy);
  real("kin_sigma", p.kin_sigma); real("kin_max_step_height_m", p.kin_max_step_height_m);
  real("swing_speed_max_mps", p.swing_speed_max_mps); real("friction_coefficient", p.friction_coefficient);
  real("swing_zmp_gain_m_per_mps2", p.swing_zmp_gain_m_per_mps2); real("gravity_mps2", p.gravity_mps2);
  if (d.contains("max_footsteps")) p.max_footsteps = nb::cast<int>(d["max_footsteps"]);
  if (d.contains("solver")) p.solver = nb::cast<std::string>(d["solver"]);
  if (d.contains("footstep_adaptation")) p.footstep_adaptation = nb::cast<bool>(d["footstep_adaptation"]);
  return p;
}

std::vector<double> vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
std::vector<double> vec3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

std::vector<std::vector<double>> rows(const Eigen::MatrixXd& m) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out[static_cast<std::size_t>(i)].push_back(m(i, j));
  return out;
}

nb::dict output_dict(const mpc::MpcOutput& o) {
  nb::dict d;
  d["t_s"] = o.t_s;
  d["com_position_m"] = vec3(o.com_position_m);
  d["com_velocity_mps"] = vec3(o.com_velocity_mps);
  d["com_acceleration_mps2"] = vec3(o.com_acceleration_mps2);
  d["zmp_m"] = vec3(o.zmp_m);
  d["f_z_N"] = o.f_z_N;
  d["lambda_1ps2"] = o.lambda_1ps2;
  d["com_height_ref_m"] = o.com_height_ref_m;
  d["footsteps_m"] = rows(o.footsteps_m);
  d["footstep_indices"] = std::vector<int>(o.footstep_indices.data(), o.footstep_indices.data() + o.footstep_indices.size());
  d["next_footstep_index"] = o.next_footstep_index;
  d["phase"] = o.phase;
  d["support_side"] = o.support_side;
  d["phase_time_left_s"] = o.phase_time_left_s;
  d["qp_z_status"] = o.qp_z_status;
  d["qp_xy_status"] = o.qp_xy_status;
  d["fallback"] = o.fallback;
  d["qp_z_ms"] = o.qp_z_ms;
  d["qp_xy_ms"] = o.qp_xy_ms;
  d["tick_ms"] = o.tick_ms;
  d["zmp_prediction_m"] = rows(o.zmp_prediction_m);
  d["z_prediction_m"] = vec(o.z_prediction_m);
  return d;
}

}  // namespace
}  // namespace ismpc

void bind_mpc(nb::module_& m) {
  using namespace ismpc;
  nb::class_<mpc::IsMpc>(m, "IsMpc", "The two-stage IS-MPC (controller.hpp): one tick per step()")
      .def("__init__", [](mpc::IsMpc* self, const nb::dict& params) { new (self) mpc::IsMpc(params_of(params)); },
           "params"_a, "MpcParams' fields by name (ConfigError on an invalid one)")
      .def(
          "step",
          [](mpc::IsMpc& s, double t_s, const std::array<double, 3>& position_m,
             const std::array<double, 3>& velocity_mps, const Plan& plan,
             std::optional<std::array<double, 2>> swing_foot_xy) {
            mpc::ComState com;
            com.position_m << position_m[0], position_m[1], position_m[2];
            com.velocity_mps << velocity_mps[0], velocity_mps[1], velocity_mps[2];
            const mpc::MpcOutput out = s.step(t_s, com, plan, swing_foot_xy ? swing_foot_xy->data() : nullptr);
            return output_dict(out);
          },
          "t_s"_a, "position_m"_a, "velocity_mps"_a, "plan"_a, "swing_foot_xy"_a.none(),
          "One tick at t_s from the CoM state: MpcOutput's fields by name")
      .def_prop_ro("fallbacks", &mpc::IsMpc::fallbacks, "QP-xy fallbacks so far")
      .def_prop_ro("ticks", &mpc::IsMpc::ticks, "ticks so far");
  m.def(
      "proxqp_solve",
      [](const mpc::MatrixXd& H, const mpc::VectorXd& g, const mpc::MatrixXd& A, const mpc::VectorXd& b,
         const mpc::MatrixXd& C, const mpc::VectorXd& l, const mpc::VectorXd& u, int max_iter) {
        mpc::ProxQpWorkspace workspace(1e-9, 200, false, true);
        const mpc::Solution s = workspace.solve(mpc::Problem{H, g, A, b, C, l, u}, max_iter);
        nb::dict out;
        out["found"] = s.found;
        out["status"] = s.status;
        out["iterations"] = s.iterations;
        out["x"] = s.found ? nb::cast(s.x) : nb::none();
        return out;
      },
      "H"_a, "g"_a, "A"_a, "b"_a, "C"_a, "l"_a, "u"_a, "max_iter"_a = -1,
      "One solve in a fresh QP-xy ProxQP workspace (qp.hpp) within max_iter outer iterations "
      "(< 0: two tries of 200): found, status, iterations, x");
}
