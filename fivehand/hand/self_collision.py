"""Which pairs of the hand's links are checked for self-collision, and why the others are not.

One rule set, used by every consumer of the hand, so that they agree pair for
pair:

* :class:`~fivehand.Hand`'s ``collision_model`` registers the checked pairs
  (Pinocchio / coal);
* the SRDF (:mod:`fivehand.export.srdf`, MoveIt) lists the disabled ones as
  ``<disable_collisions>``;
* the MJCF (:mod:`fivehand.export.mjcf`, MuJoCo) writes them as contact
  ``<exclude>`` s.

A pair of links is **disabled** by the first rule that applies (the reason
words are MoveIt's):

1. ``Adjacent``: the links are joined by one joint.
2. ``Adjacent``: they are two joints apart through a zero-length ``*_knuckle``
   link, the middle of a 2-DoF joint: both meet at that joint's centre.
3. ``Default``: both are parts of the palm (:data:`PALM_LINKS`) that overlap
   at the neutral pose by design (the carpal block, the metacarpal bases and
   the palm slabs side by side), or that are rigidly joined.
4. ``Never``: both are parts of the palm, apart at the neutral pose, and not the
   thumb metacarpal: the CMC joints (at most 10 deg and 30 deg) and the TM
   joint's abduction about its own centre cannot bring them together.
5. ``Default``: they are two joints apart through a segment (a phalanx or a
   metacarpal) that is shorter than their radii, so they overlap at every
   configuration (thick fingers, HB/HL near 0.58: a distal pad and the middle
   phalanx).

Every other pair is **checked**: finger against finger, finger against the
palm (the fingers curl onto the palm pads), a phalanx against the one two
joints away (a short middle phalanx lets a thick finger fold onto itself),
the thumb against everything it can reach (its metacarpal against the palm
parts it does not touch at rest).
The ``Never`` claims are tested by sampling configurations within the limits
(``tests/test_self_collision.py``).
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from .._util.errors import InvalidParameter, ModelError
from .names import FINGERS, ROOT_LINK

#: Links that make up the palm: the wrist (carpal block), the carpal knuckles
#: of the thumb, ring and little, and the five metacarpals (each long-finger
#: metacarpal carries its palm slab).
PALM_LINKS: frozenset[str] = frozenset(
    [ROOT_LINK, "thumb_tm_knuckle", "ring_cmc_knuckle", "little_cmc_knuckle"] + [f"{f}_metacarpal" for f in FINGERS]
)
#: The links that carry the palm's boxes (its contact surface): the carpal block in the wrist and
#: the pad under each long-finger metacarpal.
PALM_PAD_LINKS: frozenset[str] = frozenset([ROOT_LINK] + [f"{f}_metacarpal" for f in FINGERS if f != "thumb"])
#: The palm part that moves across the palm: its pairs apart at rest are checked.
THUMB_METACARPAL = "thumb_metacarpal"

#: Reason words of a disabled pair (MoveIt's ``disable_collisions`` reasons).
REASONS: tuple[str, ...] = ("Adjacent", "Default", "Never")


@dataclass(frozen=True)
class DisabledPair:
    """A pair of links that is never checked for self-collision.

    Attributes:
        link1, link2: Link names, ``link1 < link2``.
        reason: ``"Adjacent"``, ``"Default"`` or ``"Never"`` (see the module doc).
        why: One sentence on why, naming the joint or link concerned.
    """

    link1: str
    link2: str
    reason: str
    why: str

    def __post_init__(self) -> None:
        if self.reason not in REASONS:
            raise InvalidParameter("reason", self.reason, ", ".join(REASONS))
        if not self.link1 < self.link2:
            raise InvalidParameter("link1", self.link1, f"a name before link2={self.link2!r}")

    @property
    def links(self) -> frozenset[str]:
        """The two links, unordered."""
        return frozenset((self.link1, self.link2))


@dataclass(frozen=True)
class KinematicTree:
    """The URDF's link tree: ``{child link: (parent link, joint name)}``."""

    parent: Mapping[str, tuple[str, str]]

    @classmethod
    def from_urdf(cls, urdf: str) -> KinematicTree:
        """The link tree of a URDF string (every ``<joint>``'s parent and child links).

        Raises:
            ModelError: A joint without a name or without its parent or child link.
        """
        root = ET.fromstring(urdf)
        return cls({_joint_link(j, "child"): (_joint_link(j, "parent"), _joint_name(j)) for j in root.iter("joint")})

    @property
    def links(self) -> tuple[str, ...]:
        """Every link, the root first, then in the URDF's joint order."""
        return (ROOT_LINK, *self.parent)

    def link_parent(self) -> dict[str, str]:
        """``{child link: parent link}``."""
        return {c: p for c, (p, _) in self.parent.items()}

    def joint_between(self, a: str, b: str) -> str | None:
        """Name of the joint joining ``a`` and ``b`` directly, or None."""
        for child, parent in ((a, b), (b, a)):
            if child in self.parent and self.parent[child][0] == parent:
                return self.parent[child][1]
        return None

    def distances(self) -> dict[str, dict[str, int]]:
        """Number of joints between every pair of links (breadth-first search)."""
        adjacency: dict[str, set[str]] = {link: set() for link in self.links}
        for child, (parent, _) in self.parent.items():
            adjacency[child].add(parent)
            adjacency[parent].add(child)
        out = {}
        for start in adjacency:
            seen = {start: 0}
            todo = deque([start])
            while todo:
                node = todo.popleft()
                for nxt in adjacency[node]:
                    if nxt not in seen:
                        seen[nxt] = seen[node] + 1
                        todo.append(nxt)
            out[start] = seen
        return out

    def between(self, a: str, b: str) -> str | None:
        """The one link joined to both ``a`` and ``b`` (when they are two joints apart)."""
        for link in self.links:
            if self.joint_between(a, link) and self.joint_between(link, b):
                return link
        return None


def _joint_name(joint: ET.Element) -> str:
    """The ``name`` of a URDF ``<joint>``."""
    name = joint.get("name")
    if name is None:
        raise ModelError("a URDF <joint> has no name")
    return name


def _joint_link(joint: ET.Element, tag: str) -> str:
    """The ``link`` of a URDF ``<joint>``'s ``<parent>`` or ``<child>`` (``tag``)."""
    element = joint.find(tag)
    link = None if element is None else element.get("link")
    if link is None:
        raise ModelError(f"URDF joint {joint.get('name')!r} has no <{tag} link=...>")
    return link


def classify_pair(
    tree: KinematicTree, a: str, b: str, distance: int, overlap_at_rest: Callable[[str, str], bool]
) -> DisabledPair | None:
    """The :class:`DisabledPair` for links ``a`` and ``b``, or None when the pair is checked.

    Args:
        tree: The hand's link tree.
        a: A link.
        b: Another link.
        distance: Joints between them (``tree.distances()[a][b]``).
        overlap_at_rest: ``overlap_at_rest(a, b)``: whether their collision
            geometry overlaps at the neutral pose (or they are rigidly joined);
            called only for the pairs whose rule depends on it.
    """
    link1, link2 = sorted((a, b))
    if distance == 1:
        joint = tree.joint_between(a, b)
        return DisabledPair(link1, link2, "Adjacent", f"joined by joint {joint}")
    middle = tree.between(a, b) if distance == 2 else None
    if middle is not None and middle.endswith("_knuckle"):
        return DisabledPair(
            link1, link2, "Adjacent", f"meet at the centre of a 2-DoF joint, through the zero-length link {middle}"
        )
    if a in PALM_LINKS and b in PALM_LINKS:
        if overlap_at_rest(a, b):
            return DisabledPair(
                link1, link2, "Default", "parts of the palm that overlap at rest by design (or are rigidly joined)"
            )
        if THUMB_METACARPAL not in (a, b):
            return DisabledPair(
                link1,
                link2,
                "Never",
                "parts of the palm, apart at rest; their CMC/TM joints cannot bring them together",
            )
    if middle is not None and overlap_at_rest(a, b):
        return DisabledPair(
            link1, link2, "Default", f"two joints apart through the segment {middle}, shorter than their radii"
        )
    return None


def disabled_pairs(tree: KinematicTree, overlap_at_rest: Callable[[str, str], bool]) -> tuple[DisabledPair, ...]:
    """Every disabled pair of the hand's links, sorted by (link1, link2).

    Args:
        tree: The hand's link tree.
        overlap_at_rest: ``overlap_at_rest(a, b)`` for two links: whether their
            geometry overlaps at the neutral pose or they are rigidly joined
            (:func:`fivehand.hand.hand.rest_overlap`).
    """
    dist = tree.distances()
    out = []
    for a, b in itertools.combinations(sorted(tree.links), 2):
        pair = classify_pair(tree, a, b, dist[a][b], overlap_at_rest)
        if pair is not None:
            out.append(pair)
    return tuple(out)


def disabled_set(pairs: Iterable[DisabledPair]) -> frozenset[frozenset[str]]:
    """``{frozenset({link1, link2}), ...}`` of ``pairs``, for membership tests."""
    return frozenset(p.links for p in pairs)
