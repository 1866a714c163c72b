"""MJCF export: the hand as a MuJoCo model, in the MuJoCo Menagerie's conventions.

:func:`build_mjcf` turns the URDF rendered for a :class:`~fivehand.HandParameters`
into an MJCF tree (``xml.etree.ElementTree``), :func:`mjcf_string` into its
text, and :func:`scene_string` into a scene (floor, lights) that includes it.
Conventions followed, after the Menagerie's Shadow Hand, LEAP Hand and Wonik
Allegro models (google-deepmind/mujoco_menagerie):

* **bodies**: one per URDF link, same names, same frames (``pos``/``quat`` of
  each joint origin), masses, centres of mass and full inertia tensors
  (``<inertial>`` given, never computed from geoms); the wrist is fixed in the
  world. One hinge per revolute joint, same name, axis and range.
* **geoms**: collision geometry as native primitives in group 3 (class
  ``fivehand_collision``): each URDF cylinder with its end spheres becomes one
  capsule, the knuckle and fingertip-pad spheres stay spheres, the palm boxes
  boxes. The same primitives again in group 2 as visuals (class
  ``fivehand_visual``, contype = conaffinity = 0). A site ``{finger}_tip`` at
  each fingertip frame (group 4).
* **contact excludes** for every disabled pair of
  :mod:`fivehand.hand.self_collision` (the pairs that touch by design, the same
  filter as :attr:`fivehand.Hand.collision_model`), each after a comment with
  its reason.
* **actuators**: one ``<position>`` per joint, ``{joint}_act``, with ``kp``
  and ``kv`` from :func:`fivehand.hand.actuators.joint_gains`, ``ctrlrange`` the
  joint's limits and ``forcerange`` +-``tau_max``; each joint states its
  ``armature`` and passive ``damping`` (same module).
* **keyframes** ``open``, ``fist``, ``pinch``, ``power`` with their ``ctrl``:
  :func:`fivehand.hand.poses.fitted_pose_angles` (the named poses, never with two
  links in contact).
* optional **DIP-PIP coupling** (``coupling="dip_pip"``): a joint equality
  ``dip = ratio * pip`` per long finger, whose DIP actuator is then dropped.
* **physics options** (documented in ``docs/simulation.md``): 2 ms step,
  ``implicitfast`` integrator, elliptic friction cones, impratio 10; MuJoCo's
  default solref/solimp; friction 1 (sliding), 0.005 (torsional), 1e-4
  (rolling).

MuJoCo's joint order (``qpos``, and ``ctrl`` without coupling) is the order the
bodies are written: :data:`fivehand.hand.names.JOINTS` (thumb, index, middle, ring,
little), see :func:`qpos_joint_names`; :func:`joint_qpos_index` and
:func:`actuator_index` read it from a compiled model. Lengths in m, masses in
kg, angles in rad.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import choice, number_in_range, positive_number
from ..hand.actuators import DAMPING_TIME, JointGains, joint_gains
from ..hand.data import hand_data
from ..hand.hand import Hand, load_hand
from ..hand.names import FINGERS, JOINTS, ROOT_LINK, tip_frame
from ..hand.parameters import HandParameters
from ..hand.poses import LONG_FINGERS, POSE_NAMES, fitted_pose_angles

if TYPE_CHECKING:
    import mujoco

#: Joint couplings :func:`build_mjcf` can add.
COUPLINGS: tuple[str, ...] = ("dip_pip",)
#: The common DIP = 2/3 PIP coupling of human fingers.
DEFAULT_COUPLING_RATIO = 2.0 / 3.0
#: Allowed integration step [s].
TIMESTEP_RANGE = (1e-5, 0.01)

#: MuJoCo geom groups (the Menagerie's): visuals, collision, sites.
VISUAL_GROUP, COLLISION_GROUP, SITE_GROUP = 2, 3, 4
SKIN_RGBA = "0.85 0.72 0.62 1"


@dataclass(frozen=True)
class MjcfOptions:
    """What :func:`build_mjcf` writes besides the hand's geometry.

    Attributes:
        tau_max: Actuator force limit [N m] (``forcerange`` +-tau_max), > 0;
            default the URDF's joint effort (``urdf/hand_data.yaml``).
        tip_stiffness: Fingertip stiffness [N/m] behind the servo gains, default
            scaled with the hand (:func:`fivehand.hand.actuators.joint_gains`).
        damping_time: kv / kp [s] of the servos.
        coupling: None (25 independent joints) or ``"dip_pip"``.
        coupling_ratio: dip / pip of the coupling, in [0, the smallest
            DIP-to-PIP upper-limit ratio] so a coupled DIP stays in its limits.
        timestep: Integration step [s], in :data:`TIMESTEP_RANGE`.
        friction: Sliding friction coefficient of the hand's geoms, in [0, 10].
        keyframes: Write the named poses as keyframes.

    Raises:
        InvalidParameter: a value outside its range.
    """

    tau_max: float | None = None
    tip_stiffness: float | None = None
    damping_time: float = DAMPING_TIME
    coupling: str | None = None
    coupling_ratio: float = DEFAULT_COUPLING_RATIO
    timestep: float = 0.002
    friction: float = 1.0
    keyframes: bool = True

    def __post_init__(self) -> None:
        tau = hand_data()["effort"] if self.tau_max is None else self.tau_max
        object.__setattr__(self, "tau_max", positive_number("tau_max", tau, "N m"))
        if self.coupling is not None:
            object.__setattr__(self, "coupling", choice("coupling", self.coupling, COUPLINGS))
        object.__setattr__(
            self, "coupling_ratio", number_in_range("coupling_ratio", self.coupling_ratio, 0.0, max_coupling_ratio())
        )
        object.__setattr__(self, "timestep", number_in_range("timestep", self.timestep, *TIMESTEP_RANGE, "s"))
        object.__setattr__(self, "friction", number_in_range("friction", self.friction, 0.0, 10.0))
        if not isinstance(self.keyframes, bool):
            raise InvalidParameter("keyframes", self.keyframes, "True or False")


def max_coupling_ratio() -> float:
    """The largest dip/pip ratio that keeps every coupled DIP within its limits."""
    limits = hand_data()["limits"]
    return min(limits[f"{f}_dip_flex"][1] / limits[f"{f}_pip_flex"][1] for f in LONG_FINGERS)


def qpos_joint_names() -> tuple[str, ...]:
    """Joint names in MuJoCo's ``qpos`` order for the exported hand (= :data:`~fivehand.hand.names.JOINTS`)."""
    return JOINTS


def joint_qpos_index(model: mujoco.MjModel) -> dict[str, int]:
    """``{joint name: its qpos address}`` for the hand's 25 joints in a compiled ``mujoco.MjModel``.

    The model may also hold other bodies (a scene with a free object). Raises
    :class:`InvalidParameter` when a joint of the hand is missing.
    """
    import mujoco

    out = {}
    for name in JOINTS:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise InvalidParameter("model", f"<MjModel without joint {name}>", "a model holding the fivehand hand")
        out[name] = int(model.jnt_qposadr[jid])
    return out


def actuator_index(model: mujoco.MjModel) -> dict[str, int]:
    """``{joint name: its actuator's ctrl index}`` in a compiled ``mujoco.MjModel``.

    Joints without an actuator (the coupled DIPs) are left out.
    """
    import mujoco

    out = {}
    for name in JOINTS:
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{name}_act")
        if aid >= 0:
            out[name] = int(aid)
    return out


def build_mjcf(
    params: HandParameters | None = None, options: MjcfOptions | None = None, hand: Hand | None = None
) -> ET.Element:
    """The MJCF of the hand as an element tree (root ``<mujoco>``); see the module doc.

    Args:
        params: The hand (default ``HandParameters()``).
        options: Actuation, coupling and physics options (default ``MjcfOptions()``).
        hand: The loaded hand, when the caller has it (else ``load_hand(params)``).

    The tree is the lower-level entry for building on the model: append a body
    to ``root.find("worldbody")``, set ``root.find("option")`` attributes, then
    ``ET.tostring`` it for ``mujoco.MjModel.from_xml_string``.
    """
    params = HandParameters() if params is None else params
    options = MjcfOptions() if options is None else options
    hand = load_hand(params) if hand is None else hand
    urdf = ET.fromstring(hand.urdf)
    gains = joint_gains(params, tip_stiffness=options.tip_stiffness, damping_time=options.damping_time)
    name = _attr(urdf, "name")

    root = ET.Element("mujoco", model=name)
    root.append(
        ET.Comment(
            f" {name}: generated by fivehand from urdf/fivehand.urdf.xacro with "
            + " ".join(f"{k}:={v}" for k, v in params.xacro_args().items())
            + ". Conventions of the MuJoCo Menagerie hands; see fivehand.export.mjcf. "
        )
    )
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    ET.SubElement(
        root,
        "option",
        timestep=number_text(options.timestep),
        integrator="implicitfast",
        cone="elliptic",
        impratio="10",
    )
    _defaults(root, options)
    asset = ET.SubElement(root, "asset")
    ET.SubElement(asset, "material", name="fivehand_skin", rgba=SKIN_RGBA)

    links = {_attr(link, "name"): link for link in urdf.findall("link")}
    children: dict[str, list[ET.Element]] = {}
    for joint in urdf.findall("joint"):
        children.setdefault(_attr(_find(joint, "parent"), "link"), []).append(joint)
    worldbody = ET.SubElement(root, "worldbody")
    order: list[str] = []
    _body(worldbody, ROOT_LINK, None, links, children, gains, order)
    if tuple(order) != qpos_joint_names():  # the template's finger order
        raise AssertionError(f"unexpected joint order {order}")  # pragma: no cover

    contact = ET.SubElement(root, "contact")
    for pair in hand.disabled_pairs:
        contact.append(ET.Comment(f" {pair.reason}: {pair.why} "))
        ET.SubElement(contact, "exclude", body1=pair.link1, body2=pair.link2)

    coupled = set()
    if options.coupling == "dip_pip":
        equality = ET.SubElement(root, "equality")
        for f in LONG_FINGERS:
            coupled.add(f"{f}_dip_flex")
            ET.SubElement(
                equality,
                "joint",
                name=f"{f}_dip_pip",
                joint1=f"{f}_dip_flex",
                joint2=f"{f}_pip_flex",
                polycoef=f"0 {number_text(options.coupling_ratio)} 0 0 0",
            )

    actuator = ET.SubElement(root, "actuator")
    lower, upper = hand.lower, hand.upper
    tau_max = cast(float, options.tau_max)  # MjcfOptions.__post_init__ has set it
    for j in order:
        if j in coupled:
            continue
        i = hand.q_index[j]
        ET.SubElement(
            actuator,
            "position",
            name=f"{j}_act",
            joint=j,
            kp=number_text(gains.kp[j]),
            kv=number_text(gains.kv[j]),
            ctrlrange=f"{number_text(lower[i])} {number_text(upper[i])}",
            forcerange=f"{number_text(-tau_max)} {number_text(tau_max)}",
        )

    if options.keyframes:
        keyframe = ET.SubElement(root, "keyframe")
        ratio = options.coupling_ratio if options.coupling else None
        for pose in POSE_NAMES:
            angles = fitted_pose_angles(hand, pose, ratio)
            qpos = [angles.get(j, 0.0) for j in order]
            ctrl = [angles.get(j, 0.0) for j in order if j not in coupled]
            ET.SubElement(
                keyframe, "key", name=pose, qpos=" ".join(map(number_text, qpos)), ctrl=" ".join(map(number_text, ctrl))
            )
    ET.indent(root, space="  ")
    return root


def mjcf_string(
    hl: float = 0.19,
    hb: float = 0.09,
    side: str = "right",
    proportions: str = "paper",
    radius_scale: float = 1.0,
    density: float = 1100.0,
    **options,
) -> str:
    """MJCF text of the hand with hand length ``hl`` and breadth ``hb`` [m] (see :func:`build_mjcf`).

    Keyword ``options`` are :class:`MjcfOptions` fields (``tau_max``,
    ``coupling``, ``coupling_ratio``, ``timestep``, ...).

    Examples:
        >>> import mujoco
        >>> model = mujoco.MjModel.from_xml_string(mjcf_string(hl=0.19, hb=0.09))
        >>> model.nq, model.nu
        (25, 25)
    """
    params = HandParameters(hl, hb, side, proportions, radius_scale, density)
    return to_text(build_mjcf(params, MjcfOptions(**options)))


def scene_string(hand_file: str, params: HandParameters | None = None) -> str:
    """A scene for the hand written to ``hand_file`` (a path relative to the scene file).

    It includes the hand and adds a floor (HL below the wrist), a skybox and lights.
    """
    params = HandParameters() if params is None else params
    hl = params.hl
    root = ET.Element("mujoco", model=f"fivehand_{params.side} scene")
    ET.SubElement(root, "include", file=str(hand_file))
    ET.SubElement(
        root, "statistic", center=f"{number_text(0.45 * hl)} 0 {number_text(-0.1 * hl)}", extent=number_text(1.2 * hl)
    )
    visual = ET.SubElement(root, "visual")
    ET.SubElement(visual, "headlight", diffuse="0.6 0.6 0.6", ambient="0.3 0.3 0.3", specular="0 0 0")
    ET.SubElement(visual, "rgba", haze="0.15 0.25 0.35 1")
    ET.SubElement(visual, "global", azimuth="150", elevation="-25")
    asset = ET.SubElement(root, "asset")
    ET.SubElement(
        asset,
        "texture",
        type="skybox",
        builtin="gradient",
        rgb1="0.3 0.5 0.7",
        rgb2="0 0 0",
        width="512",
        height="3072",
    )
    ET.SubElement(
        asset,
        "texture",
        type="2d",
        name="fivehand_groundplane",
        builtin="checker",
        mark="edge",
        rgb1="0.2 0.3 0.4",
        rgb2="0.1 0.2 0.3",
        markrgb="0.8 0.8 0.8",
        width="300",
        height="300",
    )
    ET.SubElement(
        asset,
        "material",
        name="fivehand_groundplane",
        texture="fivehand_groundplane",
        texuniform="true",
        texrepeat="5 5",
        reflectance="0.2",
    )
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos=f"0 0 {number_text(3 * hl)}", dir="0 0 -1", directional="true")
    ET.SubElement(world, "light", pos=f"{number_text(hl)} {number_text(-hl)} {number_text(2 * hl)}", dir="-0.4 0.4 -1")
    ET.SubElement(
        world,
        "geom",
        name="floor",
        type="plane",
        size="0 0 0.05",
        pos=f"0 0 {number_text(-hl)}",
        material="fivehand_groundplane",
    )
    ET.indent(root, space="  ")
    return to_text(root)


def to_text(root: ET.Element) -> str:
    """The XML text of an MJCF tree (UTF-8 declaration, trailing newline)."""
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# --------------------------------------------------------------------------- building blocks


def _defaults(root: ET.Element, options: MjcfOptions) -> None:
    default = ET.SubElement(root, "default")
    hand = ET.SubElement(default, "default", {"class": "fivehand"})
    ET.SubElement(hand, "geom", friction=f"{number_text(options.friction)} 0.005 0.0001")
    visual = ET.SubElement(hand, "default", {"class": "fivehand_visual"})
    ET.SubElement(visual, "geom", group=str(VISUAL_GROUP), contype="0", conaffinity="0", material="fivehand_skin")
    collision = ET.SubElement(hand, "default", {"class": "fivehand_collision"})
    ET.SubElement(collision, "geom", group=str(COLLISION_GROUP), rgba="0.55 0.7 0.9 0.5")
    ET.SubElement(hand, "site", group=str(SITE_GROUP), size="0.002", rgba="1 0.2 0.2 1")


def _body(
    parent: ET.Element,
    link: str,
    joint: ET.Element | None,
    links: Mapping[str, ET.Element],
    children: Mapping[str, list[ET.Element]],
    gains: JointGains,
    order: list[str],
) -> None:
    attrs = {"name": link}
    if joint is None:
        attrs["childclass"] = "fivehand"
    else:
        xyz, rpy = _origin(joint)
        attrs["pos"] = _vec(xyz)
        if np.any(rpy != 0.0):
            attrs["quat"] = _vec(_rpy_quat(rpy))
    body = ET.SubElement(parent, "body", attrs)
    _inertial(body, links[link])
    if joint is not None and joint.get("type") == "revolute":
        name = _attr(joint, "name")
        limit = _find(joint, "limit")
        ET.SubElement(
            body,
            "joint",
            name=name,
            axis=_attr(_find(joint, "axis"), "xyz"),
            range=f"{limit.get('lower')} {limit.get('upper')}",
            damping=number_text(gains.damping[name]),
            armature=number_text(gains.armature[name]),
        )
        order.append(name)
    for k, geom in enumerate(_primitives(links[link])):
        ET.SubElement(body, "geom", {"name": f"{link}_collision_{k}", "class": "fivehand_collision", **geom})
    for k, geom in enumerate(_primitives(links[link])):
        ET.SubElement(body, "geom", {"name": f"{link}_visual_{k}", "class": "fivehand_visual", **geom})
    if link in {tip_frame(f) for f in FINGERS}:
        ET.SubElement(body, "site", name=link)
    for child in children.get(link, []):
        _body(body, _attr(_find(child, "child"), "link"), child, links, children, gains, order)


def _inertial(body: ET.Element, link: ET.Element) -> None:
    inertial = _find(link, "inertial")
    xyz, rpy = _origin(inertial)
    a = {k: float(v) for k, v in _find(inertial, "inertia").attrib.items()}
    inertia = np.array([[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]], [a["ixz"], a["iyz"], a["izz"]]])
    R = _rpy_matrix(rpy)
    inertia = R @ inertia @ R.T
    ET.SubElement(
        body,
        "inertial",
        pos=_vec(xyz),
        mass=_attr(_find(inertial, "mass"), "value"),
        fullinertia=_vec([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]),
    )


def _primitives(link: ET.Element) -> list[dict[str, str]]:
    """The link's collision geometry as MuJoCo primitives.

    Capsules for cylinders with their end spheres, spheres not at a capsule end, boxes.
    """
    capsules, spheres, boxes = [], [], []
    for c in link.findall("collision"):
        xyz, rpy = _origin(c)
        g = _find(c, "geometry")[0]
        if g.tag == "cylinder":
            r, length = float(_attr(g, "radius")), float(_attr(g, "length"))
            axis = _rpy_matrix(rpy)[:, 2] * (length / 2.0)
            capsules.append((r, xyz - axis, xyz + axis))
        elif g.tag == "sphere":
            spheres.append((float(_attr(g, "radius")), xyz))
        elif g.tag == "box":
            size = np.array([float(v) for v in _attr(g, "size").split()]) / 2.0
            geom = {"type": "box", "size": _vec(size), "pos": _vec(xyz)}
            if np.any(rpy != 0.0):
                geom["quat"] = _vec(_rpy_quat(rpy))
            boxes.append(geom)
        else:  # pragma: no cover - the template writes only these
            raise InvalidParameter("geometry", g.tag, "cylinder, sphere, box")
    out = [{"type": "capsule", "size": number_text(r), "fromto": _vec(np.r_[a, b])} for r, a, b in capsules]
    for r, centre in spheres:
        at_end = any(
            abs(r - rc) < 1e-12 and min(np.linalg.norm(centre - a), np.linalg.norm(centre - b)) < 1e-12
            for rc, a, b in capsules
        )
        if not at_end:
            out.append({"type": "sphere", "size": number_text(r), "pos": _vec(centre)})
    return out + boxes


def _find(element: ET.Element, path: str) -> ET.Element:
    """``element.find(path)``, which the URDF template always writes."""
    found = element.find(path)
    if found is None:  # pragma: no cover - the template writes it
        raise AssertionError(f"<{element.tag}> has no <{path}>")
    return found


def _attr(element: ET.Element, key: str) -> str:
    """``element.get(key)``, which the URDF template always writes."""
    value = element.get(key)
    if value is None:  # pragma: no cover - the template writes it
        raise AssertionError(f"<{element.tag}> has no {key!r}")
    return value


def _origin(element: ET.Element) -> tuple[np.ndarray, np.ndarray]:
    o = element.find("origin")
    if o is None:
        return np.zeros(3), np.zeros(3)
    xyz = np.array([float(v) for v in o.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in o.get("rpy", "0 0 0").split()])
    return xyz, rpy


def _rpy_matrix(rpy: np.ndarray | Sequence[float]) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _rpy_quat(rpy: np.ndarray | Sequence[float]) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of :func:`_rpy_matrix`: qz(yaw) qy(pitch) qx(roll)."""
    r, p, y = (0.5 * a for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            cy * cp * cr + sy * sp * sr,
            cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr,
            sy * cp * cr - cy * sp * sr,
        ]
    )


def number_text(x: float) -> str:
    """Shortest text that reads back as the same float."""
    x = float(x)
    return "0" if x == 0.0 else repr(x)


def _vec(v: Iterable[float]) -> str:
    return " ".join(number_text(x) for x in v)
