"""The hand as the synthesiser sees it: contact shapes per link and fingertip clouds.

One :class:`SynthesisHand` per hand size and process (:func:`synthesis_hand`
caches it with :func:`functools.lru_cache` keyed by the
:class:`~fivehand.hand.parameters.HandParameters`), so a worker builds it once.

Contact shapes are the hand's collision geometry with each segment's
cylinder replaced by the capsule it forms with its two end spheres (the same
union of points: the URDF spells a capsule as a cylinder plus two spheres).
Capsules go through coal's exact sphere/box/GJK routines, whereas coal 3.0's
sphere-cylinder routine mis-reports depths near a cylinder's caps. End
spheres inside a capsule of the same link are dropped; knuckle spheres, the
``{finger}_tip`` pad spheres and the palm boxes stay (each box as a
``coal.Convex``, :func:`.object_model.box_convex`).

The palm is five boxes: the carpal block in ``wrist`` and one pad under each
long-finger metacarpal (the ring and little pads move with their CMC joints).
Each is a contact shape of kind ``"box"``, touching an object on its palmar
(-z) face. :attr:`SynthesisHand.palm` is their bounding box at the neutral
pose, the region a power grasp places its object against. Positions are in
the wrist frame [m]; q in Pinocchio's order [rad].
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from ..hand.hand import Hand, shared_hand
from ..hand.names import FINGER_JOINTS, FINGERS, ROOT_LINK
from ..hand.parameters import HandParameters
from .object_model import box_convex

#: Configurations sampled per finger for the fingertip clouds (seeded, fixed).
CLOUD_SAMPLES = 4000
#: Fraction of their range the abduction and CMC joints of the fingers (not the
#: thumb) are sampled over in the clouds (0 lies inside every range).
SIDE_FRACTION = 0.35


@dataclass(eq=False)
class ContactShape:
    """One convex piece of a link's surface.

    Attributes:
        link: Link name (``"wrist"`` for the palm, ``"{f}_tip"`` for a pad).
        finger: The finger whose joints move it, or None for the palm and the
            fixed (index, middle) metacarpals.
        geometry: The coal shape (Capsule, Sphere, or the palm box as a Convex), in its own frame.
        joint: Pinocchio id of the joint it rides on.
        placement: Its frame in that joint's frame.
        kind: ``"capsule"`` | ``"sphere"`` | ``"box"``.
        radius: Capsule or sphere radius [m] (0 for the box).
        half_length: Capsule half length along its z [m] (0 otherwise).
        half_sides: Box half sides (3,) [m] (zeros otherwise).
    """

    link: str
    finger: str | None
    geometry: coal.CollisionGeometry
    joint: int
    placement: pin.SE3
    kind: str
    radius: float
    half_length: float
    half_sides: np.ndarray

    @functools.cached_property
    def gjk_geometry(self) -> coal.CollisionGeometry:
        """The shape for queries against a cylinder: a sphere as an equal-axes Ellipsoid.

        So that coal uses GJK/EPA rather than its sphere-cylinder routine (whose depths are
        wrong near the caps).
        """
        if self.kind == "sphere":
            return coal.Ellipsoid(self.radius, self.radius, self.radius)
        return self.geometry


@dataclass(frozen=True, eq=False)
class TipCloud:
    """Seeded samples of one finger's configurations and where its tip goes.

    Attributes:
        finger: The finger.
        q_indices: Its indices in q.
        Q: Joint angles, shape (N, n_f) [rad].
        tips: Tip (pad centre) positions, shape (N, 3) [m].
        axes: Unit distal direction of the tip frame (its x axis), shape (N, 3).
        tree: KD tree on ``tips``.
        pad_radius: Radius of the fingertip pad [m].
    """

    finger: str
    q_indices: tuple[int, ...]
    Q: np.ndarray
    tips: np.ndarray
    axes: np.ndarray
    tree: cKDTree
    pad_radius: float


@dataclass(eq=False)
class SynthesisHand:
    """A loaded hand with what synthesis needs, built once per process.

    Attributes:
        hand: The :class:`~fivehand.Hand`.
        shapes: Every contact shape.
        clouds: ``{finger: TipCloud}``.
        palm: The palm's extent at the neutral pose: a box shape in the wrist
            frame (``joint`` 0) bounding the carpal block and the four
            metacarpal pads, its -z face the palmar face. It places power-grasp
            objects; it is not in :attr:`shapes` (the pieces are).
        pad_gap: The hand's pad gap [m]: the largest gap between the surfaces of
            the thumb's pad and another finger's pad over the clouds (tip-point
            distance minus both pad radii), the widest object the pads can span
            (docs/hand-model.md, "Measures of hand size"; not the workspace's
            tip span, which is measured between tip points over full ranges).
        closing_joints: ``{finger: (q index, ...)}`` flexion joints, proximal first.
        obstacles: ``{link: (ContactShape, ...)}`` the shapes a link's shapes may
            collide with (the hand's registered self-collision pairs).
    """

    hand: Hand
    shapes: tuple[ContactShape, ...]
    clouds: dict
    palm: ContactShape
    pad_gap: float
    closing_joints: dict
    obstacles: dict

    def shape_transform(self, data: pin.Data, shape: ContactShape) -> pin.SE3:
        """The shape's frame in the wrist frame at the configuration of ``data.oMi``."""
        return data.oMi[shape.joint] * shape.placement

    @functools.cached_property
    def index(self) -> dict:
        """``{ContactShape: its index in shapes}``."""
        return {s: k for k, s in enumerate(self.shapes)}

    @functools.cached_property
    def bounds(self) -> np.ndarray:
        """Bounding-sphere radius of each shape about its frame origin [m], (n,)."""
        return np.array([s.radius + s.half_length + float(np.linalg.norm(s.half_sides)) for s in self.shapes])

    @functools.cached_property
    def obstacle_index(self) -> list:
        """Per shape, the indices (int array) of :attr:`obstacles`."""
        return [np.array([self.index[t] for t in self.obstacles[s.link]], dtype=int) for s in self.shapes]

    def shape_centres(self, data: pin.Data) -> np.ndarray:
        """Frame origins of every shape in the wrist frame at ``data.oMi`` [m], (n, 3)."""
        return np.array([data.oMi[s.joint].act(s.placement.translation) for s in self.shapes])

    def finger_shapes(self, finger: str) -> list[ContactShape]:
        """The contact shapes on ``finger`` 's links, in :attr:`shapes` order."""
        return [s for s in self.shapes if s.finger == finger]


def _finger_of(link: str) -> str | None:
    """The finger whose joints move ``link`` (None for the palm and the fixed metacarpals)."""
    for f in FINGERS:
        if link.startswith(f + "_") and link not in ("index_metacarpal", "middle_metacarpal"):
            return f
    return None


def _shapes(hand: Hand) -> tuple[ContactShape, ...]:
    out = []
    objs = hand.collision_model.geometryObjects
    capsules: dict[str, list[pin.GeometryObject]] = {}
    for g in objs:
        if isinstance(g.geometry, coal.Cylinder):
            capsules.setdefault(g.name.rsplit("_", 1)[0], []).append(g)
    for g in objs:
        link = g.name.rsplit("_", 1)[0]
        geom = g.geometry
        M = pin.SE3(g.placement)
        if isinstance(geom, coal.Cylinder):
            r, h = float(geom.radius), float(geom.halfLength)
            out.append(
                ContactShape(
                    link, _finger_of(link), coal.Capsule(r, 2.0 * h), g.parentJoint, M, "capsule", r, h, np.zeros(3)
                )
            )
        elif isinstance(geom, coal.Sphere):
            r = float(geom.radius)
            inside = any(
                abs(abs(c.placement.actInv(M.translation)[2]) - c.geometry.halfLength) < 1e-9
                and abs(c.geometry.radius - r) < 1e-12
                for c in capsules.get(link, [])
            )
            if not inside:
                out.append(
                    ContactShape(
                        link, _finger_of(link), coal.Sphere(r), g.parentJoint, M, "sphere", r, 0.0, np.zeros(3)
                    )
                )
        elif isinstance(geom, coal.Box):
            # as a Convex, not a coal.Box (see .object_model: coal's Box support depends on history)
            out.append(
                ContactShape(
                    link,
                    _finger_of(link),
                    box_convex(geom.halfSide),
                    g.parentJoint,
                    M,
                    "box",
                    0.0,
                    0.0,
                    np.array(geom.halfSide, dtype=float),
                )
            )
    return tuple(out)


def _palm_extent(hand: Hand, boxes: list[ContactShape]) -> ContactShape:
    """The bounding box (wrist frame) of the palm ``boxes`` at the neutral pose (see :class:`SynthesisHand`)."""
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, hand.q_neutral())
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    corner_list = []
    for b in boxes:
        M = data.oMi[b.joint] * b.placement
        corner_list.append((signs * b.half_sides) @ M.rotation.T + M.translation)
    corners = np.concatenate(corner_list)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    half = (hi - lo) / 2.0
    return ContactShape(
        ROOT_LINK, None, box_convex(half), 0, pin.SE3(np.eye(3), (lo + hi) / 2.0), "box", 0.0, 0.0, half
    )


def _cloud(hand: Hand, finger: str, pad_radius: float) -> TipCloud:
    model, data = hand.model, hand.model.createData()
    idx = hand.finger_q_indices(finger)
    rng = np.random.default_rng(12345)
    lo, hi = hand.lower[list(idx)], hand.upper[list(idx)]
    side = np.array([not j.endswith("_flex") or "_cmc_" in j or "_tm_" in j for j in FINGER_JOINTS[finger]])
    if finger == "thumb":
        side[:] = False  # the thumb needs its whole range to oppose
    # abduction and CMC joints within a fraction of their range: neighbours rarely collide
    lo, hi = np.where(side, SIDE_FRACTION * lo, lo), np.where(side, SIDE_FRACTION * hi, hi)
    Q = rng.uniform(lo, hi, size=(CLOUD_SAMPLES, len(idx)))
    fid = hand.tip_frame_ids[finger]
    q = hand.q_neutral()
    tips, axes = np.empty((len(Q), 3)), np.empty((len(Q), 3))
    for k, qf in enumerate(Q):
        q[list(idx)] = qf
        pin.forwardKinematics(model, data, q)
        M = pin.updateFramePlacement(model, data, fid)
        tips[k] = M.translation
        axes[k] = M.rotation[:, 0]
    return TipCloud(finger, tuple(idx), Q, tips, axes, cKDTree(tips), pad_radius)


def _pad_gap(clouds: dict) -> float:
    from scipy.spatial import ConvexHull

    thumb = clouds["thumb"]
    a = thumb.tips[ConvexHull(thumb.tips).vertices]
    best = 0.0
    for f in FINGERS:
        if f == "thumb":
            continue
        c = clouds[f]
        b = c.tips[ConvexHull(c.tips).vertices]
        d = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)).max()
        best = max(best, float(d) - thumb.pad_radius - c.pad_radius)
    return best


@functools.lru_cache(maxsize=8)
def synthesis_hand(params: HandParameters) -> SynthesisHand:
    """The :class:`SynthesisHand` for ``params`` (cached per process)."""
    hand = shared_hand(params)
    shapes = _shapes(hand)
    pads = {s.link: s.radius for s in shapes if s.link.endswith("_tip")}
    clouds = {f: _cloud(hand, f, pads[f"{f}_tip"]) for f in FINGERS}
    palm = _palm_extent(hand, [s for s in shapes if s.kind == "box"])
    closing = {f: tuple(hand.q_index[j] for j in FINGER_JOINTS[f] if j.endswith("_flex")) for f in FINGERS}
    pairs = set()
    objs = hand.collision_model.geometryObjects
    for cp in hand.collision_model.collisionPairs:
        a, b = objs[cp.first].name.rsplit("_", 1)[0], objs[cp.second].name.rsplit("_", 1)[0]
        pairs |= {(a, b), (b, a)}
    obstacles = {s.link: tuple(t for t in shapes if (s.link, t.link) in pairs) for s in shapes}
    return SynthesisHand(hand, shapes, clouds, palm, _pad_gap(clouds), closing, obstacles)
