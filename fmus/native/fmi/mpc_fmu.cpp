// mpc.fmu: the two-stage IS-MPC as a native FMI 2.0 co-simulation slave. The same variables as
// the Python table ismpc/fmus/fmi/mpc_io.py (the build checks the two agree) and the same
// behaviour as its pythonfmu adapter had:
//
// One fmi2DoStep(t, delta) is one MPC tick at t (tick count round(t / delta)); the outputs are
// that tick's results, the CoM ones predicted for t + delta. Before the first tick the CoM
// outputs hold the measured CoM inputs. The communication step must equal delta_s. With no plan
// connected (plan_count 0) the MPC stands in place under the CoM; with no measured CoM (a height
// not above 0) it starts from the robot standing. The robots' MPC parameters and standing CoM
// height come from resources/mpc_defaults.json, which the build writes from the robot
// descriptions.
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "ismpc/fmi/json.hpp"
#include "ismpc/fmi/plan_codec.hpp"
#include "ismpc/fmi/slave.hpp"
#include "ismpc/mpc/controller.hpp"

namespace ismpc::fmi {

namespace {

using mpc::MpcParams;

// one parameter per MpcParams field, in the table's order
const std::pair<const char*, Type> kSettings[] = {
    {"mass_kg", Type::real}, {"delta_s", Type::real}, {"control_horizon_s", Type::real},
    {"preview_horizon_s", Type::real}, {"f_min_N", Type::real}, {"zmp_box_x_m", Type::real},
    {"zmp_box_y_m", Type::real}, {"kin_box_x_m", Type::real}, {"kin_box_y_m", Type::real},
    {"lateral_displacement_m", Type::real}, {"alpha_z", Type::real}, {"beta_z", Type::real},
    {"alpha_xy", Type::real}, {"beta_xy", Type::real}, {"kin_sigma", Type::real},
    {"kin_max_step_height_m", Type::real}, {"swing_speed_max_mps", Type::real},
    {"friction_coefficient", Type::real}, {"max_footsteps", Type::integer}, {"solver", Type::string},
    {"gravity_mps2", Type::real}};
const char* kAxes[] = {"x", "y", "z"};

ModelInfo make_info() {
  ModelInfo info{"mpc", "{3d6a0b52-94e7-4c1f-8b2e-7f5c1a9e0d43}", {}};
  auto& v = info.variables;
  auto add = [&](std::string name, Type type, Causality c, double start = 0, std::string text = "") {
    v.push_back({std::move(name), type, c, start, std::move(text)});
  };
  add("robot", Type::string, Causality::parameter, 0, "hrp4");
  for (const auto& [name, type] : kSettings) {
    const std::string n = name;
    add(n, type, Causality::parameter, n == "delta_s" ? 0.0 : type == Type::integer ? 0.0 : -1.0);
  }
  add("footstep_adaptation", Type::boolean, Causality::parameter, 1.0);
  for (const char* a : kAxes) add(std::string("com_") + a + "_m", Type::real, Causality::input);
  for (const char* a : kAxes) add(std::string("com_v") + a + "_mps", Type::real, Causality::input);
  add("use_measured_state", Type::boolean, Causality::input);
  add("use_swing_foot", Type::boolean, Causality::input);
  add("swing_foot_x_m", Type::real, Causality::input);
  add("swing_foot_y_m", Type::real, Causality::input);
  add_plan_variables(v, Causality::input);
  for (const char* a : kAxes) add(std::string("com_ref_") + a + "_m", Type::real, Causality::output);
  for (const char* a : kAxes) add(std::string("com_ref_v") + a + "_mps", Type::real, Causality::output);
  for (const char* a : kAxes) add(std::string("com_ref_a") + a + "_mps2", Type::real, Causality::output);
  for (const char* a : kAxes) add(std::string("zmp_") + a + "_m", Type::real, Causality::output);
  for (const char* n : {"f_z_N", "lambda_1ps2", "com_height_ref_m"}) add(n, Type::real, Causality::output);
  add("phase", Type::integer, Causality::output);
  add("support_side", Type::integer, Causality::output);
  add("phase_time_left_s", Type::real, Causality::output);
  add("next_footstep_index", Type::integer, Causality::output);
  for (const char* n : {"next_footstep_x_m", "next_footstep_y_m", "next_footstep_z_m", "next_footstep_yaw_rad"})
    add(n, Type::real, Causality::output);
  for (int i = 0; i < kPlanSize; ++i)
    for (const char* f : {"x_m", "y_m", "z_m", "yaw_rad"})
      add("footstep[" + std::to_string(i) + "]." + f, Type::real, Causality::output);
  for (const char* n : {"qp_z_status", "qp_xy_status"}) add(n, Type::integer, Causality::output);
  add("fallback_active", Type::boolean, Causality::output);
  for (const char* n : {"fallback_kind", "fallback_count", "tick"}) add(n, Type::integer, Causality::output);
  for (const char* n : {"qp_z_ms", "qp_xy_ms", "tick_ms"}) add(n, Type::real, Causality::output);
  return info;
}

void set_field(MpcParams& p, const std::string& name, const json::Value& v) {
  const std::string where = "mpc." + name;
  std::map<std::string, double*> reals = {
      {"mass_kg", &p.mass_kg}, {"delta_s", &p.delta_s}, {"control_horizon_s", &p.control_horizon_s},
      {"preview_horizon_s", &p.preview_horizon_s}, {"f_min_N", &p.f_min_N},
      {"zmp_box_x_m", &p.zmp_box_x_m}, {"zmp_box_y_m", &p.zmp_box_y_m}, {"kin_box_x_m", &p.kin_box_x_m},
      {"kin_box_y_m", &p.kin_box_y_m}, {"lateral_displacement_m", &p.lateral_displacement_m},
      {"alpha_z", &p.alpha_z}, {"beta_z", &p.beta_z}, {"alpha_xy", &p.alpha_xy}, {"beta_xy", &p.beta_xy},
      {"kin_sigma", &p.kin_sigma}, {"kin_max_step_height_m", &p.kin_max_step_height_m},
      {"swing_speed_max_mps", &p.swing_speed_max_mps}, {"friction_coefficient", &p.friction_coefficient},
      {"gravity_mps2", &p.gravity_mps2}};
  if (auto it = reals.find(name); it != reals.end()) *it->second = v.number(where);
  else if (name == "max_footsteps") p.max_footsteps = static_cast<int>(v.number(where));
  else if (name == "solver") p.solver = v.string(where);
  else if (name == "footstep_adaptation") p.footstep_adaptation = v.boolean(where);
  else throw ConfigError("unknown mpc parameter " + name);
}

class MpcSlave final : public Slave {
 public:
  MpcSlave(std::string name, const fmi2CallbackFunctions* callbacks, bool logging, std::string resources)
      : Slave(std::move(name), callbacks, logging, std::move(resources), model_info()) {
    for (const auto& v : model_info().variables) refs_[v.name] = ref(v.name);
    plan_count_ = refs_.at("plan_count");
    plan0_ = refs_.at("plan[0].x_m");
  }

 protected:
  void initialise(double) override {
    mpc_.reset();
    com_.reset();
    write_initial_outputs();
    mpc_.emplace(mpc_params());
  }

  void step(double t, double h) override {
    const double delta = mpc_->params().delta_s;
    if (std::abs(h - delta) > 1e-9 * delta) {
      char text[160];
      std::snprintf(text, sizeof text, "the communication step %.12g s must equal the MPC sampling time delta_s = %.12g s", h, delta);
      throw ConfigError(text);
    }
    const double tick = std::nearbyint(t / delta);
    if (boolean(r("use_measured_state")) || !com_) com_ = measured_com();
    // the runner's tick time round(k delta, 9) to the bit
    char text[64];
    std::snprintf(text, sizeof text, "%.9f", tick * delta);
    const double t_s = std::strtod(text, nullptr);
    const int count = integer(plan_count_);
    std::vector<double> plan_values(static_cast<std::size_t>(kPlanSize * kPlanFieldCount), 0.0);
    std::optional<Plan> plan;
    int plan_size = count;
    if (count == 0) {  // no plan connected: stand in place
      Footstep f;
      f.x_m = com_->position_m[0];
      f.y_m = com_->position_m[1];
      f.single_support_s = t_s + 2.0 * mpc_->params().preview_horizon_s + 1.0;
      f.com_height_m = com_->position_m[2];
      plan.emplace(std::vector<Footstep>{f});
      encode_footstep(f, plan_values.data());
      plan_size = 1;
    } else {
      plan.emplace(decode_plan(count, values_from(plan0_)));
      std::copy(values_from(plan0_), values_from(plan0_) + plan_values.size(), plan_values.begin());
    }
    double swing[2] = {real(r("swing_foot_x_m")), real(r("swing_foot_y_m"))};
    const mpc::MpcOutput out = mpc_->step(t_s, *com_, *plan, boolean(r("use_swing_foot")) ? swing : nullptr);
    com_ = mpc::ComState{out.com_position_m, out.com_velocity_mps};
    write_outputs(out, plan_values, plan_size);
  }

 private:
  std::size_t r(const std::string& name) const { return refs_.at(name); }

  const json::Value& defaults() {
    if (!defaults_) defaults_ = json::Value::parse(read_resource("mpc_defaults.json"));
    return *defaults_;
  }

  const json::Value& robot_entry() {
    const std::string& robot = string(r("robot"));
    const json::Value* entry = defaults().find(robot);
    if (entry == nullptr) {
      std::string valid;
      for (const auto& [name, _] : defaults().object("mpc_defaults.json")) valid += (valid.empty() ? "" : ", ") + name;
      throw ConfigError("unknown robot '" + robot + "'; valid robots: " + valid);
    }
    return *entry;
  }

  MpcParams mpc_params() {
    MpcParams p;
    for (const auto& [name, value] : robot_entry().find("mpc")->object("mpc_defaults.json")) set_field(p, name, value);
    p.footstep_adaptation = boolean(r("footstep_adaptation"));
    for (const auto& [name, type] : kSettings) {
      const std::string n = name;
      const std::size_t vr = r(n);
      if (type == Type::string) {
        if (!string(vr).empty()) p.solver = string(vr);
      } else if (type == Type::integer) {
        if (integer(vr) >= 1) p.max_footsteps = integer(vr);
      } else if (n == "delta_s" ? real(vr) > 0 : real(vr) >= 0) {
        char text[40];
        std::snprintf(text, sizeof text, "%.17g", real(vr));
        set_field(p, n, json::Value::parse(text));
      }
    }
    p.validate();
    return p;
  }

  mpc::ComState measured_com() {
    const double z = real(r("com_z_m"));
    mpc::ComState c;
    if (!(z > 0.0)) {  // nothing connected: the robot standing, at rest
      c.position_m << real(r("com_x_m")), real(r("com_y_m")), robot_entry().find("com_height_m")->number("com_height_m");
      c.velocity_mps.setZero();
      return c;
    }
    c.position_m << real(r("com_x_m")), real(r("com_y_m")), z;
    c.velocity_mps << real(r("com_vx_mps")), real(r("com_vy_mps")), real(r("com_vz_mps"));
    return c;
  }

  void write_initial_outputs() {
    mpc::ComState c;
    try {
      c = measured_com();
    } catch (const std::exception&) {  // an unknown robot: the initialisation reports it
      c.position_m << real(r("com_x_m")), real(r("com_y_m")), real(r("com_z_m"));
      c.velocity_mps << real(r("com_vx_mps")), real(r("com_vy_mps")), real(r("com_vz_mps"));
    }
    for (int k = 0; k < 3; ++k) {
      set_output(r(std::string("com_ref_") + kAxes[k] + "_m"), c.position_m[k]);
      set_output(r(std::string("com_ref_v") + kAxes[k] + "_mps"), c.velocity_mps[k]);
    }
    set_output(r("com_height_ref_m"), c.position_m[2]);
  }

  static bool solved(const std::string& status) {
    std::istringstream parts(status);
    std::string part;
    while (parts >> part)
      if (part != "PROXQP_SOLVED" && part != "BOXQP_SOLVED" && part != "ACTIVESET_SOLVED" && part != "solved") return false;
    return true;
  }

  void write_outputs(const mpc::MpcOutput& out, const std::vector<double>& plan_values, int count) {
    for (int k = 0; k < 3; ++k) {
      set_output(r(std::string("com_ref_") + kAxes[k] + "_m"), out.com_position_m[k]);
      set_output(r(std::string("com_ref_v") + kAxes[k] + "_mps"), out.com_velocity_mps[k]);
      set_output(r(std::string("com_ref_a") + kAxes[k] + "_mps2"), out.com_acceleration_mps2[k]);
      set_output(r(std::string("zmp_") + kAxes[k] + "_m"), out.zmp_m[k]);
    }
    set_output(r("f_z_N"), out.f_z_N);
    set_output(r("lambda_1ps2"), out.lambda_1ps2);
    set_output(r("com_height_ref_m"), out.com_height_ref_m);
    const std::map<std::string, int> phases = {{"single", 0}, {"double", 1}, {"flight", 2}};
    const std::map<std::string, int> sides = {{"both", 0}, {"left", 1}, {"right", 2}, {"none", 3}};
    set_output(r("phase"), phases.at(out.phase));
    set_output(r("support_side"), sides.at(out.support_side));
    set_output(r("phase_time_left_s"), out.phase_time_left_s);
    set_output(r("next_footstep_index"), out.next_footstep_index);
    // the plan window as given, overwritten where the MPC adapted a footstep
    double feet[kPlanSize][4];
    for (int i = 0; i < kPlanSize; ++i)
      for (int k = 0; k < 4; ++k) feet[i][k] = plan_values[static_cast<std::size_t>(i * kPlanFieldCount + k)];
    for (Eigen::Index n = 0; n < out.footstep_indices.size(); ++n) {
      const int j = out.footstep_indices[n];
      if (j < count)
        for (int k = 0; k < 4; ++k) feet[j][k] = out.footsteps_m(n, k);
    }
    for (int i = 0; i < kPlanSize; ++i) {
      const std::string at = "footstep[" + std::to_string(i) + "].";
      set_output(r(at + "x_m"), feet[i][0]);
      set_output(r(at + "y_m"), feet[i][1]);
      set_output(r(at + "z_m"), feet[i][2]);
      set_output(r(at + "yaw_rad"), feet[i][3]);
    }
    double nxt[4];
    bool found = false;
    for (Eigen::Index n = 0; n < out.footstep_indices.size() && !found; ++n)
      if (out.footstep_indices[n] == out.next_footstep_index) {
        for (int k = 0; k < 4; ++k) nxt[k] = out.footsteps_m(n, k);
        found = true;
      }
    if (!found) {  // the next footstep lies beyond the window: the last one stands
      const int j = std::min(out.next_footstep_index, count - 1);
      for (int k = 0; k < 4; ++k) nxt[k] = feet[j][k];
    }
    for (int k = 0; k < 4; ++k) {
      static const char* names[] = {"next_footstep_x_m", "next_footstep_y_m", "next_footstep_z_m", "next_footstep_yaw_rad"};
      set_output(r(names[k]), nxt[k]);
    }
    const std::map<std::string, int> fallbacks = {{"", 0}, {"relaxed_stability", 1}, {"shifted_previous", 2}};
    set_output(r("qp_z_status"), solved(out.qp_z_status) ? 0 : 1);
    set_output(r("qp_xy_status"), solved(out.qp_xy_status) ? 0 : 1);
    set_output(r("fallback_active"), out.fallback.empty() ? 0 : 1);
    set_output(r("fallback_kind"), fallbacks.count(out.fallback) ? fallbacks.at(out.fallback) : 2);
    set_output(r("fallback_count"), mpc_->fallbacks());
    set_output(r("tick"), mpc_->ticks());
    set_output(r("qp_z_ms"), out.qp_z_ms);
    set_output(r("qp_xy_ms"), out.qp_xy_ms);
    set_output(r("tick_ms"), out.tick_ms);
  }

  std::map<std::string, std::size_t> refs_;
  std::size_t plan_count_ = 0, plan0_ = 0;
  std::optional<json::Value> defaults_;
  std::optional<mpc::IsMpc> mpc_;
  std::optional<mpc::ComState> com_;
};

}  // namespace

const ModelInfo& model_info() {
  static const ModelInfo info = make_info();
  return info;
}

std::unique_ptr<Slave> make_slave(std::string instance_name, const fmi2CallbackFunctions* callbacks,
                                  bool logging_on, std::string resources_dir) {
  return std::make_unique<MpcSlave>(std::move(instance_name), callbacks, logging_on, std::move(resources_dir));
}

}  // namespace ismpc::fmi
