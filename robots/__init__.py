"""Robot models (the project's own URDFs) and their defaults: load_robot(name) -> RobotSpec."""
from .spec import ROBOT_NAMES, RobotSpec, load_robot

__all__ = ["ROBOT_NAMES", "RobotSpec", "load_robot"]
