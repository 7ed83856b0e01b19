// kinematics.fmu: the kinematic controller (swing feet and whole-body IK) as a native FMI 2.0
// co-simulation slave. The same variables as the Python table ismpc/fmus/fmi/kinematics_io.py
// (the build checks the two agree) and the same behaviour as its Python adapter had:
//
// The initialisation builds the controller of the parameters and resets it standing on the
// start sole poses (use_start_pose: start_*_sole_*, CoM at start_com_*) or on the posture's own
// standing feet moved to start_x_m, start_y_m, start_yaw_rad, and outputs that posture.
// do_step(t, h) computes the joint targets for t + h, the time of the MPC's CoM prediction
// (com_ref_* inputs), from the plan window and the MPC's adapted next footstep; with no plan
// connected (plan_count 0) it holds the targets it has (standing, after the initialisation). The
// communication step must equal the control period. The robots' kinematic trees, joint limits,
// initial postures, frames and controller settings come from resources/kinematics_robots.json,
// which the build writes from the robot descriptions; terrain is JSON text (empty: no riser
// clearance, feet flat before a step down).
#include <cmath>
#include <tuple>
#include <optional>
#include <string>
#include <vector>

#include "ismpc/fmi/json.hpp"
#include "ismpc/fmi/plan_codec.hpp"
#include "ismpc/fmi/robot_json.hpp"
#include "ismpc/fmi/slave.hpp"
#include "ismpc/fmi/terrain_text.hpp"
#include "ismpc/kinematics/controller.hpp"

namespace ismpc::fmi {

namespace {

using namespace ismpc::kinematics;

constexpr int kJoints = 24;  // q[i], qd[i]: room for the robot with the most joints
const char* const kAxes[] = {"x", "y", "z"};
const char* const kSides[] = {"left", "right"};
const char* const kPoseFields[] = {"x_m", "y_m", "z_m", "yaw_rad", "slope_rad"};
const char* const kNextFields[] = {"x_m", "y_m", "z_m", "yaw_rad"};
constexpr int kSlopeField = 15;  // plan[i].slope_rad in kPlanFields

ModelInfo make_info() {
  ModelInfo info{"kinematics", "{c41e7a90-2f5d-4b83-a6e1-9d0b7c35f812}", {}};
  auto& v = info.variables;
  auto add = [&](std::string name, Type type, Causality c, double start = 0, std::string text = "") {
    v.push_back({std::move(name), type, c, start, std::move(text)});
  };
  const auto per = [&](const std::string& prefix, const char* const* names, int n, const std::string& suffix,
                       Type type, Causality c) {
    for (int k = 0; k < n; ++k) add(prefix + names[k] + suffix, type, c);
  };
  add("robot", Type::string, Causality::parameter, 0, "hrp4");
  add("delta_s", Type::real, Causality::parameter);
  add("swing_height_m", Type::real, Causality::parameter, 0.08);
  add("iterations_per_tick", Type::integer, Causality::parameter, 4);
  add("flight_attitude_gain", Type::real, Causality::parameter);
  add("terrain", Type::string, Causality::parameter);
  for (const char* n : {"start_x_m", "start_y_m", "start_yaw_rad"}) add(n, Type::real, Causality::parameter);
  add("use_start_pose", Type::boolean, Causality::parameter);
  for (const char* s : kSides) per(std::string("start_") + s + "_sole_", kPoseFields, 5, "", Type::real, Causality::parameter);
  per("start_com_", kAxes, 3, "_m", Type::real, Causality::parameter);

  per("com_ref_", kAxes, 3, "_m", Type::real, Causality::input);
  per("com_ref_v", kAxes, 3, "_mps", Type::real, Causality::input);
  add("use_next_footstep", Type::boolean, Causality::input, 1);
  add("next_footstep_index", Type::integer, Causality::input, 1);
  per("next_footstep_", kNextFields, 4, "", Type::real, Causality::input);
  add("phase", Type::integer, Causality::input, 1);
  add("support_side", Type::integer, Causality::input);
  add("phase_time_left_s", Type::real, Causality::input);
  per("zmp_", kAxes, 2, "_m", Type::real, Causality::input);
  add("use_support_feedback", Type::boolean, Causality::input);
  per("measured_com_", kAxes, 2, "_m", Type::real, Causality::input);
  per("measured_cop_", kAxes, 2, "_m", Type::real, Causality::input);
  for (const char* s : kSides) add(std::string("measured_") + s + "_sole_yaw_rad", Type::real, Causality::input);
  for (const char* s : kSides) per(std::string("measured_") + s + "_sole_", kAxes, 2, "_m", Type::real, Causality::input);
  add("measured_base_pitch_rad", Type::real, Causality::input);
  add_plan_variables(v, Causality::input);

  add("joint_count", Type::integer, Causality::output);
  for (const char* q : {"q", "qd"})
    for (int i = 0; i < kJoints; ++i) add(std::string(q) + "[" + std::to_string(i) + "]", Type::real, Causality::output);
  for (const char* s : kSides) per(std::string(s) + "_sole_", kAxes, 3, "_m", Type::real, Causality::output);
  for (const char* s : kSides) add(std::string(s) + "_on_ground", Type::boolean, Causality::output);
  for (const char* n : {"com_error_m", "foot_error_m", "rotation_error_rad"}) add(n, Type::real, Causality::output);
  add("ik_iterations", Type::integer, Causality::output);
  add("phase_agrees", Type::boolean, Causality::output);
  return info;
}

// ---- the resource's controller settings (the fields of params.hpp by name) ---------------

const json::Value* optional_member(const json::Value& v, const std::string& key) {
  const json::Value* m = v.find(key);
  return m == nullptr || m->is_null() ? nullptr : m;
}

double number(const json::Value& v, const std::string& key, const std::string& where) {
  return member(v, key, where).number(where + "." + key);
}

IkWeights weights_of(const json::Value& v, const std::string& where) {
  IkWeights w;
  double* fields[] = {&w.com, &w.foot_position, &w.foot_rotation, &w.torso, &w.waist,
                      &w.posture, &w.damping, &w.error_damping, &w.max_step_rad};
  const char* names[] = {"com", "foot_position", "foot_rotation", "torso", "waist",
                         "posture", "damping", "error_damping", "max_step_rad"};
  for (int k = 0; k < 9; ++k) *fields[k] = number(v, names[k], where);
  return w;
}

// The robot's default settings; the FMU's parameters override some of them afterwards.
KinematicParams params_of(const json::Value& v, const std::string& where) {
  KinematicParams p;
  p.delta_s = number(v, "delta_s", where);
  p.swing_height_m = number(v, "swing_height_m", where);
  p.weights = weights_of(member(v, "weights", where), where + ".weights");
  p.iterations_per_tick = static_cast<int>(number(v, "iterations_per_tick", where));
  p.tolerance_m = number(v, "tolerance_m", where);
  if (const auto* m = optional_member(v, "waist_frame")) p.waist_frame = m->string(where + ".waist_frame");
  for (const char* key : {"toe_off_foot_length_m", "crouch_heel_lift_below_m", "heading_time_constant_s"}) {
    const auto* m = optional_member(v, key);
    if (m == nullptr) continue;
    const double x = m->number(where + "." + key);
    if (std::string(key) == "toe_off_foot_length_m") p.toe_off_foot_length_m = x;
    else if (std::string(key) == "crouch_heel_lift_below_m") p.crouch_heel_lift_below_m = x;
    else p.heading_time_constant_s = x;
  }
  if (const auto* m = optional_member(v, "crouch_lean")) {
    const std::string at = where + ".crouch_lean";
    p.crouch_lean = CrouchLean{number(*m, "start_m", at), number(*m, "full_m", at), number(*m, "max_rad", at)};
  }
  if (const auto* m = optional_member(v, "arm_swing")) {
    const std::string at = where + ".arm_swing";
    p.arm_swing = ArmSwing{member(*m, "left_joint", at).string(at), member(*m, "right_joint", at).string(at),
                           number(*m, "gain_radpm", at), number(*m, "max_rate_radps", at)};
  }
  if (const auto* m = optional_member(v, "stabiliser")) {
    const std::string at = where + ".stabiliser";
    p.stabiliser = RunStabiliser{number(*m, "zmp_gain_per_s", at), number(*m, "leak_s", at),
                                 number(*m, "max_offset_m", at)};
  }
  p.flight_attitude_gain = number(v, "flight_attitude_gain", where);
  return p;
}

class KinematicsSlave final : public Slave {
 public:
  KinematicsSlave(std::string name, const fmi2CallbackFunctions* callbacks, bool logging, std::string resources)
      : Slave(std::move(name), callbacks, logging, std::move(resources), model_info()) {
    plan_count_ = ref("plan_count");
    plan0_ = ref("plan[0].x_m");
    q0_ = ref("q[0]");
    qd0_ = ref("qd[0]");
  }

 protected:
  void initialise(double start_s) override {
    controller_.reset();
    controller_.emplace(make_controller());
    ResetOptions start;
    std::tie(start.left_sole, start.right_sole) = start_soles();
    if (boolean(ref("use_start_pose"))) start.com_position_m = vector3("start_com_", "_m");
    start.t_s = start_s;
    write_outputs(controller_->reset(start));
  }

  void step(double t, double h) override {
    const double delta = controller_->delta_s();
    if (auto e = communication_step_error(h, delta, "the control period delta_s")) throw ConfigError(*e);
    const int count = integer(plan_count_);
    if (count == 0) return;  // no plan connected: hold the posture (standing, after the initialisation)
    const Plan plan = decode_plan(count, values_from(plan0_));
    // the time the in-process plant gives the controller, round(t + delta, 9), to the bit
    const double t_s = rounded_time_s((std::nearbyint(t / delta) + 1.0) * delta);
    const Eigen::Vector3d com_m = vector3("com_ref_", "_m"), com_mps = vector3("com_ref_v", "_mps");
    write_outputs(controller_->step(t_s, com_m, com_mps, plan, next_footstep(), phase_info(),
                                    support_feedback(com_m, com_mps, delta)));
  }

 private:
  Eigen::Vector3d vector3(const std::string& prefix, const std::string& suffix) const {
    return {real(ref(prefix + "x" + suffix)), real(ref(prefix + "y" + suffix)), real(ref(prefix + "z" + suffix))};
  }

  KinematicController make_controller() {
    const json::Value robots = json::Value::parse(read_resource("kinematics_robots.json"));
    const std::string& name = string(ref("robot"));
    const json::Value& entry = robot_entry(robots, name, "kinematics_robots.json");
    const std::string where = "kinematics_robots.json " + name;
    KinematicRobot robot;
    robot.model = model_of(entry, where);
    robot.lower_rad = vector_of(member(entry, "lower_rad", where), where + ".lower_rad");
    robot.upper_rad = vector_of(member(entry, "upper_rad", where), where + ".upper_rad");
    for (const auto& [joint, value] : member(entry, "initial_posture_rad", where).object(where))
      robot.initial_posture_rad[joint] = value.number(where + ".initial_posture_rad." + joint);
    robot.left_sole_frame = member(entry, "left_sole_frame", where).string(where);
    robot.right_sole_frame = member(entry, "right_sole_frame", where).string(where);
    robot.torso_frame = member(entry, "torso_frame", where).string(where);

    KinematicParams p = params_of(member(entry, "params", where), where + ".params");
    if (real(ref("delta_s")) > 0) p.delta_s = real(ref("delta_s"));
    p.swing_height_m = real(ref("swing_height_m"));
    p.iterations_per_tick = integer(ref("iterations_per_tick"));
    p.flight_attitude_gain = real(ref("flight_attitude_gain"));
    const std::string& terrain = string(ref("terrain"));
    if (terrain.find_first_not_of(" \t\r\n") != std::string::npos) {
      // with the terrain: swing feet pass its risers, the rear foot lifts its heel before a step down
      SoleClearanceParams clearance;
      clearance.terrain = terrain_from_json(terrain);
      clearance.foot_length_m = number(entry, "foot_length_m", where);
      clearance.foot_width_m = number(entry, "foot_width_m", where);
      p.clearance = clearance;
      p.toe_off_foot_length_m = clearance.foot_length_m;
    }
    KinematicController controller(robot, p);
    // q[i] follows the robot's URDF joint order, the controller the IK's
    const auto& ik_joints = controller.joint_names();
    output_joint_.clear();
    for (const json::Value& j : member(entry, "joint_names", where).array(where + ".joint_names")) {
      const std::string& joint = j.string(where + ".joint_names");
      std::size_t k = 0;
      while (k < ik_joints.size() && ik_joints[k] != joint) ++k;
      if (k == ik_joints.size()) throw ConfigError(where + ": joint " + joint + " is not in the model");
      output_joint_.push_back(static_cast<Eigen::Index>(k));
    }
    if (output_joint_.size() > static_cast<std::size_t>(kJoints))
      throw ConfigError(where + ": more joints than q[0.." + std::to_string(kJoints - 1) + "]");
    return controller;
  }

  std::pair<FootPose, FootPose> start_soles() {
    if (boolean(ref("use_start_pose"))) {
      FootPose sole[2];
      for (int side = 0; side < 2; ++side) {
        double* fields[] = {&sole[side].x_m, &sole[side].y_m, &sole[side].z_m, &sole[side].yaw_rad,
                            &sole[side].slope_rad};
        for (int k = 0; k < 5; ++k)
          *fields[k] = real(ref(std::string("start_") + kSides[side] + "_sole_" + kPoseFields[k]));
      }
      return {sole[0], sole[1]};
    }
    const double yaw = real(ref("start_yaw_rad")), x0 = real(ref("start_x_m")), y0 = real(ref("start_y_m"));
    const double c = std::cos(yaw), s = std::sin(yaw);
    auto moved = [&](const FootPose& f) {
      return FootPose{x0 + c * f.x_m - s * f.y_m, y0 + s * f.x_m + c * f.y_m, f.z_m, f.yaw_rad + yaw, f.slope_rad};
    };
    const auto [left, right] = controller_->standing_feet();
    return {moved(left), moved(right)};
  }

  std::optional<FootPose> next_footstep() const {
    if (!boolean(ref("use_next_footstep"))) return std::nullopt;
    const int j = std::min(std::max(integer(ref("next_footstep_index")), 0), kPlanSize - 1);
    return FootPose{real(ref("next_footstep_x_m")), real(ref("next_footstep_y_m")), real(ref("next_footstep_z_m")),
                    real(ref("next_footstep_yaw_rad")), values_from(plan0_)[j * kPlanFieldCount + kSlopeField]};
  }

  PhaseInfo phase_info() const {
    const int phase = ((integer(ref("phase")) % 3) + 3) % 3, side = ((integer(ref("support_side")) % 4) + 4) % 4;
    return PhaseInfo{static_cast<GaitPhase>(phase), static_cast<Support>(side), real(ref("phase_time_left_s"))};
  }

  // The plant's measurement and the MPC's ZMP and CoM at t (its reference at t + delta less
  // delta times its velocity), for the running stabiliser and the heading correction.
  std::optional<SupportFeedback> support_feedback(const Eigen::Vector3d& com_m, const Eigen::Vector3d& com_mps,
                                                  double delta) const {
    if (!boolean(ref("use_support_feedback"))) return std::nullopt;
    auto xy0 = [&](const std::string& prefix) {
      return Eigen::Vector3d(real(ref(prefix + "x_m")), real(ref(prefix + "y_m")), 0.0);
    };
    SupportFeedback f;
    f.com_position_m = xy0("measured_com_");
    f.cop_m = xy0("measured_cop_");
    f.zmp_ref_m = xy0("zmp_");
    f.com_ref_position_m = com_m - delta * com_mps;
    for (int side = 0; side < 2; ++side) {
      const std::string prefix = std::string("measured_") + kSides[side] + "_sole_";
      f.sole_yaw_rad[static_cast<std::size_t>(side)] = real(ref(prefix + "yaw_rad"));
      f.sole_position_m[static_cast<std::size_t>(side)] = {real(ref(prefix + "x_m")), real(ref(prefix + "y_m"))};
    }
    f.base_pitch_rad = real(ref("measured_base_pitch_rad"));
    return f;
  }

  void write_outputs(const ControllerOutput& out) {
    set_output(ref("joint_count"), static_cast<double>(output_joint_.size()));
    for (std::size_t i = 0; i < static_cast<std::size_t>(kJoints); ++i) {
      const bool valid = i < output_joint_.size();
      set_output(q0_ + i, valid ? out.joint_positions_rad[output_joint_[i]] : 0.0);
      set_output(qd0_ + i, valid ? out.joint_velocities_radps[output_joint_[i]] : 0.0);
    }
    const FootPose* soles[] = {&out.left_sole, &out.right_sole};
    for (int side = 0; side < 2; ++side) {
      const std::string prefix = std::string(kSides[side]) + "_sole_";
      set_output(ref(prefix + "x_m"), soles[side]->x_m);
      set_output(ref(prefix + "y_m"), soles[side]->y_m);
      set_output(ref(prefix + "z_m"), soles[side]->z_m);
    }
    set_output(ref("left_on_ground"), out.left_on_ground ? 1.0 : 0.0);
    set_output(ref("right_on_ground"), out.right_on_ground ? 1.0 : 0.0);
    set_output(ref("com_error_m"), out.errors.com_m);
    set_output(ref("foot_error_m"), std::max(out.errors.left_sole_m, out.errors.right_sole_m));
    set_output(ref("rotation_error_rad"), out.errors.max_rotation_rad());
    set_output(ref("ik_iterations"), out.ik_iterations);
    set_output(ref("phase_agrees"), out.phase_agrees ? 1.0 : 0.0);
  }

  std::size_t plan_count_ = 0, plan0_ = 0, q0_ = 0, qd0_ = 0;
  std::vector<Eigen::Index> output_joint_;  // q[i]'s index in the controller's joint vectors
  std::optional<KinematicController> controller_;
};

}  // namespace

ISMPC_FMU(KinematicsSlave, make_info);

}  // namespace ismpc::fmi
