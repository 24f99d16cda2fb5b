"""kinspline: interpolation of 3-D rigid-body kinematics (Coburn & Crisco's method and its fixes).

Poses (rotation + translation) known at a few, possibly irregular, parameter values are turned
into a smooth motion through every key, with analytic angular and linear velocities.

Conventions: a pose maps body coordinates to global ones, ``x_global = R x_body + d``;
quaternions are **scalar first** ``(w, x, y, z)``; angles in radians (option angles in degrees,
as on the command line); derivatives per unit of the parameter; lengths in the caller's units.

Main entry points
-----------------
Spline
    Build once from keys, evaluate at any parameters: ``quat, trans = spline(t)``.
helical_axes
    The paper's helical axes of motion (φ, n, t_ham, Q_L) of a series of poses.
validate
    The paper's gold-standard study (keep every K-th pose, interpolate the rest, compare).
read_table, write_table, markers_to_poses, read_bvh
    Pose tables (CSV), C3D/TRC marker clusters to poses, BVH joints.
fill_markers
    Marker gaps of a C3D/TRC trial filled from each cluster's rigid-body pose spline.
map_trials
    A function over many trials on a Dask cluster (``dask.distributed``).
kinspline.scipy
    ``RotationSpline`` and ``Slerp``, drop-in replacements for scipy's.

Every error is a subclass of :class:`KinsplineError`, itself a ``ValueError``.
"""

from __future__ import annotations

from . import _kinspline
from ._kinspline import (
    AXIS_MIN_ANGLE_DEG,
    C2NotConvergedError,
    DegenerateTangentError,
    HalfTurnError,
    InvalidPeriodError,
    KinsplineError,
    LengthMismatchError,
    NanQueryError,
    NonFiniteError,
    NotClosingError,
    NotIncreasingError,
    NotRotationError,
    NotUnitQuaternionError,
    OptionError,
    OutOfRangeError,
    ReadError,
    ReferenceOutOfRangeError,
    ShapeError,
    SingularSystemError,
    Spline,
    TooFewKeysError,
    TooLargeError,
    UnsupportedError,
    ZeroQuaternionError,
    __version__,
    fill_markers,
    helical_axes,
    markers_to_poses,
    read_bvh,
    read_table,
    write_table,
)
from ._study import Study, validate
from ._trials import map_trials

__all__ = [
    "AXIS_MIN_ANGLE_DEG",
    "C2NotConvergedError",
    "DegenerateTangentError",
    "HalfTurnError",
    "InvalidPeriodError",
    "KinsplineError",
    "LengthMismatchError",
    "NanQueryError",
    "NonFiniteError",
    "NotClosingError",
    "NotIncreasingError",
    "NotRotationError",
    "NotUnitQuaternionError",
    "OptionError",
    "OutOfRangeError",
    "ReadError",
    "ReferenceOutOfRangeError",
    "ShapeError",
    "SingularSystemError",
    "Spline",
    "Study",
    "TooFewKeysError",
    "TooLargeError",
    "UnsupportedError",
    "ZeroQuaternionError",
    "__version__",
    "fill_markers",
    "helical_axes",
    "map_trials",
    "markers_to_poses",
    "read_bvh",
    "read_table",
    "validate",
    "write_table",
]

# The compiled classes report the public package as their home (for help() and reprs).
for _name in __all__:
    _obj = globals()[_name]
    if isinstance(_obj, type) and _obj.__module__ in ("kinspline", "builtins"):
        try:
            _obj.__module__ = "kinspline"
        except (AttributeError, TypeError):
            pass
del _name, _obj
