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
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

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
    {"friction_coefficient", Type::real}, {"swing_zmp_gain_m_per_mps2", Type::real},
    {"max_footsteps", Type::integer}, {"solver", Type::string},
    {"gravity_mps2", Type::real}};
const char* const kAxes[] = {"x", "y", "z"};
// the fields of footstep[i].<field> and next_footstep_<field>
const char* const kFootFields[] = {"x_m", "y_m", "z_m", "yaw_rad"};
// the codes of the phase, support_side and fallback_kind outputs: their index here
const char* const kPhases[] = {"single", "double", "flight"};
const char* const kSides[] = {"both", "left", "right", "none"};
const char* const kFallbacks[] = {"", "relaxed_stability", "shifted_previous"};

// The index of name in names; -1 when it is not there.
template <std::size_t N>
int index_of(const std::string& name, const char* const (&names)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) return static_cast<int>(i);
  return -1;
}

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
  for (const char* f : kFootFields) add(std::string("next_footstep_") + f, Type::real, Causality::output);
  for (int i = 0; i < kPlanSize; ++i)
    for (const char* f : kFootFields) add("footstep[" + std::to_string(i) + "]." + f, Type::real, Causality::output);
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
      {"swing_zmp_gain_m_per_mps2", &p.swing_zmp_gain_m_per_mps2}, {"gravity_mps2", &p.gravity_mps2}};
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
    robot_ = ref("robot");
    for (std::size_t k = 0; k < std::size(kSettings); ++k) settings_[k] = ref(kSettings[k].first);
    footstep_adaptation_ = ref("footstep_adaptation");
    for (int k = 0; k < 3; ++k) {
      const std::string a = kAxes[k];
      com_in_[k] = ref("com_" + a + "_m");
      com_v_in_[k] = ref("com_v" + a + "_mps");
      com_ref_[k] = ref("com_ref_" + a + "_m");
      com_ref_v_[k] = ref("com_ref_v" + a + "_mps");
      com_ref_a_[k] = ref("com_ref_a" + a + "_mps2");
      zmp_[k] = ref("zmp_" + a + "_m");
    }
    use_measured_state_ = ref("use_measured_state");
    use_swing_foot_ = ref("use_swing_foot");
    swing_foot_[0] = ref("swing_foot_x_m");
    swing_foot_[1] = ref("swing_foot_y_m");
    plan_count_ = ref("plan_count");
    plan0_ = ref("plan[0].x_m");
    f_z_ = ref("f_z_N");
    lambda_ = ref("lambda_1ps2");
    com_height_ref_ = ref("com_height_ref_m");
    phase_ = ref("phase");
    support_side_ = ref("support_side");
    phase_time_left_ = ref("phase_time_left_s");
    next_footstep_index_ = ref("next_footstep_index");
    for (int k = 0; k < 4; ++k) {
      next_footstep_[k] = ref(std::string("next_footstep_") + kFootFields[k]);
      for (int i = 0; i < kPlanSize; ++i) footstep_[i][k] = ref("footstep[" + std::to_string(i) + "]." + kFootFields[k]);
    }
    qp_z_status_ = ref("qp_z_status");
    qp_xy_status_ = ref("qp_xy_status");
    fallback_active_ = ref("fallback_active");
    fallback_kind_ = ref("fallback_kind");
    fallback_count_ = ref("fallback_count");
    tick_ = ref("tick");
    qp_z_ms_ = ref("qp_z_ms");
    qp_xy_ms_ = ref("qp_xy_ms");
    tick_ms_ = ref("tick_ms");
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
    if (auto e = communication_step_error(h, delta, "the MPC sampling time delta_s")) throw ConfigError(*e);
    const double tick = std::nearbyint(t / delta);
    if (boolean(use_measured_state_) || !com_) com_ = measured_com();
    // the runner's tick time round(k delta, 9) to the bit
    const double t_s = rounded_time_s(tick * delta);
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
    double swing[2] = {real(swing_foot_[0]), real(swing_foot_[1])};
    const mpc::MpcOutput out = mpc_->step(t_s, *com_, *plan, boolean(use_swing_foot_) ? swing : nullptr);
    com_ = mpc::ComState{out.com_position_m, out.com_velocity_mps};
    write_outputs(out, plan_values, plan_size);
  }

 private:
  const json::Value& defaults() {
    if (!defaults_) defaults_ = json::Value::parse(read_resource("mpc_defaults.json"));
    return *defaults_;
  }

  const json::Value& robot_entry() {
    const std::string& robot = string(robot_);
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
    p.footstep_adaptation = boolean(footstep_adaptation_);
    for (std::size_t k = 0; k < std::size(kSettings); ++k) {
      const auto& [name, type] = kSettings[k];
      const std::string n = name;
      const std::size_t vr = settings_[k];
      if (type == Type::string) {
        if (!string(vr).empty()) p.solver = string(vr);
      } else if (type == Type::integer) {
        if (integer(vr) >= 1) p.max_footsteps = integer(vr);
      } else if (n == "delta_s" ? real(vr) > 0 : real(vr) >= 0) {
        if (std::isinf(real(vr))) throw ConfigError("mpc." + n + " must be a finite number, got inf");
        set_field(p, n, json::Value(real(vr)));
      }
    }
    p.validate();
    return p;
  }

  mpc::ComState measured_com() {
    const double z = real(com_in_[2]);
    mpc::ComState c;
    if (!(z > 0.0)) {  // nothing connected: the robot standing, at rest
      c.position_m << real(com_in_[0]), real(com_in_[1]), robot_entry().find("com_height_m")->number("com_height_m");
      c.velocity_mps.setZero();
      return c;
    }
    c.position_m << real(com_in_[0]), real(com_in_[1]), z;
    c.velocity_mps << real(com_v_in_[0]), real(com_v_in_[1]), real(com_v_in_[2]);
    return c;
  }

  void write_initial_outputs() {
    mpc::ComState c;
    try {
      c = measured_com();
    } catch (const std::exception&) {  // an unknown robot: the initialisation reports it
      c.position_m << real(com_in_[0]), real(com_in_[1]), real(com_in_[2]);
      c.velocity_mps << real(com_v_in_[0]), real(com_v_in_[1]), real(com_v_in_[2]);
    }
    for (int k = 0; k < 3; ++k) {
      set_output(com_ref_[k], c.position_m[k]);
      set_output(com_ref_v_[k], c.velocity_mps[k]);
    }
    set_output(com_height_ref_, c.position_m[2]);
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
      set_output(com_ref_[k], out.com_position_m[k]);
      set_output(com_ref_v_[k], out.com_velocity_mps[k]);
      set_output(com_ref_a_[k], out.com_acceleration_mps2[k]);
      set_output(zmp_[k], out.zmp_m[k]);
    }
    set_output(f_z_, out.f_z_N);
    set_output(lambda_, out.lambda_1ps2);
    set_output(com_height_ref_, out.com_height_ref_m);
    const int phase = index_of(out.phase, kPhases), side = index_of(out.support_side, kSides);
    if (phase < 0) throw std::logic_error("the MPC gave an unknown phase '" + out.phase + "'");
    if (side < 0) throw std::logic_error("the MPC gave an unknown support side '" + out.support_side + "'");
    set_output(phase_, phase);
    set_output(support_side_, side);
    set_output(phase_time_left_, out.phase_time_left_s);
    set_output(next_footstep_index_, out.next_footstep_index);
    // the plan window as given, overwritten where the MPC adapted a footstep
    double feet[kPlanSize][4];
    for (int i = 0; i < kPlanSize; ++i)
      for (int k = 0; k < 4; ++k) feet[i][k] = plan_values[static_cast<std::size_t>(i * kPlanFieldCount + k)];
    for (Eigen::Index n = 0; n < out.footstep_indices.size(); ++n) {
      const int j = out.footstep_indices[n];
      if (j < count)
        for (int k = 0; k < 4; ++k) feet[j][k] = out.footsteps_m(n, k);
    }
    for (int i = 0; i < kPlanSize; ++i)
      for (int k = 0; k < 4; ++k) set_output(footstep_[i][k], feet[i][k]);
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
    for (int k = 0; k < 4; ++k) set_output(next_footstep_[k], nxt[k]);
    const int fallback = index_of(out.fallback, kFallbacks);
    set_output(qp_z_status_, solved(out.qp_z_status) ? 0 : 1);
    set_output(qp_xy_status_, solved(out.qp_xy_status) ? 0 : 1);
    set_output(fallback_active_, out.fallback.empty() ? 0 : 1);
    set_output(fallback_kind_, fallback < 0 ? 2 : fallback);
    set_output(fallback_count_, mpc_->fallbacks());
    set_output(tick_, mpc_->ticks());
    set_output(qp_z_ms_, out.qp_z_ms);
    set_output(qp_xy_ms_, out.qp_xy_ms);
    set_output(tick_ms_, out.tick_ms);
  }

  // value references, resolved from the table once (the plan window from plan0_ on, contiguous)
  std::size_t robot_ = 0, settings_[std::size(kSettings)] = {}, footstep_adaptation_ = 0;
  std::size_t com_in_[3] = {}, com_v_in_[3] = {}, use_measured_state_ = 0, use_swing_foot_ = 0, swing_foot_[2] = {};
  std::size_t plan_count_ = 0, plan0_ = 0;
  std::size_t com_ref_[3] = {}, com_ref_v_[3] = {}, com_ref_a_[3] = {}, zmp_[3] = {};
  std::size_t f_z_ = 0, lambda_ = 0, com_height_ref_ = 0, phase_ = 0, support_side_ = 0, phase_time_left_ = 0;
  std::size_t next_footstep_index_ = 0, next_footstep_[4] = {}, footstep_[kPlanSize][4] = {};
  std::size_t qp_z_status_ = 0, qp_xy_status_ = 0, fallback_active_ = 0, fallback_kind_ = 0, fallback_count_ = 0;
  std::size_t tick_ = 0, qp_z_ms_ = 0, qp_xy_ms_ = 0, tick_ms_ = 0;
  std::optional<json::Value> defaults_;
  std::optional<mpc::IsMpc> mpc_;
  std::optional<mpc::ComState> com_;
};

}  // namespace

ISMPC_FMU(MpcSlave, make_info);

}  // namespace ismpc::fmi
