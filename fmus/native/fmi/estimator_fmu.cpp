// estimator.fmu: the state estimator as a native FMI 2.0 co-simulation slave. The same variables
// as the Python table ismpc/fmus/fmi/estimator_io.py (the build checks the two agree) and the
// same behaviour as its pythonfmu adapter had:
//
// The initialisation builds the estimator of the parameters and resets it on the readings set
// during the initialisation mode (the robot standing still on both feet, its base link at
// start_base_*): the outputs after it are the estimate at the start time. do_step(t, h) updates
// it with the readings set before the step, those of the control period [t, t + h], so the
// outputs are the estimate at t + h. The communication step must equal delta_s. The robots'
// kinematic trees, sole frames, joints and foot sizes come from resources/estimator_robots.json,
// which the build writes from the robot descriptions (the Python Pinocchio models of their
// URDFs, ismpc/fmus/estimator/model_data.py); terrain is JSON text (empty: flat ground).
#include <optional>

#include "ismpc/estimator/estimator.hpp"
#include "ismpc/fmi/json.hpp"
#include "ismpc/fmi/robot_json.hpp"
#include "ismpc/fmi/slave.hpp"
#include "ismpc/fmi/terrain_text.hpp"

namespace ismpc::fmi {

namespace {

using namespace ismpc::estimator;

constexpr int kJoints = 24;  // q_meas[i], qd_meas[i]: room for the robot with the most joints
const char* const kAxes[] = {"x", "y", "z"};
const char* const kQuat[] = {"x", "y", "z", "w"};
const char* const kSides[] = {"left", "right"};

ModelInfo make_info() {
  ModelInfo info{"estimator", "{8f2c61d4-5b3e-4a97-9c0e-2d7a4e1b6f35}", {}};
  auto& v = info.variables;
  auto add = [&](std::string name, Type type, Causality c, double start = 0, std::string text = "") {
    v.push_back({std::move(name), type, c, start, std::move(text)});
  };
  const auto per_axis = [&](const std::string& prefix, const std::string& suffix, Type type, Causality c, int n = 3) {
    for (int k = 0; k < n; ++k) add(prefix + kAxes[k] + suffix, type, c);
  };
  add("robot", Type::string, Causality::parameter, 0, "hrp4");
  add("delta_s", Type::real, Causality::parameter, 0.01);
  for (const char* n : {"foot_length_m", "foot_width_m", "force_noise_std_N"}) add(n, Type::real, Causality::parameter);
  add("horizontal", Type::string, Causality::parameter);
  add("terrain", Type::string, Causality::parameter);
  per_axis("start_base_", "_m", Type::real, Causality::parameter);
  add("readings_t_s", Type::real, Causality::input);
  for (const char* q : {"q_meas", "qd_meas"})
    for (int i = 0; i < kJoints; ++i) add(std::string(q) + "[" + std::to_string(i) + "]", Type::real, Causality::input);
  for (const char* c : kQuat) add(std::string("imu_quat_") + c, Type::real, Causality::input, c[0] == 'w' ? 1.0 : 0.0);
  per_axis("imu_angular_velocity_", "_radps", Type::real, Causality::input);
  per_axis("imu_specific_force_", "_mps2", Type::real, Causality::input);
  for (const char* s : kSides) per_axis(std::string(s) + "_force_", "_N", Type::real, Causality::input);
  for (const char* s : kSides) per_axis(std::string(s) + "_cop_", "_m", Type::real, Causality::input, 2);
  add("estimate_t_s", Type::real, Causality::output);
  per_axis("com_position_", "_m", Type::real, Causality::output);
  per_axis("com_velocity_", "_mps", Type::real, Causality::output);
  per_axis("kinematic_com_", "_m", Type::real, Causality::output);
  per_axis("zmp_", "_m", Type::real, Causality::output);
  per_axis("base_position_", "_m", Type::real, Causality::output);
  for (const char* c : kQuat) add(std::string("base_quat_") + c, Type::real, Causality::output);
  for (const char* s : kSides) add(std::string(s) + "_contact", Type::boolean, Causality::output);
  add("sole_contact", Type::boolean, Causality::output);
  for (const char* s : kSides) add(std::string(s) + "_sole_yaw_rad", Type::real, Causality::output);
  for (const char* s : kSides) per_axis(std::string(s) + "_sole_", "_m", Type::real, Causality::output);
  for (const char* s : kSides) add(std::string(s) + "_placed_base", Type::boolean, Causality::output);
  return info;
}

}  // namespace

const ModelInfo& model_info() {
  static const ModelInfo info = make_info();
  return info;
}

namespace {

class EstimatorSlave final : public Slave {
 public:
  EstimatorSlave(std::string name, const fmi2CallbackFunctions* callbacks, bool logging, std::string resources)
      : Slave(std::move(name), callbacks, logging, std::move(resources), model_info()) {}

 protected:
  void initialise(double) override {
    estimator_.reset();
    estimator_.emplace(make_estimator());
    write_outputs(estimator_->reset(readings(), vector3("start_base_", "_m")));
  }

  void step(double, double h) override {
    if (auto e = communication_step_error(h, estimator_->period_s(), "the control period delta_s")) throw ConfigError(*e);
    write_outputs(estimator_->update(readings()));
  }

 private:
  Eigen::Vector3d vector3(const std::string& prefix, const std::string& suffix) const {
    return {real(ref(prefix + "x" + suffix)), real(ref(prefix + "y" + suffix)), real(ref(prefix + "z" + suffix))};
  }

  StateEstimator make_estimator() {
    const json::Value robots = json::Value::parse(read_resource("estimator_robots.json"));
    const std::string& robot = string(ref("robot"));
    const json::Value* entry = &robot_entry(robots, robot, "estimator_robots.json");
    const std::string where = "estimator_robots.json " + robot;
    std::vector<std::string> joints;
    for (const json::Value& j : member(*entry, "joint_names", where).array(where)) joints.push_back(j.string(where));
    joint_count_ = joints.size();
    const double length = real(ref("foot_length_m")), width = real(ref("foot_width_m"));
    LegKinematics legs(RobotModel(model_of(*entry, where)), member(*entry, "left_sole_frame", where).string(where),
                       member(*entry, "right_sole_frame", where).string(where), joints,
                       length > 0 ? length : member(*entry, "foot_length_m", where).number(where),
                       width > 0 ? width : member(*entry, "foot_width_m", where).number(where),
                       terrain_from_json(string(ref("terrain"))));
    const std::string& horizontal = string(ref("horizontal"));
    if (!horizontal.empty() && horizontal != "force" && horizontal != "pendulum")
      throw ConfigError("horizontal must be one of ['force', 'pendulum'] or empty, got '" + horizontal + "'");
    return StateEstimator(std::move(legs), real(ref("delta_s")), real(ref("force_noise_std_N")),
                          horizontal_model_of(horizontal.empty() ? "force" : horizontal));
  }

  SensorReadings readings() const {
    SensorReadings s;
    s.t_s = real(ref("readings_t_s"));
    s.joint_positions_rad.resize(static_cast<Eigen::Index>(joint_count_));
    for (std::size_t i = 0; i < joint_count_; ++i)
      s.joint_positions_rad[static_cast<Eigen::Index>(i)] = real(ref("q_meas[" + std::to_string(i) + "]"));
    for (int k = 0; k < 4; ++k) s.imu_orientation_quat_xyzw[k] = real(ref(std::string("imu_quat_") + kQuat[k]));
    for (int side = 0; side < 2; ++side) {
      const std::string name = kSides[side];
      s.force_N[side] = vector3(name + "_force_", "_N");
      s.cop_m[side] = {real(ref(name + "_cop_x_m")), real(ref(name + "_cop_y_m"))};
    }
    return s;
  }

  void write_vector(const std::string& prefix, const std::string& suffix, const Eigen::VectorXd& v,
                    const char* const* names) {
    for (Eigen::Index k = 0; k < v.size(); ++k) set_output(ref(prefix + names[k] + suffix), v[k]);
  }

  void write_outputs(const Estimate& e) {
    set_output(ref("estimate_t_s"), e.t_s);
    write_vector("com_position_", "_m", e.com_position_m, kAxes);
    write_vector("com_velocity_", "_mps", e.com_velocity_mps, kAxes);
    write_vector("kinematic_com_", "_m", e.kinematic_com_m, kAxes);
    write_vector("zmp_", "_m", e.zmp_m, kAxes);
    write_vector("base_position_", "_m", e.base_position_m, kAxes);
    write_vector("base_quat_", "", e.base_orientation_quat_xyzw, kQuat);
    set_output(ref("sole_contact"), e.sole_contact ? 1.0 : 0.0);
    for (int side = 0; side < 2; ++side) {
      const std::string name = kSides[side];
      set_output(ref(name + "_contact"), e.contact[side] ? 1.0 : 0.0);
      set_output(ref(name + "_sole_yaw_rad"), e.sole_yaw_rad[side]);
      write_vector(name + "_sole_", "_m", e.sole_position_m[side], kAxes);
      set_output(ref(name + "_placed_base"), e.stance[side] ? 1.0 : 0.0);
    }
  }

  std::size_t joint_count_ = 0;
  std::optional<StateEstimator> estimator_;
};

}  // namespace

std::unique_ptr<Slave> make_slave(std::string instance_name, const fmi2CallbackFunctions* callbacks,
                                  bool logging_on, std::string resources_dir) {
  return std::make_unique<EstimatorSlave>(std::move(instance_name), callbacks, logging_on, std::move(resources_dir));
}

}  // namespace ismpc::fmi
