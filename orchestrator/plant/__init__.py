"""PyBullet plant: the scenario's terrain as static boxes and the robot on joint position servos."""
from .measurement import Measurement
from .plant import PybulletPlant

__all__ = ["Measurement", "PybulletPlant"]
