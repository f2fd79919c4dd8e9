"""Built-in models, built through the library like any user model."""

from kane._kane import SpaceRobot, run_space_robot_cases, space_robot

__all__ = ["SpaceRobot", "run_space_robot_cases", "space_robot"]
