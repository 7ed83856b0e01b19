// Bindings of the state estimator core (ismpc/estimator/*.hpp) for ismpc.fmus.estimator.
//
// Vectors cross as 3-sequences (a CoP of None: no CoP, a flight); the filter's states and
// covariances come back as numpy arrays. A robot model crosses as the (joints, frames) tuples of
// ismpc.fmus.estimator.model_data.model_description; the ground the feet rest on as (patches,
// ramps) of the planner's terrain tuples (x0, x1, y0, y1, z[, slope_deg]); an estimate as a dict
// of the Estimate's fields (ismpc.fmus.estimator.estimator), sides as "left", "right".
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include "ismpc/estimator/com_filter.hpp"
#include "ismpc/estimator/estimator.hpp"
#include "ismpc/estimator/leg_kinematics.hpp"
#include "ismpc/estimator/robot_model.hpp"
#include "robot_description.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ismpc {
namespace {

using estimator::ComFilter;
using V3 = std::array<double, 3>;

Eigen::Vector3d vec(const V3& v) { return {v[0], v[1], v[2]}; }

const estimator::AxisKalman& axis_of(const ComFilter& f, int i) {
  if (i < 0 || i > 2) throw nb::index_error("the CoM filter's axes are 0, 1 and 2");
  return f.axis(i);
}

Eigen::Vector3d cop_of(const std::optional<V3>& cop_m) {
  return cop_m ? vec(*cop_m) : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

void bind_robot_model(nb::module_& m) {
  using estimator::RobotModel;
  nb::class_<RobotModel>(m, "RobotModel", "Forward kinematics of a robot description (robot_model.hpp)")
      .def("__init__",
           [](RobotModel* self, const std::vector<JointT>& joints, const std::vector<FrameT>& frames) {
             new (self) RobotModel(description_of(joints, frames));
           },
           "joints"_a, "frames"_a, "the model of model_description()'s (joints, frames)")
      .def_prop_ro("nq", &RobotModel::nq)
      .def_prop_ro("mass_kg", &RobotModel::mass_kg)
      .def("neutral", &RobotModel::neutral)
      .def("frame_id", &RobotModel::frame_id, "name"_a)
      .def("q_index", &RobotModel::q_index, "joint"_a)
      .def("forward", &RobotModel::forward, "q"_a, "the kinematics at the configuration q")
      .def_prop_ro("com_m", &RobotModel::com_m, "the whole-body CoM at the last forward()")
      .def(
          "frame_placement",
          [](const RobotModel& r, int frame) {
            if (frame < 0) throw nb::index_error("a frame index is >= 0");
            const estimator::Placement p = r.frame_placement(frame);
            return std::make_pair(p.rotation, p.translation_m);
          },
          "frame"_a, "(rotation 3x3, translation m) of a frame in the world at the last forward()");
}

using PatchT = std::tuple<double, double, double, double, double>;
using RampT = std::tuple<double, double, double, double, double, double>;
using GroundT = std::tuple<std::vector<PatchT>, std::vector<RampT>>;

Terrain ground_of(const GroundT& ground) {
  Terrain out;
  for (const auto& [x0, x1, y0, y1, z] : std::get<0>(ground)) out.patches.push_back({{x0, x1}, {y0, y1}, z});
  for (const auto& [x0, x1, y0, y1, z, slope] : std::get<1>(ground)) out.ramps.push_back({{x0, x1}, {y0, y1}, z, slope});
  return out;
}

estimator::SensorReadings readings_of(double t_s, const Eigen::VectorXd& joints_rad, const Eigen::Vector4d& quat_xyzw,
                                      const V3& left_force_N, const V3& right_force_N,
                                      const std::array<double, 2>& left_cop_m, const std::array<double, 2>& right_cop_m) {
  return {t_s, joints_rad, quat_xyzw, {vec(left_force_N), vec(right_force_N)},
          {Eigen::Vector2d(left_cop_m[0], left_cop_m[1]), Eigen::Vector2d(right_cop_m[0], right_cop_m[1])}};
}

nb::object array_of(const Eigen::VectorXd& v) { return nb::cast(Eigen::VectorXd(v), nb::rv_policy::move); }

nb::dict estimate_dict(const estimator::Estimate& e) {
  nb::dict d;
  d["t_s"] = e.t_s;
  const std::pair<const char*, const Eigen::VectorXd> vectors[] = {
      {"com_position_m", e.com_position_m}, {"com_velocity_mps", e.com_velocity_mps},
      {"kinematic_com_m", e.kinematic_com_m}, {"zmp_m", e.zmp_m}, {"base_position_m", e.base_position_m},
      {"base_orientation_quat_xyzw", e.base_orientation_quat_xyzw}};
  for (const auto& [name, v] : vectors) d[name] = array_of(v);
  d["sole_contact"] = e.sole_contact;
  nb::list stance;
  for (int s = 0; s < 2; ++s) {
    const std::string side = estimator::side_name(s);
    d[(side + "_contact").c_str()] = e.contact[s];
    d[(side + "_sole_yaw_rad").c_str()] = e.sole_yaw_rad[s];
    const Eigen::Vector3d& p = e.sole_position_m[s];
    d[(side + "_sole_position_m").c_str()] = nb::make_tuple(p[0], p[1], p[2]);
    if (e.stance[s]) stance.append(side);
  }
  d["stance"] = nb::tuple(stance);
  return d;
}

void bind_state_estimator(nb::module_& m) {
  using estimator::StateEstimator;
  nb::class_<StateEstimator>(m, "StateEstimator", "Leg kinematics and the CoM filter of one robot (estimator.hpp)")
      .def("__init__",
           [](StateEstimator* self, const std::vector<JointT>& joints, const std::vector<FrameT>& frames,
              const std::string& left_sole_frame, const std::string& right_sole_frame,
              const std::vector<std::string>& joint_names, double period_s, double foot_length_m, double foot_width_m,
              double force_noise_std_N, const std::string& horizontal, std::optional<GroundT> ground) {
             estimator::LegKinematics legs(estimator::RobotModel(description_of(joints, frames)), left_sole_frame,
                                           right_sole_frame, joint_names, foot_length_m, foot_width_m,
                                           ground ? std::optional<Terrain>(ground_of(*ground)) : std::nullopt);
             new (self) StateEstimator(std::move(legs), period_s, force_noise_std_N,
                                       estimator::horizontal_model_of(horizontal));
           },
           "joints"_a, "frames"_a, "left_sole_frame"_a, "right_sole_frame"_a, "joint_names"_a, "period_s"_a,
           "foot_length_m"_a, "foot_width_m"_a, "force_noise_std_N"_a, "horizontal"_a, "ground"_a.none(),
           "the estimator of a robot model; ground None: no terrain map")
      .def(
          "reset",
          [](StateEstimator& e, double t_s, const Eigen::VectorXd& joints_rad, const Eigen::Vector4d& quat_xyzw,
             const V3& left_force_N, const V3& right_force_N, const std::array<double, 2>& left_cop_m,
             const std::array<double, 2>& right_cop_m, const V3& base_position_m) {
            return estimate_dict(e.reset(readings_of(t_s, joints_rad, quat_xyzw, left_force_N, right_force_N,
                                                     left_cop_m, right_cop_m), vec(base_position_m)));
          },
          "t_s"_a, "joint_positions_rad"_a, "imu_orientation_quat_xyzw"_a, "left_force_N"_a, "right_force_N"_a,
          "left_cop_m"_a, "right_cop_m"_a, "base_position_m"_a,
          "standing still on both feet, the base link origin at base_position_m: the Estimate's fields")
      .def(
          "update",
          [](StateEstimator& e, double t_s, const Eigen::VectorXd& joints_rad, const Eigen::Vector4d& quat_xyzw,
             const V3& left_force_N, const V3& right_force_N, const std::array<double, 2>& left_cop_m,
             const std::array<double, 2>& right_cop_m) {
            return estimate_dict(e.update(readings_of(t_s, joints_rad, quat_xyzw, left_force_N, right_force_N,
                                                      left_cop_m, right_cop_m)));
          },
          "t_s"_a, "joint_positions_rad"_a, "imu_orientation_quat_xyzw"_a, "left_force_N"_a, "right_force_N"_a,
          "left_cop_m"_a, "right_cop_m"_a, "the estimate for one control period's readings: the Estimate's fields")
      .def_prop_ro("period_s", &StateEstimator::period_s)
      .def_prop_ro("touch_threshold_N", &StateEstimator::touch_threshold_N)
      .def_prop_ro("load_threshold_N", &StateEstimator::load_threshold_N)
      .def_prop_ro("filter_mass_kg", [](const StateEstimator& e) {
        return e.filter() ? nb::cast(e.filter()->mass_kg) : nb::none();
      });
}

void bind_com_filter(nb::module_& m) {
  m.def(
      "pendulum_transition",
      [](double lambda_1ps2, double period_s) {
        const estimator::Transition t = estimator::pendulum_transition(lambda_1ps2, period_s);
        return std::make_pair(Eigen::Matrix2d(t.f), Eigen::Vector2d(t.g));
      },
      "lambda_1ps2"_a, "period_s"_a, "(F 2x2, g 2): state(T) = F state(0) + g u for x'' = lambda x + u");
  nb::class_<ComFilter>(m, "ComFilter", "The CoM Kalman filter of the three axes (com_filter.hpp)")
      .def(
          "__init__",
          [](ComFilter* self, double period_s, double mass_kg, const V3& com_position_m, const V3& com_velocity_mps,
             std::optional<V3> accel_std_mps2, double position_std_m, const std::string& horizontal,
             double disturbance_std_mps2) {
            const estimator::HorizontalModel model = estimator::horizontal_model_of(horizontal);
            new (self) ComFilter(period_s, mass_kg, vec(com_position_m), vec(com_velocity_mps),
                                 accel_std_mps2 ? *accel_std_mps2 : estimator::accel_std_mps2_of(model),
                                 position_std_m, model, disturbance_std_mps2);
          },
          "period_s"_a, "mass_kg"_a, "com_position_m"_a, "com_velocity_mps"_a = V3{0, 0, 0},
          "accel_std_mps2"_a.none() = nb::none(), "position_std_m"_a = estimator::kPositionStdM,
          "horizontal"_a = "force", "disturbance_std_mps2"_a = estimator::kDisturbanceStdMps2)
      .def("predict", [](ComFilter& f, std::optional<V3> cop_m, const V3& force_N) { f.predict(cop_of(cop_m), vec(force_N)); },
           "cop_m"_a.none(), "force_N"_a, "Over one period, with the mean CoP (None: a flight) and ground force")
      .def(
          "predicted_position_m",
          [](const ComFilter& f, std::optional<V3> cop_m, const V3& force_N) {
            return Eigen::Vector3d(f.predicted_position_m(cop_of(cop_m), vec(force_N)));
          },
          "cop_m"_a.none(), "force_N"_a, "Where predict() would put the CoM")
      .def("update", [](ComFilter& f, const V3& com_position_m) { f.update(vec(com_position_m)); },
           "com_position_m"_a, "Fuse a measured CoM position")
      .def_prop_ro("position_m", [](const ComFilter& f) { return Eigen::Vector3d(f.position_m()); })
      .def_prop_ro("velocity_mps", [](const ComFilter& f) { return Eigen::Vector3d(f.velocity_mps()); })
      .def_prop_ro("horizontal", [](const ComFilter& f) { return std::string(horizontal_model_name(f.horizontal())); })
      .def_rw("mass_kg", &ComFilter::mass_kg)
      .def("state", [](const ComFilter& f, int i) { return Eigen::Vector3d(axis_of(f, i).state()); }, "axis"_a,
           "(position, velocity, disturbance) of axis 0, 1 or 2")
      .def("cov", [](const ComFilter& f, int i) { return Eigen::Matrix3d(axis_of(f, i).cov()); }, "axis"_a,
           "the state covariance of axis 0, 1 or 2");
}

}  // namespace
}  // namespace ismpc

void bind_estimator(nb::module_& m) {
  ismpc::bind_com_filter(m);
  ismpc::bind_robot_model(m);
  ismpc::bind_state_estimator(m);
}
