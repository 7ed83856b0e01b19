"""The plants the controllers run against: PyBullet (plant.py, robot.py, world.py,
measurement.py) and, behind one interface with it, the MPC's point-mass model (adapters.py);
mpc_state.py is the CoM state the MPC starts each tick from.

May import the cores (ismpc.fmus.*), ismpc.robots and orchestrator.config; never the
co-simulation, the runner or the log.
"""
from ismpc.orchestrator.plant.measurement import Measurement
from ismpc.orchestrator.plant.plant import PybulletPlant

__all__ = ["Measurement", "PybulletPlant"]
