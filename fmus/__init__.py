"""The controller components, each a pure core with a thin FMU adapter, and their FMI layer.

planner/, mpc/, kinematics/ and estimator/ (the state estimator: sensor readings in, the state
the others read out) are the cores (plain Python and numpy, no FMI); each has one
fmu_adapter.py that maps FMI variables onto it. common/ holds the plan and terrain types and the
error classes they share; fmi/ holds the variable tables, codecs and the FMU build. The cores
import common/ and nothing of the orchestrator.
"""
