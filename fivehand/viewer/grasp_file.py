"""Grasp and configuration files that ``fivehand view`` reads.

A **grasp file** is JSON::

    {
      "q": [25 joint angles, rad],          # or {"index_mcp_flex": 0.5, ...}
      "object": {"type": "cylinder", "radius": 0.02, "height": 0.1,
                 "pose": {"position": [0.1, 0, -0.04], "quaternion": [0, 0, 0, 1]}},
      "contacts_frame": "wrist",            # or "object"
      "mu": 0.5,                            # optional: draws friction cones
      "contacts": [{"position": [x, y, z], "normal": [nx, ny, nz], "force": [fx, fy, fz]}]
    }

* ``q`` (required): a list of 25 angles [rad] in fivehand's documentation
  order :data:`fivehand.names.JOINTS` (thumb, index, middle, ring, little),
  or a ``{joint name: angle}`` dict (joints not named stay 0). Every angle must
  lie within the hand's joint limits.
* ``object`` (optional): see :mod:`fivehand.viewer.objects`; its pose is in
  the wrist frame; a mesh ``path`` is relative to the grasp file.
* ``contacts`` (optional): ``position`` [m]; ``normal`` pointing into the
  object; ``force`` [N] the finger applies (optional, drawn as an arrow);
  ``mu`` per contact (optional, overrides the top-level ``mu``). They are in
  the wrist frame, or in the object frame when ``contacts_frame`` is
  ``"object"`` (as :class:`fivehand.grasp.contact.Contact` stores them).

A **configuration file** (``--q FILE``) holds just the ``q`` value (a list or a
dict), or an object with a ``q`` key (so a grasp file also works).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import FivehandError, InvalidParameter, UnknownName
from ..names import JOINTS
from ..validation import choice, number_in_range
from .markers import points_array
from .objects import SceneObject, parse_object


class InputFileError(FivehandError, ValueError):
    """An input file cannot be read or does not hold what it should.

    Attributes:
        path: The file.
        reason: What is wrong, and what was expected.
    """

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


@dataclass(frozen=True, eq=False)
class GraspFile:
    """A validated grasp file.

    Attributes:
        q: Configuration (25,) [rad], Pinocchio order.
        object: The object, or None.
        points: Contact points (N, 3) [m], wrist frame (N may be 0).
        normals: Unit normals into the object (N, 3).
        forces: Contact forces (N, 3) [N], or None when no contact gives one.
        mu: Friction coefficients (N,), or None when none is given.
    """

    q: np.ndarray
    object: SceneObject | None
    points: np.ndarray
    normals: np.ndarray
    forces: np.ndarray | None
    mu: np.ndarray | None


def read_json(path: str | Path) -> Any:
    """The JSON value in ``path``; :class:`InputFileError` if unreadable or not JSON."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(path, f"cannot read: {getattr(exc, 'strerror', None) or exc}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputFileError(path, f"not valid JSON: {exc}") from None


def parse_q(hand, value: Any) -> np.ndarray:
    """Configuration (25,) [rad], Pinocchio order, from a JOINTS-ordered list or a dict.

    Raises InvalidParameter / UnknownName naming the joint and its limits.
    """
    if isinstance(value, Mapping):
        angles = {}
        for name, a in value.items():
            if name not in hand.q_index:
                raise UnknownName("joint", name, JOINTS)
            angles[name] = a
    elif isinstance(value, list):
        if len(value) != len(JOINTS):
            raise InvalidParameter("len(q)", len(value), f"{len(JOINTS)} joint angles [rad] in fivehand.names.JOINTS order")
        angles = dict(zip(JOINTS, value))
    else:
        raise InvalidParameter("q", value, f"a list of {len(JOINTS)} angles [rad] or a {{joint: angle}} dict")
    lower, upper = hand.lower, hand.upper
    checked = {}
    for name, a in angles.items():
        i = hand.q_index[name]
        checked[name] = number_in_range(name, a, lower[i], upper[i], "rad",
                                        hint=f"[{math.degrees(lower[i]):g}, {math.degrees(upper[i]):g}] deg")
    return hand.q_from_angles(checked)


def _wrap(path, fn, *args):
    """Run ``fn``; re-raise a validation error as an InputFileError naming ``path``."""
    try:
        return fn(*args)
    except (InvalidParameter, UnknownName) as exc:
        raise InputFileError(path, str(exc)) from None


def load_q(hand, path: str | Path) -> np.ndarray:
    """The configuration in a ``--q`` file (see module doc), shape (25,) [rad]."""
    data = read_json(path)
    if isinstance(data, Mapping) and "q" in data:
        data = data["q"]
    return _wrap(path, parse_q, hand, data)


def load_grasp(hand, path: str | Path) -> GraspFile:
    """Read and validate a grasp file (see module doc) for ``hand``."""
    data = read_json(path)
    if not isinstance(data, Mapping) or "q" not in data:
        raise InputFileError(path, "expected a JSON object with at least a 'q' key")
    return _wrap(path, parse_grasp, hand, data, Path(path).parent)


def parse_grasp(hand, data: Mapping[str, Any], base_dir: str | Path = ".") -> GraspFile:
    """Validate a grasp dict (the content of a grasp file) for ``hand``."""
    q = parse_q(hand, data["q"])
    obj = parse_object(data["object"], base_dir) if data.get("object") is not None else None
    frame = choice("contacts_frame", data.get("contacts_frame", "wrist"), ("wrist", "object"))
    contacts = data.get("contacts", [])
    if not isinstance(contacts, list) or not all(isinstance(c, Mapping) for c in contacts):
        raise InvalidParameter("contacts", contacts, "a list of {position, normal, force?, mu?} objects")
    n = len(contacts)
    points = points_array("contacts.position", [c.get("position") for c in contacts] or np.zeros((0, 3)), n)
    normals = points_array("contacts.normal", [c.get("normal") for c in contacts] or np.zeros((0, 3)), n)
    lengths = np.linalg.norm(normals, axis=1)
    if np.any(lengths < 1e-9):
        raise InvalidParameter("contacts.normal", normals.tolist(), "non-zero vectors")
    normals = normals / lengths[:, None]
    forces = None
    if any("force" in c for c in contacts):
        forces = points_array("contacts.force", [c.get("force", [0, 0, 0]) for c in contacts], n)
    mu = None
    if "mu" in data or any("mu" in c for c in contacts):
        mu = np.array([number_in_range("mu", c.get("mu", data.get("mu", 0.0)), 0.0, 10.0) for c in contacts])
    if frame == "object":
        if obj is None:
            raise InvalidParameter("contacts_frame", frame, "'wrist' when there is no object")
        R, t = obj.pose[:3, :3], obj.pose[:3, 3]
        points = points @ R.T + t
        normals = normals @ R.T
        forces = None if forces is None else forces @ R.T
    return GraspFile(q, obj, points, normals, forces, mu)
