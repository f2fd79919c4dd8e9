"""Built-in models, built through the library like any user model."""

from kane._kane import SpaceRobot, space_robot

__all__ = ["SpaceRobot", "space_robot"]
