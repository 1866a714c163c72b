"""The :class:`Hand`: a rendered URDF turned into Pinocchio models.

``load_hand(hl=0.19, hb=0.09)`` renders the xacro template (cached), builds the
Pinocchio ``Model`` and the collision and visual ``GeometryModel`` s, and
records which joints and frames belong to which finger.

Pinocchio orders the configuration vector by its own traversal of the URDF
(fingers alphabetically: index, little, middle, ring, thumb). Use
:attr:`Hand.q_index` or :meth:`Hand.q_from_angles` rather than hard-coded
positions.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from .._util.errors import InvalidParameter, ModelError, UnknownName
from .names import FINGER_JOINTS, FINGER_SEGMENTS, FINGERS, JOINTS, ROOT_LINK, tip_frame
from .parameters import HandParameters
from .render import render_urdf
from .self_collision import PALM_LINKS, DisabledPair, KinematicTree, disabled_pairs, disabled_set

__all__ = ["Hand", "hand_from_urdf", "load_hand", "shared_hand", "rest_overlap", "PALM_LINKS"]


@dataclass(frozen=True, eq=False)
class Hand:
    """One hand: its parameters, URDF and Pinocchio models.

    Attributes:
        params: The validated parameters it was built from.
        urdf: The URDF text.
        model: Pinocchio kinematic model, nq = nv = 25, root frame ``wrist``.
        collision_model: Collision geometry, with the self-collision pairs that
            are checked: every pair of geometries on different links and joints
            whose links are not in :attr:`disabled_pairs` (rules in
            :mod:`fivehand.hand.self_collision`).
        visual_model: Visual geometry (the same primitives).
        finger_joint_ids: ``{finger: (joint id, ...)}`` Pinocchio joint ids in
            chain order.
        tip_frame_ids: ``{finger: frame id}`` of the ``{finger}_tip`` frames.
        q_index: ``{joint name: index in q}``.
        disabled_pairs: The link pairs never checked, each with its reason
            (the SRDF's ``disable_collisions`` and the MJCF's contact excludes).
    """

    params: HandParameters
    urdf: str
    model: pin.Model
    collision_model: pin.GeometryModel
    visual_model: pin.GeometryModel
    finger_joint_ids: Mapping[str, tuple[int, ...]]
    tip_frame_ids: Mapping[str, int]
    q_index: Mapping[str, int]
    disabled_pairs: tuple[DisabledPair, ...] = field(repr=False)
    _link_parent: Mapping[str, str] = field(repr=False)

    @property
    def nq(self) -> int:
        """Number of configuration variables (25)."""
        return self.model.nq

    @property
    def lower(self) -> np.ndarray:
        """Lower joint limits [rad], shape (25,), Pinocchio order."""
        return self.model.lowerPositionLimit.copy()

    @property
    def upper(self) -> np.ndarray:
        """Upper joint limits [rad], shape (25,), Pinocchio order."""
        return self.model.upperPositionLimit.copy()

    @property
    def total_mass(self) -> float:
        """Sum of the link masses [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def finger_q_indices(self, finger: str) -> tuple[int, ...]:
        """Indices in q of ``finger`` 's joints, in chain order."""
        _check_finger(finger)
        return tuple(self.q_index[j] for j in FINGER_JOINTS[finger])

    def q_neutral(self) -> np.ndarray:
        """The neutral configuration (all joints 0: flat hand), shape (25,)."""
        return pin.neutral(self.model)

    def q_from_angles(self, angles: Mapping[str, float], base: np.ndarray | None = None) -> np.ndarray:
        """Configuration with the named joints set to ``angles`` [rad].

        Args:
            angles: ``{joint name: angle}``; joints not named keep ``base``.
            base: Starting configuration, shape (25,); default neutral.
        """
        q = self.q_neutral() if base is None else np.array(base, dtype=float)
        for name, value in angles.items():
            if name not in self.q_index:
                raise UnknownName("joint", name, JOINTS)
            q[self.q_index[name]] = float(value)
        return q

    def check_configuration(self, q: np.ndarray) -> np.ndarray:
        """``q`` as a float array of shape (25,), finite; else InvalidParameter."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.nq,):
            raise InvalidParameter("q.shape", q.shape, f"({self.nq},)")
        if not np.all(np.isfinite(q)):
            raise InvalidParameter("q", q.tolist(), "finite joint angles [rad]")
        return q

    def tip_positions(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Fingertip positions [m] in the wrist frame: ``{finger: (3,)}``."""
        q = self.check_configuration(q)
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, q)
        return {f: data.oMf[i].translation.copy() for f, i in self.tip_frame_ids.items()}

    def link_chain(self, link: str) -> list[str]:
        """Links from ``wrist`` to ``link``, inclusive."""
        if link != ROOT_LINK and link not in self._link_parent:
            raise UnknownName("link", link, sorted(self._link_parent))
        chain = [link]
        while chain[-1] != ROOT_LINK:
            chain.append(self._link_parent[chain[-1]])
        return chain[::-1]

    def segment_links(self, finger: str) -> tuple[str, ...]:
        """Segment links of ``finger``, metacarpal to distal."""
        _check_finger(finger)
        return FINGER_SEGMENTS[finger]


def load_hand(params: HandParameters | None = None, **kwargs: Any) -> Hand:
    """Build the :class:`Hand` for ``params`` (or ``HandParameters(**kwargs)``).

    Examples:
        >>> hand = load_hand(hl=0.19, hb=0.09, side="left")
        >>> hand.model.nq
        25
    """
    if params is None:
        params = HandParameters(**kwargs)
    elif kwargs:
        raise TypeError("pass either params or keyword arguments, not both")
    urdf = render_urdf(params)
    return hand_from_urdf(urdf, params)


@functools.lru_cache(maxsize=16)
def shared_hand(params: HandParameters) -> Hand:
    """The :class:`Hand` for ``params``, built once per process and shared: do not modify it.

    What grasp documents, synthesis and the hold scene use, so that a process builds each hand
    once (:func:`load_hand` builds a new one on every call).
    """
    return load_hand(params)


def hand_from_urdf(urdf: str, params: HandParameters) -> Hand:
    """Build a :class:`Hand` from URDF text rendered for ``params``."""
    try:
        model = pin.buildModelFromXML(urdf)
        collision = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.COLLISION)
        visual = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.VISUAL)
    except (RuntimeError, ValueError) as exc:
        raise ModelError(f"Pinocchio could not load the URDF: {exc}") from exc
    missing = [j for j in JOINTS if not model.existJointName(j)]
    if missing or model.nq != len(JOINTS):
        raise ModelError(f"URDF lacks joints {missing} or has nq={model.nq} != {len(JOINTS)}")

    finger_joint_ids = {f: tuple(model.getJointId(j) for j in FINGER_JOINTS[f]) for f in FINGERS}
    tip_ids = {f: model.getFrameId(tip_frame(f)) for f in FINGERS}
    q_index = {j: model.idx_qs[model.getJointId(j)] for j in JOINTS}
    tree = KinematicTree.from_urdf(urdf)
    disabled = disabled_pairs(tree, rest_overlap(model, collision))
    _add_collision_pairs(collision, disabled)
    return Hand(
        params=params,
        urdf=urdf,
        model=model,
        collision_model=collision,
        visual_model=visual,
        finger_joint_ids=MappingProxyType(finger_joint_ids),
        tip_frame_ids=MappingProxyType(tip_ids),
        q_index=MappingProxyType(q_index),
        disabled_pairs=disabled,
        _link_parent=MappingProxyType(tree.link_parent()),
    )


def _check_finger(finger: str) -> None:
    if finger not in FINGER_JOINTS:
        raise UnknownName("finger", finger, FINGERS)


def geometry_link(geom: pin.GeometryObject) -> str:
    """The link of a collision geometry (Pinocchio names URDF elements ``<link>_<k>``)."""
    return geom.name.rsplit("_", 1)[0]


def rest_overlap(model: pin.Model, collision: pin.GeometryModel) -> Callable[[str, str], bool]:
    """``overlap(a, b) -> bool`` for two links, from the hand's model and collision model.

    ``overlap`` says whether their collision geometry overlaps at the neutral pose (coal), or they
    hang on the same joint (rigidly joined). Placements are computed once; each pair is tested on demand.
    """
    data, gdata = model.createData(), pin.GeometryData(collision)
    pin.updateGeometryPlacements(model, data, collision, gdata, pin.neutral(model))
    objs = collision.geometryObjects
    by_link: dict[str, list[int]] = {}
    for k, g in enumerate(objs):
        by_link.setdefault(geometry_link(g), []).append(k)
    placements = [coal.Transform3s(M.rotation, M.translation) for M in gdata.oMg]
    request, result = coal.CollisionRequest(), coal.CollisionResult()

    def overlap(a: str, b: str) -> bool:
        for i in by_link.get(a, ()):
            for j in by_link.get(b, ()):
                if objs[i].parentJoint == objs[j].parentJoint:
                    return True
                result.clear()
                if coal.collide(objs[i].geometry, placements[i], objs[j].geometry, placements[j], request, result):
                    return True
        return False

    return overlap


def _add_collision_pairs(collision: pin.GeometryModel, disabled: tuple[DisabledPair, ...]) -> None:
    """Register every pair of geometries on different links and joints whose links are not disabled."""
    off = disabled_set(disabled)
    objs = collision.geometryObjects
    links = [geometry_link(g) for g in objs]
    for a, b in itertools.combinations(range(len(objs)), 2):
        if links[a] == links[b] or objs[a].parentJoint == objs[b].parentJoint:
            continue
        if frozenset((links[a], links[b])) not in off:
            collision.addCollisionPair(pin.CollisionPair(a, b))
