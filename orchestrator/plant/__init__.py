"""The plants the controllers run against: PyBullet (plant.py, robot.py, world.py,
measurement.py, actuators.py: the drives, stats.py: per-step statistics, model_error.py: the
robustness bench's mass and CoM errors, sensors.py: encoders, IMU and ankle force/torque
readings) and, behind one interface with it, the MPC's point-mass model (adapters.py, which runs
the sensors through the state estimator: ismpc.fmus.estimator in-process, or the chain's
estimator.fmu); mpc_state.py is the CoM state the MPC starts each
tick from.

May import the cores (ismpc.fmus.*), ismpc.robots and orchestrator.config; never the co-simulation, the runner or the log.
"""
from ismpc.orchestrator.plant.measurement import Measurement
from ismpc.orchestrator.plant.plant import PybulletPlant

__all__ = ["Measurement", "PybulletPlant"]
