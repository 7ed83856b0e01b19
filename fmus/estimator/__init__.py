"""The state estimator: what the controllers read of the robot, from its sensors alone.

readings.py: SensorReadings, one control period's encoders, waist IMU and ankle force/torque
sensors (the estimator's input); leg_kinematics.py: the base position, sole poses and whole-body
CoM from the IMU orientation, the joint encoders and the feet bearing load (not slipping,
resting on the terrain map); com_filter.py: a Kalman filter per axis on the CoM state (Newton's
law with the measured ground force, or the VH-IP with the measured CoP, horizontally; the
measured vertical force vertically); estimator.py: both over one period's SensorReadings,
giving an Estimate. The estimate is the C++ core's (fmus/native/src/estimator, the same steps,
also estimator.fmu's: fmus/native/fmi/estimator_fmu.cpp, variables ismpc.fmus.fmi.estimator_io;
native_core.py: the conversions to it, model_data.py: the robot model as the plain data it
builds its Pinocchio model from), the Python modules above its reference.

May import numpy, pinocchio, ismpc.fmus.common and ismpc._native only. Nothing here imports
PyBullet or the orchestrator: the readings and the terrain map come in as arguments.
"""
from ismpc.fmus.estimator.estimator import Estimate, StateEstimator
from ismpc.fmus.estimator.readings import SensorReadings

__all__ = ["Estimate", "SensorReadings", "StateEstimator"]
