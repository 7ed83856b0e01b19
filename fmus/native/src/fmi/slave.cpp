#include "ismpc/fmi/slave.hpp"

#include "ismpc/common/plan.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <exception>
#include <fstream>
#include <sstream>

namespace ismpc::fmi {

namespace {

const char* type_name(Type type) {
  switch (type) {
    case Type::real: return "Real";
    case Type::integer: return "Integer";
    case Type::boolean: return "Boolean";
    case Type::string: return "String";
  }
  return "?";
}

}  // namespace

Slave::Slave(std::string instance_name, const fmi2CallbackFunctions* callbacks, bool logging_on,
             std::string resources_dir, const ModelInfo& info)
    : instance_name_(std::move(instance_name)),
      callbacks_(callbacks),
      logging_on_(logging_on),
      resources_dir_(std::move(resources_dir)),
      info_(info) {
  refs_.reserve(info_.variables.size());
  // emplace keeps the first of equal names, as the search along the table did
  for (std::size_t i = 0; i < info_.variables.size(); ++i) refs_.emplace(info_.variables[i].name, i);
  load_start_values();
}

void Slave::load_start_values() {
  reals_.assign(info_.variables.size(), 0.0);
  strings_.assign(info_.variables.size(), std::string());
  for (std::size_t i = 0; i < info_.variables.size(); ++i) {
    reals_[i] = info_.variables[i].real_start;
    strings_[i] = info_.variables[i].string_start;
  }
}

void Slave::log(fmi2Status status, const std::string& category, const std::string& message) const {
  if (callbacks_ == nullptr || callbacks_->logger == nullptr) return;
  if (!logging_on_ && status == fmi2OK) return;
  // the message goes through "%s": a '%' in it is not a format directive
  callbacks_->logger(callbacks_->componentEnvironment, instance_name_.c_str(), status,
                     category.c_str(), "%s", message.c_str());
}

fmi2Status Slave::error(const std::string& message) {
  state_ = State::error;
  log(fmi2Error, "logStatusError", instance_name_ + ": " + message);
  return fmi2Error;
}

std::string Slave::read_resource(const std::string& name) const {
  const std::string path = resources_dir_ + "/" + name;
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read " + path + ": is fmuResourceLocation the FMU's resources folder?");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t Slave::ref(const std::string& name) const {
  const auto it = refs_.find(name);
  if (it == refs_.end()) throw std::logic_error("no FMI variable " + name);
  return it->second;
}

fmi2Status Slave::setup_experiment(double start_s) {
  if (state_ != State::instantiated) return error("fmi2SetupExperiment after the initialisation");
  start_s_ = start_s;
  return fmi2OK;
}

fmi2Status Slave::enter_initialization() {
  if (state_ != State::instantiated) return error("fmi2EnterInitializationMode twice");
  state_ = State::initialization;
  // outputs readable in initialisation mode already; parameters may still change, so an
  // error is reported at the exit
  try {
    initialise(start_s_);
  } catch (const std::exception&) {
  }
  return fmi2OK;
}

fmi2Status Slave::exit_initialization() {
  if (state_ != State::initialization)
    return error("fmi2ExitInitializationMode outside the initialisation mode");
  try {
    initialise(start_s_);
  } catch (const std::exception& exc) {
    return error(std::string("invalid parameters: ") + exc.what());
  }
  state_ = State::stepping;
  return fmi2OK;
}

fmi2Status Slave::do_step(double t_s, double h_s) {
  if (state_ != State::stepping) {
    if (state_ == State::error) {
      log(fmi2Error, "logStatusError", instance_name_ + ": fmi2DoStep after an error");
      return fmi2Error;
    }
    return error("fmi2DoStep before fmi2ExitInitializationMode or after fmi2Terminate");
  }
  if (!(h_s > 0)) return error("fmi2DoStep with a communication step size <= 0");
  try {
    step(t_s, h_s);
  } catch (const std::exception& exc) {
    char at[64];
    std::snprintf(at, sizeof at, "%.6f", t_s);
    return error(std::string("the step at t = ") + at + " s failed: " + exc.what());
  }
  return fmi2OK;
}

fmi2Status Slave::terminate() {
  state_ = State::terminated;
  return fmi2OK;
}

fmi2Status Slave::reset() {
  state_ = State::instantiated;
  start_s_ = 0;
  load_start_values();
  return fmi2OK;
}

fmi2Status Slave::check_refs(const fmi2ValueReference* vr, std::size_t n, Type type, bool setting) {
  if (n > 0 && vr == nullptr) return error("a null value reference array");
  for (std::size_t k = 0; k < n; ++k) {
    if (vr[k] >= info_.variables.size())
      return error("value reference " + std::to_string(vr[k]) + " does not exist (the FMU has " +
                   std::to_string(info_.variables.size()) + " variables)");
    const Variable& v = info_.variables[vr[k]];
    if (v.type != type)
      return error(std::string("variable ") + v.name + " is a " + type_name(v.type) + ", not a " +
                   type_name(type));
    if (!setting) continue;
    if (v.causality == Causality::output) return error("variable " + v.name + " is an output: it cannot be set");
    if (v.causality == Causality::parameter && state_ != State::instantiated &&
        state_ != State::initialization)
      return error("parameter " + v.name + " is fixed after the initialisation");
    if (state_ == State::error || state_ == State::terminated)
      return error("setting " + v.name + " after an error or fmi2Terminate");
  }
  return fmi2OK;
}

fmi2Status Slave::get(const fmi2ValueReference* vr, std::size_t n, fmi2Real* out) {
  if (fmi2Status s = check_refs(vr, n, Type::real, false); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k) out[k] = reals_[vr[k]];
  return fmi2OK;
}

fmi2Status Slave::get(const fmi2ValueReference* vr, std::size_t n, fmi2Integer* out, Type type) {
  if (fmi2Status s = check_refs(vr, n, type, false); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<fmi2Integer>(reals_[vr[k]]);
  return fmi2OK;
}

fmi2Status Slave::get(const fmi2ValueReference* vr, std::size_t n, fmi2String* out) {
  if (fmi2Status s = check_refs(vr, n, Type::string, false); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k) out[k] = strings_[vr[k]].c_str();
  return fmi2OK;
}

fmi2Status Slave::set(const fmi2ValueReference* vr, std::size_t n, const fmi2Real* in) {
  if (fmi2Status s = check_refs(vr, n, Type::real, true); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k) reals_[vr[k]] = in[k];
  return fmi2OK;
}

fmi2Status Slave::set(const fmi2ValueReference* vr, std::size_t n, const fmi2Integer* in, Type type) {
  if (fmi2Status s = check_refs(vr, n, type, true); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k)
    reals_[vr[k]] = type == Type::boolean ? (in[k] != 0 ? 1.0 : 0.0) : static_cast<double>(in[k]);
  return fmi2OK;
}

fmi2Status Slave::set(const fmi2ValueReference* vr, std::size_t n, const fmi2String* in) {
  if (fmi2Status s = check_refs(vr, n, Type::string, true); s != fmi2OK) return s;
  for (std::size_t k = 0; k < n; ++k) strings_[vr[k]] = in[k] == nullptr ? "" : in[k];
  return fmi2OK;
}

std::optional<std::string> communication_step_error(double h_s, double delta_s, const std::string& period) {
  if (!(std::abs(h_s - delta_s) > 1e-9 * delta_s)) return std::nullopt;
  char h_text[32], delta_text[32];
  std::snprintf(h_text, sizeof h_text, "%.12g", h_s);
  std::snprintf(delta_text, sizeof delta_text, "%.12g", delta_s);
  return std::string("the communication step ") + h_text + " s must equal " + period + " = " + delta_text + " s";
}

double rounded_time_s(double t_s) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9f", t_s);
  return std::strtod(text, nullptr);
}

std::string path_of_uri(const std::string& uri) {
  std::string path = uri;
  if (path.rfind("file://", 0) == 0) {
    path = path.substr(7);
    // file://host/path: only an empty host or localhost is local
    if (path.rfind("localhost/", 0) == 0) path = path.substr(9);
  } else if (path.rfind("file:", 0) == 0) {
    path = path.substr(5);
  }
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '%' && i + 2 < path.size()) {
      out += static_cast<char>(std::strtol(path.substr(i + 1, 2).c_str(), nullptr, 16));
      i += 2;
    } else {
      out += path[i];
    }
  }
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

}  // namespace ismpc::fmi
