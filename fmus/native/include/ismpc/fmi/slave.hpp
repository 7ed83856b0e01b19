// The FMI 2.0 co-simulation side of a native FMU: its variables by value reference, its
// states, its logger. Each FMU is a Slave subclass (its initialise() and step()) plus a
// variable table; fmi/fmi2_functions.cpp exports the fmi2 functions for any of them.
//
// No exception crosses the ABI: a failed initialisation or step is logged through the host's
// logger and returned as fmi2Error, and the instance then stays in the error state (every
// later call but fmi2Reset/fmi2Terminate/fmi2FreeInstance returns fmi2Error).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fmi2Functions.h"

namespace ismpc::fmi {

enum class Type { real, integer, boolean, string };
enum class Causality { parameter, input, output };

struct Variable {
  std::string name;
  Type type;
  Causality causality;
  double real_start = 0;    // Real; Integer and Boolean too (exact for their ranges)
  std::string string_start;  // String
};

// What the modelDescription says of an FMU; the build reads it back through ismpc_fmu_info().
struct ModelInfo {
  const char* model_identifier;
  const char* guid;
  std::vector<Variable> variables;  // value reference = index
};

class Slave {
 public:
  Slave(std::string instance_name, const fmi2CallbackFunctions* callbacks, bool logging_on,
        std::string resources_dir, const ModelInfo& info);
  virtual ~Slave() = default;

  // The fmi2 calls; each returns the FMI status and logs why when not fmi2OK.
  fmi2Status setup_experiment(double start_s);
  fmi2Status enter_initialization();
  fmi2Status exit_initialization();
  fmi2Status do_step(double t_s, double h_s);
  fmi2Status terminate();
  fmi2Status reset();
  fmi2Status set_debug_logging(bool on) { logging_on_ = on; return fmi2OK; }
  fmi2Status get(const fmi2ValueReference* vr, std::size_t n, fmi2Real* out);
  fmi2Status get(const fmi2ValueReference* vr, std::size_t n, fmi2Integer* out, Type type);
  fmi2Status get(const fmi2ValueReference* vr, std::size_t n, fmi2String* out);
  fmi2Status set(const fmi2ValueReference* vr, std::size_t n, const fmi2Real* in);
  fmi2Status set(const fmi2ValueReference* vr, std::size_t n, const fmi2Integer* in, Type type);
  fmi2Status set(const fmi2ValueReference* vr, std::size_t n, const fmi2String* in);

  void log(fmi2Status status, const std::string& category, const std::string& message) const;
  fmi2Status error(const std::string& message);  // logs, enters the error state

 protected:
  // Build the core from the parameters and compute the outputs at start_s (may throw).
  virtual void initialise(double start_s) = 0;
  // Advance from t_s to t_s + h_s and compute the outputs there (may throw).
  virtual void step(double t_s, double h_s) = 0;

  // The value reference of a variable by name (std::logic_error when the table has none); a
  // subclass may resolve names once, in its constructor, or look them up as it goes.
  std::size_t ref(const std::string& name) const;
  double real(std::size_t vr) const { return reals_[vr]; }
  int integer(std::size_t vr) const { return static_cast<int>(reals_[vr]); }
  bool boolean(std::size_t vr) const { return reals_[vr] != 0.0; }
  const std::string& string(std::size_t vr) const { return strings_[vr]; }
  void set_output(std::size_t vr, double value) { reals_[vr] = value; }
  // The values of consecutive Real, Integer and Boolean variables from vr on.
  const double* values_from(std::size_t vr) const { return reals_.data() + vr; }

  const std::string& resources_dir() const { return resources_dir_; }
  // The text of resources/<name>; ConfigError when it cannot be read.
  std::string read_resource(const std::string& name) const;
  const std::string& instance_name() const { return instance_name_; }
  double start_s() const { return start_s_; }

 private:
  enum class State { instantiated, initialization, stepping, terminated, error };
  fmi2Status check_refs(const fmi2ValueReference* vr, std::size_t n, Type type, bool setting);
  void load_start_values();

  std::string instance_name_;
  const fmi2CallbackFunctions* callbacks_;
  bool logging_on_;
  std::string resources_dir_;
  const ModelInfo& info_;
  std::unordered_map<std::string, std::size_t> refs_;  // value reference by name, from info_
  std::vector<double> reals_;        // Real, Integer and Boolean values by value reference
  std::vector<std::string> strings_;  // String values by value reference
  State state_ = State::instantiated;
  double start_s_ = 0;
};

// Defined by each FMU (with ISMPC_FMU): its model and a new instance of its slave.
const ModelInfo& model_info();
std::unique_ptr<Slave> make_slave(std::string instance_name, const fmi2CallbackFunctions* callbacks,
                                  bool logging_on, std::string resources_dir);

// Defines model_info() (make_info() called once) and make_slave() (a new SlaveClass, constructed
// from the instance name, callbacks, logging flag and resources folder) of an FMU. Use it once,
// inside namespace ismpc::fmi, followed by a semicolon:  ISMPC_FMU(MpcSlave, make_info);
#define ISMPC_FMU(SlaveClass, make_info)                                                         \
  const ModelInfo& model_info() {                                                                \
    static const ModelInfo info = make_info();                                                   \
    return info;                                                                                 \
  }                                                                                              \
  std::unique_ptr<Slave> make_slave(std::string instance_name, const fmi2CallbackFunctions* callbacks, \
                                    bool logging_on, std::string resources_dir) {                \
    return std::make_unique<SlaveClass>(std::move(instance_name), callbacks, logging_on,         \
                                        std::move(resources_dir));                               \
  }                                                                                              \
  static_assert(std::is_base_of_v<Slave, SlaveClass>, #SlaveClass " must derive from Slave")

// Why a communication step h_s does not fit a slave that ticks every delta_s (one tick per
// fmi2DoStep), naming the period as `period` (e.g. "the control period delta_s"); none when
// h_s equals delta_s (to 1e-9 relative).
std::optional<std::string> communication_step_error(double h_s, double delta_s, const std::string& period);

// t_s rounded to the nanosecond through its decimal text: the tick time must be the same double
// as the Python side's round(t, 9), to the bit, for the native and Python chains to agree.
double rounded_time_s(double t_s);

// The local path of an fmuResourceLocation URI (file:///a/b, file:/a/b, percent-escapes).
std::string path_of_uri(const std::string& uri);

}  // namespace ismpc::fmi
