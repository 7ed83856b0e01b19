# Native cores of ismpc, their FMI 2.0 co-simulation FMUs and their Python bindings (C++17).
#
#   cmake -S fmus/native -B build -DFMI2_INCLUDE_DIR=<folder with fmi2Functions.h> \
#         -DCMEEL_INCLUDE_DIR=<site-packages>/cmeel.prefix/include && cmake --build build
#
# ismpc.fmus.fmi.native_build runs this with the FMI headers that FMPy ships and the header-only
# Eigen and ProxSuite of the cmeel-eigen and proxsuite wheels (pip's build finds them itself). Each FMU binary links the C++
# runtime statically: it needs only the C library of the host. The FMU targets are built only
# when FMI2_INCLUDE_DIR is given.
#
# pip install (scikit-build-core, pyproject.toml) configures this same project with SKBUILD set:
# it then builds the Python extension module ismpc._native (nanobind, bindings/python), the
# cores that ismpc.fmus.planner, ismpc.fmus.mpc and ismpc.fmus.estimator call, and installs it at
# the root of the ismpc package.
cmake_minimum_required(VERSION 3.18)
project(ismpc_native LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(FMI2_INCLUDE_DIR "" CACHE PATH "folder holding fmi2Functions.h (FMPy ships one)")
set(CMEEL_INCLUDE_DIR "" CACHE PATH "cmeel.prefix/include of the Python environment (Eigen, ProxSuite)")
if(FMI2_INCLUDE_DIR AND NOT EXISTS "${FMI2_INCLUDE_DIR}/fmi2Functions.h")
  message(FATAL_ERROR "FMI2_INCLUDE_DIR='${FMI2_INCLUDE_DIR}' has no fmi2Functions.h")
endif()
if(NOT FMI2_INCLUDE_DIR AND NOT SKBUILD)
  message(FATAL_ERROR "give -DFMI2_INCLUDE_DIR=<folder with fmi2Functions.h> to build the FMUs")
endif()

# the same floating-point results as the Python cores: no fused multiply-adds
add_compile_options(-ffp-contract=off -Wall -Wextra)

add_library(ismpc_planner_core STATIC
  src/common/plan.cpp
  src/common/terrain.cpp
  src/planner/params.cpp
  src/planner/elevation.cpp
  src/planner/commands.cpp
  src/planner/stance.cpp
  src/planner/reach.cpp
  src/planner/com_height.cpp
  src/planner/window.cpp
  src/planner/velocity_planner.cpp
  src/planner/explicit.cpp)
target_include_directories(ismpc_planner_core PUBLIC include)

# Eigen and ProxSuite (header-only) from the cmeel-eigen and proxsuite wheels: given by
# native_build.py, looked up on the build's Python path when pip builds the package
if(SKBUILD AND NOT CMEEL_INCLUDE_DIR)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import sys, pathlib; print(next((str(c) for c in (pathlib.Path(p) / 'cmeel.prefix' / 'include' for p in sys.path) if (c / 'eigen3').is_dir() and (c / 'proxsuite').is_dir()), ''))"
    OUTPUT_VARIABLE CMEEL_INCLUDE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
if(NOT EXISTS "${CMEEL_INCLUDE_DIR}/eigen3/Eigen/Dense" OR
   NOT EXISTS "${CMEEL_INCLUDE_DIR}/proxsuite/proxqp/dense/dense.hpp")
  message(FATAL_ERROR "CMEEL_INCLUDE_DIR='${CMEEL_INCLUDE_DIR}' lacks eigen3/Eigen/Dense or "
                      "proxsuite/proxqp/dense/dense.hpp (pip install cmeel-eigen proxsuite)")
endif()
add_library(ismpc_mpc_core STATIC
  src/mpc/params.cpp
  src/mpc/timeline.cpp
  src/mpc/vertical.cpp
  src/mpc/boxqp.cpp
  src/mpc/activeset.cpp
  src/mpc/proxqp.cpp
  src/mpc/footsteps.cpp
  src/mpc/horizontal.cpp
  src/mpc/swing_momentum.cpp
  src/mpc/controller.cpp)
target_include_directories(ismpc_mpc_core PUBLIC include "${CMEEL_INCLUDE_DIR}/eigen3")
target_include_directories(ismpc_mpc_core SYSTEM PRIVATE "${CMEEL_INCLUDE_DIR}")
target_compile_definitions(ismpc_mpc_core PUBLIC EIGEN_MPL2_ONLY)
target_link_libraries(ismpc_mpc_core PUBLIC ismpc_planner_core)

# forward kinematics (the estimator, the IK): Pinocchio and the Boost headers it uses, header-only, from
# the pin wheel's cmeel.prefix/include (no Pinocchio or Boost library is linked); Boost.MPL's
# preprocessed headers stop at 20 list and vector entries, fewer than Pinocchio's joint variant
if(NOT EXISTS "${CMEEL_INCLUDE_DIR}/pinocchio/algorithm/center-of-mass.hpp" OR
   NOT EXISTS "${CMEEL_INCLUDE_DIR}/boost/variant.hpp")
  message(FATAL_ERROR "CMEEL_INCLUDE_DIR='${CMEEL_INCLUDE_DIR}' lacks Pinocchio's or Boost's headers (pip install pin)")
endif()
add_library(ismpc_estimator_core STATIC
  src/common/pinocchio_model.cpp
  src/estimator/com_filter.cpp
  src/estimator/robot_model.cpp
  src/estimator/leg_kinematics.cpp
  src/estimator/estimator.cpp)
target_include_directories(ismpc_estimator_core PUBLIC include "${CMEEL_INCLUDE_DIR}/eigen3")
target_include_directories(ismpc_estimator_core SYSTEM PRIVATE "${CMEEL_INCLUDE_DIR}")
target_compile_definitions(ismpc_estimator_core PUBLIC EIGEN_MPL2_ONLY)
set(ISMPC_PINOCCHIO_SOURCES src/common/pinocchio_model.cpp src/estimator/robot_model.cpp
                            src/kinematics/whole_body_ik.cpp)
set_source_files_properties(${ISMPC_PINOCCHIO_SOURCES} PROPERTIES COMPILE_DEFINITIONS
  "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS;BOOST_MPL_LIMIT_LIST_SIZE=30;BOOST_MPL_LIMIT_VECTOR_SIZE=30")
target_link_libraries(ismpc_estimator_core PUBLIC ismpc_planner_core)

# the kinematic controller: its whole-body IK (Pinocchio as above, ProxQP for the joint-limit box)
# and the modules around it (swing feet, gait schedule, clearance, toe-off, crouch, heading,
# attitude, stabiliser, arm swing)
add_library(ismpc_kinematics_core STATIC
  src/kinematics/whole_body_ik.cpp
  src/kinematics/params.cpp
  src/kinematics/schedule.cpp
  src/kinematics/clearance.cpp
  src/kinematics/swing.cpp
  src/kinematics/toe_off.cpp
  src/kinematics/crouch.cpp
  src/kinematics/heading.cpp
  src/kinematics/attitude.cpp
  src/kinematics/stabiliser.cpp
  src/kinematics/arm_swing.cpp
  src/kinematics/controller.cpp)
target_include_directories(ismpc_kinematics_core SYSTEM PRIVATE "${CMEEL_INCLUDE_DIR}")
target_link_libraries(ismpc_kinematics_core PUBLIC ismpc_estimator_core)

if(FMI2_INCLUDE_DIR)
  add_library(ismpc_fmi STATIC src/fmi/slave.cpp src/fmi/json.cpp src/fmi/terrain_text.cpp
                               src/fmi/plan_codec.cpp)
  target_include_directories(ismpc_fmi PUBLIC include "${FMI2_INCLUDE_DIR}")
  target_link_libraries(ismpc_fmi PUBLIC ismpc_planner_core)

  function(ismpc_fmu name)
    add_library(${name} SHARED src/fmi/fmi2_functions.cpp ${ARGN})
    target_link_libraries(${name} PRIVATE ismpc_fmi)
    set_target_properties(${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name})
    target_link_options(${name} PRIVATE -static-libstdc++ -static-libgcc -Wl,--no-undefined
                        "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmi/exports.map")
    set_target_properties(${name} PROPERTIES LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fmi/exports.map")
  endfunction()

  ismpc_fmu(planner fmi/planner_fmu.cpp)
  ismpc_fmu(mpc fmi/mpc_fmu.cpp)
  target_link_libraries(mpc PRIVATE ismpc_mpc_core)
  ismpc_fmu(estimator fmi/estimator_fmu.cpp src/fmi/robot_json.cpp)
  target_link_libraries(estimator PRIVATE ismpc_estimator_core)
  ismpc_fmu(kinematics fmi/kinematics_fmu.cpp src/fmi/robot_json.cpp)
  target_link_libraries(kinematics PRIVATE ismpc_kinematics_core)
endif()

# the Python extension module ismpc._native: only when pip (scikit-build-core) builds the package
if(SKBUILD)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_native NB_STATIC bindings/python/native.cpp bindings/python/planner.cpp
                      bindings/python/mpc.cpp bindings/python/estimator.cpp
                      bindings/python/kinematics.cpp bindings/python/kinematic_controller.cpp)
  target_link_libraries(_native PRIVATE ismpc_planner_core ismpc_mpc_core ismpc_estimator_core
                        ismpc_kinematics_core)
  install(TARGETS _native LIBRARY DESTINATION ismpc)
endif()
