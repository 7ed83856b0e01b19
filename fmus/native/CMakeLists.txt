# Native cores of ismpc, their FMI 2.0 co-simulation FMUs and their Python bindings (C++17).
#
#   cmake -S fmus/native -B build -DFMI2_INCLUDE_DIR=<folder with fmi2Functions.h> && cmake --build build
#
# ismpc.fmus.fmi.native_build runs this with the FMI headers that FMPy ships. Each FMU binary
# links the C++ runtime statically: it needs only the C library of the host. The FMU targets
# are built only when FMI2_INCLUDE_DIR is given.
#
# pip install (scikit-build-core, pyproject.toml) configures this same project with SKBUILD set:
# it then builds the Python extension module ismpc._native (nanobind, bindings/python), the
# cores that ismpc.fmus.planner calls, and installs it at the root of the ismpc package.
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

if(FMI2_INCLUDE_DIR)
  add_library(ismpc_fmi STATIC src/fmi/slave.cpp src/fmi/json.cpp src/fmi/terrain_text.cpp)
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
endif()

# the Python extension module ismpc._native: only when pip (scikit-build-core) builds the package
if(SKBUILD)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_native NB_STATIC bindings/python/native.cpp bindings/python/planner.cpp)
  target_link_libraries(_native PRIVATE ismpc_planner_core)
  install(TARGETS _native LIBRARY DESTINATION ismpc)
endif()
