"""kane: rigid multibody dynamics by Kane's method, from Python.

Models come from URDF files (:func:`load_urdf`), from a
:class:`ModelBuilder`, or from :mod:`kane.models`. Every evaluation takes
float64 array-likes (C or F order) and returns new numpy arrays; errors are
``ValueError`` (shapes, dtypes, options) or a subclass of :class:`kane.Error`
carrying the library's message.

Conventions: a free joint's q is (position, quaternion (w, x, y, z)), its u
the origin's velocity in world components then the angular velocity in body
components; SI units throughout.
"""

from kane._kane import (
    BuildError,
    CompliantContact,
    Constant,
    ConstraintError,
    Error,
    EvalError,
    ImpactError,
    ImpactLimit,
    ImpactSolution,
    Model,
    ModelBuilder,
    OdeError,
    OneMinusCos,
    PointContact,
    Polynomial,
    Sinusoid,
    Solution,
    SpaceRobot,
    SpringDamperLimit,
    Trajectory,
    UrdfError,
    __version__,
    generalized_gravity,
    inverse_dynamics,
    inverse_dynamics_derivatives,
    load_urdf,
    load_urdf_string,
    retract,
    rnea,
    simulate,
    simulate_batch,
    simulate_with_impacts,
    udot_derivatives,
)
from kane._kane import (  # frames, Jacobians, centroidal quantities
    center_of_mass,
    centroidal_momentum,
    centroidal_momentum_matrix,
    com_jacobian,
    frame_bias_acceleration,
    frame_jacobian,
    frame_names,
    frame_pose,
    frame_velocity,
)
from kane import models

__all__ = [
    "BuildError",
    "CompliantContact",
    "Constant",
    "ConstraintError",
    "Error",
    "EvalError",
    "ImpactError",
    "ImpactLimit",
    "ImpactSolution",
    "Model",
    "ModelBuilder",
    "OdeError",
    "OneMinusCos",
    "PointContact",
    "Polynomial",
    "Sinusoid",
    "Solution",
    "SpaceRobot",
    "SpringDamperLimit",
    "Trajectory",
    "UrdfError",
    "__version__",
    "generalized_gravity",
    "inverse_dynamics",
    "inverse_dynamics_derivatives",
    "load_urdf",
    "load_urdf_string",
    "models",
    "retract",
    "rnea",
    "simulate",
    "simulate_batch",
    "simulate_with_impacts",
    "udot_derivatives",
    "center_of_mass",
    "centroidal_momentum",
    "centroidal_momentum_matrix",
    "com_jacobian",
    "frame_bias_acceleration",
    "frame_jacobian",
    "frame_names",
    "frame_pose",
    "frame_velocity",
]
