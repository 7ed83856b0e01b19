// planner.fmu: the velocity-driven footstep planner (paper section 6) as a native FMI 2.0
// co-simulation slave. The same variables as the Python table ismpc/fmus/fmi/planner_io.py
// (the build checks the two agree) and the same behaviour as its pythonfmu adapter had:
//
// Velocity mode (footsteps parameter empty): the robot stands at start_* at the start; each
// step replans at t from the footsteps on the ground (at the measured feet when
// use_measured_feet), with the commands received so far, and outputs the window from the
// support at t covering [t, t + window_horizon_s + h]. Explicit mode: the listed footsteps are
// planned once, the support moved to the measured feet as they land, and windowed the same way.
// The window at the start time is output in initialisation mode already.
//
// terrain and footsteps are JSON text (the keys of the scenario file's sections); the robots'
// planner defaults come from resources/planner_defaults.json, which the build writes from the
// robot descriptions.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <string>

#include "ismpc/fmi/json.hpp"
#include "ismpc/fmi/plan_codec.hpp"
#include "ismpc/fmi/slave.hpp"
#include "ismpc/fmi/terrain_text.hpp"
#include "ismpc/planner/explicit.hpp"
#include "ismpc/planner/velocity_planner.hpp"

namespace ismpc::fmi {

namespace {

using planner::PlannerParams;

constexpr double kWindowMarginS = 0.2;

// planner_<field> parameters, in the table's order: field, type
const std::pair<const char*, Type> kSettings[] = {
    {"alpha", Type::real}, {"T_bar_s", Type::real}, {"L_bar_m", Type::real},
    {"L_max_m", Type::real}, {"foot_distance_m", Type::real}, {"foot_length_m", Type::real},
    {"foot_width_m", Type::real}, {"com_height_m", Type::real}, {"head_clearance_m", Type::real},
    {"min_com_height_m", Type::real}, {"double_support_fraction", Type::real},
    {"initial_double_support_s", Type::real}, {"preview_horizon_s", Type::real},
    {"overhang_margin_steps", Type::integer}, {"first_support_side", Type::string},
    {"time_quantum_s", Type::real}, {"max_step_height_m", Type::real},
    {"friction_coefficient", Type::real}, {"max_command_accel_mps2", Type::real}};

ModelInfo make_info() {
  ModelInfo info{"planner", "{8f0d2c1e-6a4b-4e59-b7d3-2c9a41f0e6b1}", {}};
  auto& v = info.variables;
  auto add = [&](std::string name, Type type, Causality causality, double start = 0,
                 std::string text = "") { v.push_back({std::move(name), type, causality, start, std::move(text)}); };
  add("robot", Type::string, Causality::parameter, 0, "hrp4");
  add("terrain", Type::string, Causality::parameter);
  add("footsteps", Type::string, Causality::parameter);
  for (const char* name : {"start_x_m", "start_y_m", "start_yaw_rad"}) add(name, Type::real, Causality::parameter);
  for (const auto& [name, type] : kSettings)
    add(std::string("planner_") + name, type, Causality::parameter, type == Type::string ? 0 : -1);
  add("window_horizon_s", Type::real, Causality::parameter, 1.8);
  for (const char* name : {"vx_mps", "vy_mps", "yaw_rate_radps", "com_height_m"})
    add(name, Type::real, Causality::input);
  add("use_measured_feet", Type::boolean, Causality::input);
  for (const char* name : {"left_foot_x_m", "left_foot_y_m", "right_foot_x_m", "right_foot_y_m"})
    add(name, Type::real, Causality::input);
  add_plan_variables(v, Causality::output);
  add("window_truncated", Type::boolean, Causality::output);
  add("terrain_stop", Type::integer, Causality::output);
  for (const char* name : {"terrain_stop_x_m", "terrain_stop_y_m", "terrain_stop_value", "terrain_stop_limit"})
    add(name, Type::real, Causality::output);
  return info;
}

void set_field(PlannerParams& p, const std::string& name, const json::Value& value) {
  const std::string where = "planner." + name;
  double* reals[] = {&p.alpha, &p.T_bar_s, &p.L_bar_m, &p.L_max_m, &p.foot_distance_m,
                     &p.foot_length_m, &p.foot_width_m, &p.com_height_m, &p.head_clearance_m,
                     &p.min_com_height_m, &p.double_support_fraction, &p.initial_double_support_s,
                     &p.preview_horizon_s, nullptr, nullptr, &p.time_quantum_s,
                     &p.max_step_height_m, &p.friction_coefficient, &p.max_command_accel_mps2};
  for (std::size_t k = 0; k < std::size(kSettings); ++k) {
    if (name != kSettings[k].first) continue;
    if (name == "overhang_margin_steps") {
      const double n = value.number(where);
      if (n != std::floor(n)) throw ConfigError(where + " must be an integer >= 0");
      p.overhang_margin_steps = static_cast<int>(n);
    } else if (name == "first_support_side") {
      const std::string& side = value.string(where);
      if (side != "left" && side != "right")
        throw ConfigError(where + " must be 'left' or 'right', got '" + side + "'");
      p.first_support_side = side == "left" ? Side::left : Side::right;
    } else {
      *reals[k] = value.number(where);
    }
    return;
  }
  throw ConfigError("unknown planner parameter " + name);
}

class PlannerSlave final : public Slave {
 public:
  PlannerSlave(std::string name, const fmi2CallbackFunctions* callbacks, bool logging,
               std::string resources)
      : Slave(std::move(name), callbacks, logging, std::move(resources), model_info()) {
    robot_ = ref("robot");
    terrain_ = ref("terrain");
    footsteps_ = ref("footsteps");
    start_x_ = ref("start_x_m");
    start_y_ = ref("start_y_m");
    start_yaw_ = ref("start_yaw_rad");
    for (std::size_t k = 0; k < std::size(kSettings); ++k) settings_[k] = ref(std::string("planner_") + kSettings[k].first);
    window_horizon_ = ref("window_horizon_s");
    vx_ = ref("vx_mps");
    vy_ = ref("vy_mps");
    yaw_rate_ = ref("yaw_rate_radps");
    com_height_ = ref("com_height_m");
    use_measured_feet_ = ref("use_measured_feet");
    left_x_ = ref("left_foot_x_m");
    left_y_ = ref("left_foot_y_m");
    right_x_ = ref("right_foot_x_m");
    right_y_ = ref("right_foot_y_m");
    plan_count_ = ref("plan_count");
    plan0_ = ref("plan[0].x_m");
    window_truncated_ = ref("window_truncated");
    terrain_stop_ = ref("terrain_stop");
    stop_x_ = ref("terrain_stop_x_m");
  }

 protected:
  void initialise(double start_s) override {
    online_.reset();
    explicit_.reset();
    const PlannerParams params = planner_params();
    const Terrain terrain = terrain_from_json(string(terrain_));
    const std::vector<planner::FootstepSpec> specs = footsteps_from_json(string(footsteps_));
    const planner::StartFeet start{real(start_x_), real(start_y_), real(start_yaw_)};
    if (!specs.empty())
      explicit_.emplace(planner::explicit_plan(specs, start, terrain, params, start_s));
    else
      online_.emplace(planner::VelocityPlanner(params, terrain), start_s, start, command(start_s));
    update(start_s, 0.0);
  }

  // the plan at the step's start, its window reaching past the step's end
  void step(double t_s, double h_s) override { update(t_s, h_s); }

 private:
  PlannerParams planner_params() const {
    const json::Value defaults = json::Value::parse(read_resource("planner_defaults.json"));
    const std::string& robot = string(robot_);
    const json::Value* values = defaults.find(robot);
    if (values == nullptr) {
      std::string valid;
      for (const auto& [name, _] : defaults.object("planner_defaults.json")) valid += (valid.empty() ? "" : ", ") + name;
      throw ConfigError("unknown robot '" + robot + "'; valid: " + valid);
    }
    PlannerParams p;
    for (const auto& [name, value] : values->object("planner_defaults.json: " + robot)) set_field(p, name, value);
    for (std::size_t k = 0; k < std::size(kSettings); ++k) {
      const auto& [name, type] = kSettings[k];
      const std::size_t vr = settings_[k];
      if (type == Type::string) {
        if (!string(vr).empty()) set_field(p, name, json::Value::parse("\"" + string(vr) + "\""));
      } else if (real(vr) >= 0) {
        if (std::isinf(real(vr))) throw ConfigError(std::string("planner.") + name + " must be a finite number, got inf");
        set_field(p, name, json::Value(real(vr)));
      }
    }
    // the plan must reach past the window (plus a communication step)
    const double needed_s = real(window_horizon_) + kWindowMarginS;
    if (p.preview_horizon_s < needed_s) p.preview_horizon_s = needed_s;
    p.validate();
    return p;
  }

  planner::VelocityCommand command(double t_s) const {
    const double h = real(com_height_);
    planner::VelocityCommand c{t_s, real(vx_), real(vy_), real(yaw_rate_), std::nullopt};
    if (h > 0) c.com_height_m = h;
    return c;
  }

  // The support footsteps at the measured foot positions (a stance: their midpoint).
  std::vector<Footstep> landed(const std::vector<Footstep>& support) const {
    if (!boolean(use_measured_feet_)) return support;
    const double lx = real(left_x_), ly = real(left_y_);
    const double rx = real(right_x_), ry = real(right_y_);
    std::vector<Footstep> out(support);
    for (Footstep& f : out) {
      if (f.side == Side::left) { f.x_m = lx; f.y_m = ly; }
      else if (f.side == Side::right) { f.x_m = rx; f.y_m = ry; }
      else { f.x_m = 0.5 * (lx + rx); f.y_m = 0.5 * (ly + ry); }
    }
    return out;
  }

  void update(double t_s, double step_s) {
    const double horizon_s = real(window_horizon_) + step_s;
    const planner::MoveFeet move = [this](const std::vector<Footstep>& s) { return landed(s); };
    if (explicit_) {
      explicit_.emplace(planner::with_support_moved(*explicit_, t_s, move));
      write(planner::window(*explicit_, t_s, horizon_s), std::nullopt);
      return;
    }
    online_->receive(command(t_s));
    const Plan& plan = online_->replan(t_s, move);
    write(planner::window(plan, t_s, horizon_s), online_->terrain_stop());
  }

  void write(const Plan& window, const std::optional<planner::TerrainStop>& stop) {
    const std::size_t count = std::min<std::size_t>(window.footsteps.size(), static_cast<std::size_t>(kPlanSize));
    set_output(plan_count_, static_cast<double>(count));
    for (std::size_t i = 0; i < kPlanSize; ++i) {
      double values[kPlanFieldCount] = {};
      if (i < count) encode_footstep(window.footsteps[i], values);
      for (std::size_t k = 0; k < kPlanFieldCount; ++k) set_output(plan0_ + i * kPlanFieldCount + k, values[k]);
    }
    set_output(window_truncated_, window.footsteps.size() > static_cast<std::size_t>(kPlanSize) ? 1.0 : 0.0);
    set_output(terrain_stop_, stop ? static_cast<double>(stop->kind) : 0.0);
    const double stop_values[4] = {stop ? stop->x_m : 0.0, stop ? stop->y_m : 0.0,
                                   stop ? stop->value : 0.0, stop ? stop->limit : 0.0};
    for (std::size_t k = 0; k < 4; ++k) set_output(stop_x_ + k, stop_values[k]);
  }

  // value references, resolved from the table once (the plan window from plan0_ on and the
  // four terrain_stop_* reals from stop_x_ on, contiguous)
  std::size_t robot_ = 0, terrain_ = 0, footsteps_ = 0, start_x_ = 0, start_y_ = 0, start_yaw_ = 0;
  std::size_t settings_[std::size(kSettings)] = {}, window_horizon_ = 0;
  std::size_t vx_ = 0, vy_ = 0, yaw_rate_ = 0, com_height_ = 0;
  std::size_t use_measured_feet_ = 0, left_x_ = 0, left_y_ = 0, right_x_ = 0, right_y_ = 0;
  std::size_t plan_count_ = 0, plan0_ = 0, window_truncated_ = 0, terrain_stop_ = 0, stop_x_ = 0;
  std::optional<planner::OnlinePlanner> online_;
  std::optional<Plan> explicit_;
};

}  // namespace

ISMPC_FMU(PlannerSlave, make_info);

}  // namespace ismpc::fmi
