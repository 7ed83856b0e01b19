// Bindings of the kinematic controller core (ismpc/kinematics/controller.hpp) for
// ismpc.fmus.kinematics.native_core.
//
// The robot crosses as model_description()'s (joints, frames), the joint limits, the initial
// posture by name and the frame names; the settings as a dict of KinematicParams' fields by name
// (native_core.native_params: the same dict the kinematics FMU stores as JSON), nested dicts for
// the optional parts (None: absent). Sole poses cross as (x_m, y_m, z_m, yaw_rad, slope_rad),
// the plan as the planner submodule's Plan, the phase as (phase, support, time_left_s) with the
// FMI codes of types.hpp, the feedback as (com_position_m, cop_m, zmp_ref_m, com_ref_position_m,
// sole_yaw_rad, sole_position_m (2 x 2), base_pitch_rad); an output as (q, v, errors as
// TaskErrors' fields, left sole, right sole, left_on_ground, right_on_ground, ik_iterations,
// phase_agrees). plan_swing and SwingTrajectory give the swing module alone, for its tests.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <type_traits>

#include "ismpc/kinematics/clearance.hpp"
#include "ismpc/kinematics/controller.hpp"
#include "ismpc/kinematics/swing.hpp"
#include "robot_description.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ismpc {
namespace {

using namespace kinematics;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

using PoseT = std::tuple<double, double, double, double, double>;
using PhaseT = std::tuple<int, int, double>;
using FeedbackT = std::tuple<Vector3d, Vector3d, Vector3d, Vector3d, std::array<double, 2>, Eigen::Matrix2d, double>;

// The fields of one dict; done() reports a key that is not a field as a ConfigError.
class Fields {
 public:
  Fields(nb::handle d, std::string where) : d_(nb::borrow<nb::dict>(d)), where_(std::move(where)) {}
  void done() const {
    for (auto [key, value] : d_) {
      const std::string name = nb::cast<std::string>(key);
      if (!used_.count(name)) throw ConfigError(where_ + ": unknown setting '" + name + "'");
    }
  }
  bool has(const char* key) {
    used_.insert(key);
    return d_.contains(key) && !d_[key].is_none();
  }
  nb::handle at(const char* key) { return d_[key]; }
  template <class T>
  void read(const char* key, T& field) {
    if (has(key)) field = nb::cast<T>(d_[key]);
  }
  template <class T>
  void read(const char* key, std::optional<T>& field) {
    if (has(key)) field = nb::cast<T>(d_[key]);
  }

 private:
  nb::dict d_;
  std::string where_;
  std::set<std::string> used_;
};

// A patch or a ramp of the terrain: its rectangle, its height (and a ramp's slope).
template <class Box>
Box box_of(nb::handle h, const char* where) {
  Fields g(h, where);
  Box box{};
  if (g.has("x_m")) box.x_m = nb::cast<Interval>(g.at("x_m"));
  if (g.has("y_m")) box.y_m = nb::cast<Interval>(g.at("y_m"));
  g.read("z_m", box.z_m);
  if constexpr (std::is_same_v<Box, Ramp>) g.read("slope_deg", box.slope_deg);
  g.done();
  return box;
}

Terrain terrain_of(nb::handle h) {
  Terrain t;
  Fields f(h, "clearance.terrain");
  if (f.has("patches"))
    for (nb::handle p : f.at("patches")) t.patches.push_back(box_of<Patch>(p, "clearance.terrain.patches"));
  if (f.has("ramps"))
    for (nb::handle r : f.at("ramps")) t.ramps.push_back(box_of<Ramp>(r, "clearance.terrain.ramps"));
  f.has("overhangs");  // not ground: a swing's clearance ignores them
  f.done();
  return t;
}

// An optional part of the settings: its dict's fields read into a T by read_fields (None: absent).
template <class T, class ReadFields>
void read_part(Fields& f, const char* key, std::optional<T>& part, ReadFields read_fields) {
  if (!f.has(key)) return;
  Fields fields(f.at(key), key);
  T value{};
  read_fields(fields, value);
  fields.done();
  part = value;
}

void read_clearance(Fields& c, SoleClearanceParams& s) {
  if (c.has("terrain")) s.terrain = terrain_of(c.at("terrain"));
  c.read("foot_length_m", s.foot_length_m), c.read("foot_width_m", s.foot_width_m), c.read("margin_m", s.margin_m);
}

KinematicParams params_of(const nb::dict& d) {
  KinematicParams p;
  Fields f(d, "kinematic params");
  f.read("delta_s", p.delta_s);
  f.read("swing_height_m", p.swing_height_m);
  std::optional<IkWeights> weights;
  read_part(f, "weights", weights, [](Fields& w, IkWeights& k) {
    w.read("com", k.com), w.read("foot_position", k.foot_position), w.read("foot_rotation", k.foot_rotation);
    w.read("torso", k.torso), w.read("waist", k.waist), w.read("posture", k.posture);
    w.read("damping", k.damping), w.read("error_damping", k.error_damping), w.read("max_step_rad", k.max_step_rad);
  });
  if (weights) p.weights = *weights;
  f.read("iterations_per_tick", p.iterations_per_tick);
  f.read("tolerance_m", p.tolerance_m);
  f.read("waist_frame", p.waist_frame);
  read_part(f, "clearance", p.clearance, read_clearance);
  f.read("toe_off_foot_length_m", p.toe_off_foot_length_m);
  read_part(f, "crouch_lean", p.crouch_lean, [](Fields& c, CrouchLean& lean) {
    c.read("start_m", lean.start_m), c.read("full_m", lean.full_m), c.read("max_rad", lean.max_rad);
  });
  f.read("crouch_heel_lift_below_m", p.crouch_heel_lift_below_m);
  read_part(f, "arm_swing", p.arm_swing, [](Fields& c, ArmSwing& arms) {
    c.read("left_joint", arms.left_joint), c.read("right_joint", arms.right_joint);
    c.read("gain_radpm", arms.gain_radpm), c.read("max_rate_radps", arms.max_rate_radps);
  });
  read_part(f, "stabiliser", p.stabiliser, [](Fields& c, RunStabiliser& s) {
    c.read("zmp_gain_per_s", s.zmp_gain_per_s), c.read("leak_s", s.leak_s), c.read("max_offset_m", s.max_offset_m);
  });
  f.read("heading_time_constant_s", p.heading_time_constant_s);
  f.read("flight_attitude_gain", p.flight_attitude_gain);
  f.done();
  return p;
}

FootPose pose_in(const PoseT& t) {
  const auto& [x, y, z, yaw, slope] = t;
  return FootPose{x, y, z, yaw, slope};
}

PoseT pose_out(const FootPose& p) { return {p.x_m, p.y_m, p.z_m, p.yaw_rad, p.slope_rad}; }

std::optional<FootPose> optional_pose(const std::optional<PoseT>& t) {
  return t ? std::optional<FootPose>(pose_in(*t)) : std::nullopt;
}

nb::tuple output_tuple(const ControllerOutput& o) {
  const TaskErrors& e = o.errors;
  return nb::make_tuple(o.q, o.v,
                        nb::make_tuple(e.com_m, e.left_sole_m, e.left_sole_rad, e.right_sole_m, e.right_sole_rad,
                                       e.torso_rad, e.posture_rad, e.waist_rad),
                        pose_out(o.left_sole), pose_out(o.right_sole), o.left_on_ground, o.right_on_ground,
                        o.ik_iterations, o.phase_agrees);
}

std::optional<SupportFeedback> feedback_in(const std::optional<FeedbackT>& t) {
  if (!t) return std::nullopt;
  SupportFeedback f;
  Eigen::Matrix2d soles;
  std::tie(f.com_position_m, f.cop_m, f.zmp_ref_m, f.com_ref_position_m, f.sole_yaw_rad, soles, f.base_pitch_rad) = *t;
  f.sole_position_m = {soles.row(0).transpose(), soles.row(1).transpose()};
  return f;
}

std::optional<PhaseInfo> phase_in(const std::optional<PhaseT>& t) {
  if (!t) return std::nullopt;
  const auto& [phase, support, time_left_s] = *t;
  if (phase < 0 || phase > 2 || support < 0 || support > 3)
    throw PlanError("phase " + std::to_string(phase) + " or support " + std::to_string(support) +
                    " is not an FMI code (phase 0-2, support 0-3)");
  return PhaseInfo{static_cast<GaitPhase>(phase), static_cast<Support>(support), time_left_s};
}

// A swing trajectory with the clearance it refers to (tests of the swing module).
struct Swing {
  std::shared_ptr<const SoleClearance> clearance;
  SwingTrajectory trajectory;
};

void bind_swing(nb::module_& m) {
  nb::class_<Swing>(m, "SwingTrajectory", "A swing foot trajectory (swing.hpp)")
      .def("sample",
           [](const Swing& s, double t_s) {
             const SwingSample x = s.trajectory.sample(t_s);
             return nb::make_tuple(pose_out(x.pose), Eigen::VectorXd(x.velocity), Eigen::VectorXd(x.acceleration));
           },
           "t_s"_a, "(pose, velocity, acceleration) at t_s, over (x, y, z, yaw, slope)")
      .def("retarget",
           [](const Swing& s, double t_s, const PoseT& target, std::optional<double> touchdown_s) {
             return Swing{s.clearance, retarget_swing(s.trajectory, t_s, pose_in(target), touchdown_s)};
           },
           "t_s"_a, "target"_a, "touchdown_s"_a.none() = nb::none())
      .def_prop_ro("apex_s", [](const Swing& s) { return s.trajectory.apex_s; })
      .def_prop_ro("touchdown_s", [](const Swing& s) { return s.trajectory.touchdown_s; })
      .def_prop_ro("apex_z_m", [](const Swing& s) { return s.trajectory.apex_z_m; })
      .def_prop_ro("move_window",
                   [](const Swing& s) { return std::make_pair(s.trajectory.move_start_s, s.trajectory.move_end_s); });
  m.def(
      "plan_swing",
      [](const PoseT& liftoff, const PoseT& target, double liftoff_s, double touchdown_s, double apex_height_m,
         std::optional<nb::dict> clearance, double liftoff_velocity_z_mps, double landing_velocity_z_mps,
         double toe_down_rad) {
        Swing s;
        if (clearance) {
          Fields c(*clearance, "clearance");
          SoleClearanceParams params;
          read_clearance(c, params);
          c.done();
          s.clearance = std::make_shared<const SoleClearance>(params);
        }
        s.trajectory = plan_swing(pose_in(liftoff), pose_in(target), liftoff_s, touchdown_s, apex_height_m,
                                  s.clearance.get(), liftoff_velocity_z_mps, landing_velocity_z_mps, toe_down_rad);
        return s;
      },
      "liftoff"_a, "target"_a, "liftoff_s"_a, "touchdown_s"_a, "apex_height_m"_a, "clearance"_a.none() = nb::none(),
      "liftoff_velocity_z_mps"_a = 0.0, "landing_velocity_z_mps"_a = 0.0, "toe_down_rad"_a = 0.0,
      "a swing (swing.hpp's plan_swing); clearance: native_params' clearance dict, None: level ground");
}

}  // namespace
}  // namespace ismpc

void bind_kinematic_controller(nb::module_& m) {
  using namespace ismpc;
  bind_swing(m);
  nb::class_<KinematicController>(m, "KinematicController", "The kinematic controller (controller.hpp)")
      .def("__init__",
           [](KinematicController* self, const std::vector<JointT>& joints, const std::vector<FrameT>& frames,
              const VectorXd& lower_rad, const VectorXd& upper_rad,
              const std::map<std::string, double>& initial_posture_rad, const std::string& left,
              const std::string& right, const std::string& torso, const nb::dict& params) {
             KinematicRobot robot{description_of(joints, frames), lower_rad, upper_rad, initial_posture_rad,
                                  left, right, torso};
             new (self) KinematicController(robot, params_of(params));
           },
           "joints"_a, "frames"_a, "lower_rad"_a, "upper_rad"_a, "initial_posture_rad"_a, "left_sole_frame"_a,
           "right_sole_frame"_a, "torso_frame"_a, "params"_a,
           "model_description()'s (joints, frames), the actuated joints' limits, the posture by name, the "
           "task frames, KinematicParams' fields by name")
      .def_prop_ro("joint_names", &KinematicController::joint_names)
      .def_prop_ro("delta_s", &KinematicController::delta_s)
      .def("posture_vector", &KinematicController::posture_vector, "joint_positions_rad"_a)
      .def("standing_feet",
           [](KinematicController& c, std::optional<VectorXd> posture_rad) {
             const auto [left, right] = c.standing_feet(posture_rad);
             return std::make_pair(pose_out(left), pose_out(right));
           },
           "posture_rad"_a.none() = nb::none())
      .def("reset",
           [](KinematicController& c, std::optional<PoseT> left, std::optional<PoseT> right,
              std::optional<VectorXd> joints, std::optional<Matrix3d> base_rotation,
              std::optional<Vector3d> base_translation_m, std::optional<Vector3d> com_m, double t_s,
              int max_iterations) {
             ResetOptions r;
             r.left_sole = optional_pose(left);
             r.right_sole = optional_pose(right);
             r.joint_positions_rad = joints;
             if (base_rotation && base_translation_m) r.base_in_world = Pose{*base_rotation, *base_translation_m};
             r.com_position_m = com_m;
             r.t_s = t_s;
             r.max_iterations = max_iterations;
             return output_tuple(c.reset(r));
           },
           "left_sole"_a.none(), "right_sole"_a.none(), "joint_positions_rad"_a.none(), "base_rotation"_a.none(),
           "base_translation_m"_a.none(), "com_position_m"_a.none(), "t_s"_a, "max_iterations"_a)
      .def("step",
           [](KinematicController& c, double t_s, const Vector3d& com_m, const Vector3d& com_mps, const Plan& plan,
              std::optional<PoseT> next_footstep, std::optional<PhaseT> phase, std::optional<FeedbackT> feedback) {
             return output_tuple(
                 c.step(t_s, com_m, com_mps, plan, optional_pose(next_footstep), phase_in(phase), feedback_in(feedback)));
           },
           "t_s"_a, "com_ref_position_m"_a, "com_ref_velocity_mps"_a, "plan"_a, "next_footstep"_a.none(),
           "phase"_a.none(), "feedback"_a.none());
}
