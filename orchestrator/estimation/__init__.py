"""The state estimator: what the controllers read of the robot, from its sensors alone.

leg_kinematics.py: the base position, sole poses and whole-body CoM from the IMU orientation,
the joint encoders and the feet bearing load (not slipping, resting on the terrain map);
com_filter.py: a Kalman filter per axis on the CoM state (Newton's law with the measured ground
force, or the VH-IP with the measured CoP, horizontally; the measured vertical force
vertically); estimator.py: both over one control period's SensorReadings
(orchestrator/plant/sensors.py), giving an Estimate.

The cores (leg_kinematics.py, com_filter.py) import numpy, pinocchio and the gravity constant of
ismpc.fmus.mpc.params only; estimator.py also ismpc.fmus.common. Nothing here imports PyBullet,
the plant, the co-simulation, the runner or the log: the readings and the terrain map come in
as arguments.
"""
from ismpc.orchestrator.estimation.estimator import Estimate, StateEstimator

__all__ = ["Estimate", "StateEstimator"]
