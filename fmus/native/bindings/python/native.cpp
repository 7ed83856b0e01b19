// The Python extension module ismpc._native: the C++ cores of fmus/native, bound with nanobind.
//
// Plain values cross the boundary (floats, strings, tuples, lists); ismpc.fmus.planner._convert
// turns them into the Python dataclasses (ismpc.fmus.common.plan, terrain) and back. The cores'
// ConfigError and PlanError are raised as ismpc.fmus.common.errors.ConfigError and PlanError
// with the same message.
#include <nanobind/nanobind.h>

#include "ismpc/common/plan.hpp"

namespace nb = nanobind;

void bind_planner(nb::module_& m);
void bind_mpc(nb::module_& m);
void bind_estimator(nb::module_& m);
void bind_kinematics(nb::module_& m);

namespace {

void raise_ismpc_error(const char* name, const char* what) {
  nb::object cls = nb::module_::import_("ismpc.fmus.common.errors").attr(name);
  PyErr_SetString(cls.ptr(), what);
}

}  // namespace

NB_MODULE(_native, m) {
  m.doc() = "The C++ cores of ismpc (fmus/native): the footstep planner (submodule planner) and the "
            "IS-MPC (submodule mpc), the state estimator (submodule estimator), the whole-body IK "
            "(submodule kinematics)";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const ismpc::ConfigError& e) {
      raise_ismpc_error("ConfigError", e.what());
    } catch (const ismpc::PlanError& e) {
      raise_ismpc_error("PlanError", e.what());
    }
  });
  nb::module_ planner = m.def_submodule("planner", "The footstep planner core (paper section 6)");
  bind_planner(planner);
  nb::module_ mpc = m.def_submodule("mpc", "The two-stage IS-MPC core (paper sections 3, 5, 9)");
  bind_mpc(mpc);
  nb::module_ estimator = m.def_submodule("estimator", "The state estimator core (CoM filter, leg kinematics)");
  bind_estimator(estimator);
  nb::module_ kinematics = m.def_submodule("kinematics", "The kinematic controller core and its whole-body IK");
  bind_kinematics(kinematics);
}
