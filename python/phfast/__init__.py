"""phfast: Rust-accelerated Pythagorean-hodograph (PH) path planning.

Planar PH quintics with exact arc length, curvature, bending energy and
curvature bound, first-order Hermite interpolation between poses, and batch
APIs over numpy arrays. Units: metres, radians, 1/m.

Quick tour::

    import phfast
    start = phfast.Pose.from_degrees(14, 6, 60)
    goal = phfast.Pose.from_degrees(17, 40, 60)
    c = phfast.PHQuintic.from_poses(start, goal)
    c.length, c.max_curvature, c.bending_energy
"""

from __future__ import annotations

from .errors import InvalidInputError, PhFastError
from ._core import (
    PARALLEL_THRESHOLD,
    PHQuintic,
    Pose,
    QuinticBatch,
    hermite_batch,
    poses_batch,
)

__all__ = [
    "PARALLEL_THRESHOLD",
    "InvalidInputError",
    "PHQuintic",
    "PhFastError",
    "Pose",
    "QuinticBatch",
    "hermite_batch",
    "poses_batch",
]

__version__ = "0.1.0"
