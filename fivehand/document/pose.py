"""A rigid placement in files: ``{"position": [x, y, z], "quaternion_xyzw": [x, y, z, w]}``.

``position`` [m] is the origin of the placed frame (an object's) in the
parent frame (the hand's wrist frame); ``quaternion_xyzw`` its orientation,
a unit quaternion with the scalar **last** (the order of SciPy's
``Rotation.as_quat`` and of Eigen's/Pinocchio's coefficient storage). The pose
maps object-frame coordinates to the parent frame: ``p_wrist = R p_object + t``.
In code a pose is a 4x4 homogeneous matrix.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from .._util.errors import InvalidParameter
from .._util.input_limits import MAX_QUATERNION_COMPONENT
from .validate import Coordinate, FileModel

#: Largest accepted ``| |q| - 1 |`` of a quaternion; it is then normalised (4-digit hand-written ones pass).
QUATERNION_TOL = 1e-3


class PoseModel(FileModel):
    """An object's placement in the wrist frame (see :mod:`fivehand.document.pose`)."""

    position: Annotated[list[Coordinate], Field(min_length=3, max_length=3, description="origin [m]")]
    quaternion_xyzw: Annotated[
        list[Annotated[float, Field(ge=-MAX_QUATERNION_COMPONENT, le=MAX_QUATERNION_COMPONENT)]],
        Field(min_length=4, max_length=4, description="unit quaternion, scalar last"),
    ]


def pose_matrix(pose: PoseModel, name: str = "object_pose") -> np.ndarray:
    """The 4x4 transform of a validated pose; the quaternion must be unit (within QUATERNION_TOL)."""
    from scipy.spatial.transform import Rotation

    quat = np.asarray(pose.quaternion_xyzw, dtype=float)
    if abs(np.linalg.norm(quat) - 1.0) > QUATERNION_TOL:
        raise InvalidParameter(
            f"{name}.quaternion_xyzw", pose.quaternion_xyzw, "a unit quaternion [x, y, z, w] (norm 1 within 1e-3)"
        )
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(quat / np.linalg.norm(quat)).as_matrix()
    T[:3, 3] = pose.position
    return T


def pose_dict(T: Any) -> dict[str, list[float]]:
    """The file form of a 4x4 rigid transform ``T`` (see module doc).

    Raises:
        InvalidParameter: ``T`` is not a finite rigid transform.
    """
    from scipy.spatial.transform import Rotation

    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InvalidParameter("object_pose", T.tolist() if T.size < 32 else T.shape, "a finite 4x4 transform")
    R = T[:3, :3]
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-6) and np.linalg.det(R) > 0 and np.allclose(T[3], [0, 0, 0, 1])):
        raise InvalidParameter("object_pose", T.tolist(), "a rigid transform (rotation block, last row 0 0 0 1)")
    return {
        "position": [float(x) for x in T[:3, 3]],
        "quaternion_xyzw": [float(x) for x in Rotation.from_matrix(R).as_quat()],
    }
