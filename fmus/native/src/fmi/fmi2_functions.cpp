// The fmi2 functions of a native FMU (FMI 2.0 co-simulation), over the FMU's Slave
// (ismpc/fmi/slave.hpp). Model exchange, FMU states, directional derivatives and asynchronous
// steps are not supported: those calls return fmi2Error with a message (the modelDescription
// says so with its capability flags).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "ismpc/fmi/slave.hpp"

using ismpc::fmi::Slave;
using ismpc::fmi::Type;

namespace {

Slave* slave(fmi2Component c) { return static_cast<Slave*>(c); }

fmi2Status unsupported(fmi2Component c, const char* what) {
  if (c == nullptr) return fmi2Error;
  slave(c)->log(fmi2Error, "logStatusError", std::string(what) + " is not supported by this FMU");
  return fmi2Error;
}

// Runs a call, turning any exception into a logged fmi2Error.
template <class F>
fmi2Status guarded(fmi2Component c, F&& call) {
  if (c == nullptr) return fmi2Error;
  try {
    return call(*slave(c));
  } catch (const std::exception& exc) {
    return slave(c)->error(exc.what());
  } catch (...) {
    return slave(c)->error("an unknown exception");
  }
}

}  // namespace

#if defined(__GLIBCXX__)
// The C++ runtime is linked in: its exception emergency pool (72 kB, allocated when the library
// loads) is released when the library unloads, so a host that loads and unloads FMUs keeps
// no memory of them.
namespace __gnu_cxx {
void __freeres() noexcept;
}
__attribute__((destructor)) static void release_cxx_runtime() { __gnu_cxx::__freeres(); }
#endif

extern "C" {

// The variable table and identity of this FMU, for the build that writes its modelDescription:
// one line per variable, "name\ttype\tcausality\tstart", after a first line "identifier\tguid".
FMI2_Export const char* ismpc_fmu_info() {
  static std::string text;
  if (text.empty()) {
    const auto& info = ismpc::fmi::model_info();
    text = std::string(info.model_identifier) + "\t" + info.guid + "\n";
    static const char* types[] = {"Real", "Integer", "Boolean", "String"};
    static const char* causalities[] = {"parameter", "input", "output"};
    char number[40];
    for (const auto& v : info.variables) {
      std::snprintf(number, sizeof number, "%.17g", v.real_start);
      text += v.name + "\t" + types[static_cast<int>(v.type)] + "\t" +
              causalities[static_cast<int>(v.causality)] + "\t" +
              (v.type == Type::string ? v.string_start : std::string(number)) + "\n";
    }
  }
  return text.c_str();
}

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t, const fmi2String[]) {
  return guarded(c, [&](Slave& s) { return s.set_debug_logging(on != fmi2False); });
}

fmi2Component fmi2Instantiate(fmi2String instance_name, fmi2Type type, fmi2String guid,
                              fmi2String resource_location, const fmi2CallbackFunctions* callbacks,
                              fmi2Boolean, fmi2Boolean logging_on) {
  const char* name = instance_name != nullptr ? instance_name : "";
  auto refuse = [&](const std::string& why) -> fmi2Component {
    if (callbacks != nullptr && callbacks->logger != nullptr)
      callbacks->logger(callbacks->componentEnvironment, name, fmi2Error, "logStatusError", "%s",
                        why.c_str());
    return nullptr;
  };
  const auto& info = ismpc::fmi::model_info();
  if (type != fmi2CoSimulation)
    return refuse(std::string(info.model_identifier) + " is a co-simulation FMU only");
  if (guid == nullptr || std::strcmp(guid, info.guid) != 0)
    return refuse(std::string("GUID ") + (guid ? guid : "(null)") + " is not this binary's " + info.guid +
                  ": the modelDescription.xml and the binary come from different builds");
  try {
    return ismpc::fmi::make_slave(name, callbacks, logging_on != fmi2False,
                                  ismpc::fmi::path_of_uri(resource_location ? resource_location : ""))
        .release();
  } catch (const std::exception& exc) {
    return refuse(exc.what());
  }
}

void fmi2FreeInstance(fmi2Component c) { delete slave(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real start,
                               fmi2Boolean, fmi2Real) {
  return guarded(c, [&](Slave& s) { return s.setup_experiment(start); });
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, [&](Slave& s) { return s.enter_initialization(); });
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, [&](Slave& s) { return s.exit_initialization(); });
}
fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, [&](Slave& s) { return s.terminate(); });
}
fmi2Status fmi2Reset(fmi2Component c) { return guarded(c, [&](Slave& s) { return s.reset(); }); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
  return guarded(c, [&](Slave& s) { return s.get(vr, n, value); });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
  return guarded(c, [&](Slave& s) { return s.get(vr, n, value, Type::integer); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
  return guarded(c, [&](Slave& s) { return s.get(vr, n, value, Type::boolean); });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
  return guarded(c, [&](Slave& s) { return s.get(vr, n, value); });
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
  return guarded(c, [&](Slave& s) { return s.set(vr, n, value); });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer value[]) {
  return guarded(c, [&](Slave& s) { return s.set(vr, n, value, Type::integer); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean value[]) {
  return guarded(c, [&](Slave& s) { return s.set(vr, n, value, Type::boolean); });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String value[]) {
  return guarded(c, [&](Slave& s) { return s.set(vr, n, value); });
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) { return unsupported(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return unsupported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return unsupported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return unsupported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {
  return unsupported(c, "fmi2GetDirectionalDerivative");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                       const fmi2Integer[], const fmi2Real[]) {
  return unsupported(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2Integer[], fmi2Real[]) {
  return unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean) {
  return guarded(c, [&](Slave& s) { return s.do_step(t, h); });
}
fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep (steps are synchronous)"); }

// Steps are synchronous: no status of a pending step exists (FMI 2.0 section 4.2.3)
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind, fmi2Real*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind, fmi2Boolean*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}

}  // extern "C"
