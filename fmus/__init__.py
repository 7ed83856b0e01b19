"""The controller components and their FMI layer.

planner/, mpc/, kinematics/ and estimator/ (the state estimator: sensor readings in, the state
the others read out) are the Python sides of the cores (no FMI): each calls its C++ core in
native/ through ismpc._native, and the MPC, kinematics and estimator keep a Python twin of it as
the tests' reference. native/ holds the C++ cores, their nanobind bindings and the four FMUs'
FMI 2.0 functions (native/fmi/). common/ holds the plan and terrain types and the error classes
they share; fmi/ holds the variable tables, codecs and the FMU build. The cores import common/
and nothing of the orchestrator.
"""
