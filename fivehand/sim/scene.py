"""The hold test's MuJoCo scene, built from a grasp document.

:func:`build_scene` turns a :class:`fivehand.Grasp` that has a hand, ``q`` and
an object into a compiled model:

* **the hand** fixed in the world, from the MJCF export
  (:func:`fivehand.export.build_mjcf`): its collision geometry (capsules,
  spheres, palm boxes: the shapes the synthesiser checks), its contact
  excludes, one position servo per joint with the gains of
  :mod:`fivehand.hand.actuators` and ``forcerange`` +-``tau_max`` (the grasp's);
  the wrist frame is the world frame;
* **the object** as a free body at ``object_pose`` with the document's mass,
  its inertia and μ (:mod:`.object_body`);
* **the physics** of :class:`~.physics.PhysicsSettings` (gravity off: the
  hold test loads the object with a force), the same contact settings on the
  hand's collision geoms and the object's, so that MuJoCo's mixing of the two
  changes nothing;
* the servo targets of the document's execution plan
  (:attr:`fivehand.Grasp.execution_plan`, :mod:`fivehand.execution`):
  ``ctrl_pregrasp``, ``ctrl_grasp`` (the grasp's q) and ``ctrl_squeeze``;
  the servos' stiffness is the plan's ``kp`` (the export's, unless the plan
  says otherwise). fivehand never squeezes in a way of its own: a document
  without a plan gets the one :func:`fivehand.execution.plan_grasp` computes.

:meth:`HoldScene.reset` puts a ``mujoco.MjData`` in the start state: the
hand at the pregrasp, the object at its pose, at rest and held there, servos
at ``ctrl_pregrasp``.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from .._util.errors import InvalidParameter, MissingDependency
from .engine import mujoco_module
from .object_body import BODY, HOLD, add_object_body, contact_attributes
from .physics import PhysicsSettings

if TYPE_CHECKING:
    import mujoco

    from ..document.grasp import Grasp
    from ..execution.plan import ExecutionPlan
    from ..export.mjcf import MjcfOptions
    from ..hand import Hand, HandParameters
    from ..objects import RigidObject


@dataclass(frozen=True, eq=False)
class HoldScene:
    """A compiled hold-test scene of one grasp (see the module doc).

    Attributes:
        grasp: The :class:`fivehand.Grasp`.
        physics: Its settings.
        xml: The MJCF text it was compiled from.
        model: The ``mujoco.MjModel``.
        hand_qpos: qpos addresses of the hand's joints, indexed in Pinocchio's q order (25,).
        hand_ctrl: ctrl index of each joint's servo, Pinocchio's q order (25,).
        object_qpos: qpos address of the object's free joint (position, then quaternion w x y z).
        object_body: The object's body id.
        hold: Id of the weld that holds the object in place while the hand closes.
        plan: The :class:`fivehand.execution.ExecutionPlan` executed.
        ctrl_pregrasp: Servo targets at the pregrasp, (nu,) [rad].
        ctrl_grasp: Servo targets at the grasp, (nu,) [rad].
        ctrl_squeeze: Servo targets of the squeeze, (nu,) [rad].
        qpos0: The start state (hand at the pregrasp, object at its pose), (nq,).
    """

    grasp: Grasp
    physics: PhysicsSettings
    xml: str
    model: mujoco.MjModel
    hand_qpos: np.ndarray
    hand_ctrl: np.ndarray
    object_qpos: int
    object_body: int
    hold: int
    plan: ExecutionPlan
    ctrl_pregrasp: np.ndarray
    ctrl_grasp: np.ndarray
    ctrl_squeeze: np.ndarray
    qpos0: np.ndarray

    @property
    def mass(self) -> float:
        """The object's mass [kg] as MuJoCo holds it."""
        return float(self.model.body_mass[self.object_body])

    def new_data(self) -> mujoco.MjData:
        """A ``mujoco.MjData`` in the document's state (:meth:`reset`)."""
        data = mujoco_module().MjData(self.model)
        self.reset(data)
        return data

    def reset(self, data: mujoco.MjData) -> None:
        """Put ``data`` in the start state, then ``mj_forward``.

        The hand at the pregrasp, the object at its pose, at rest and held there (the weld
        :attr:`hold` on), servos at the pregrasp, no applied force.
        """
        mujoco = mujoco_module()
        mujoco.mj_resetData(self.model, data)
        data.qpos[:] = self.qpos0
        data.ctrl[:] = self.ctrl_pregrasp
        data.eq_active[self.hold] = 1
        mujoco.mj_forward(self.model, data)

    def object_frame(self, data: mujoco.MjData) -> np.ndarray:
        """The object frame in the wrist frame (4, 4), from the free joint's ``qpos``.

        That is the state after the last step; MuJoCo's ``xpos`` lag one step behind ``mj_step``.
        """
        mujoco = mujoco_module()
        adr = self.object_qpos
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, data.qpos[adr + 3 : adr + 7] / np.linalg.norm(data.qpos[adr + 3 : adr + 7]))
        T = np.eye(4)
        T[:3, :3] = R.reshape(3, 3)
        T[:3, 3] = data.qpos[adr : adr + 3]
        return T

    def object_pose(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """``(COM position (3,) [m], rotation (3, 3))`` of the object in the wrist frame (from ``qpos``)."""
        T = self.object_frame(data)
        return T[:3, :3] @ self.model.body_ipos[self.object_body] + T[:3, 3], T[:3, :3]

    def hand_q(self, data: mujoco.MjData) -> np.ndarray:
        """The hand's joint angles (25,) [rad], Pinocchio's q order."""
        return data.qpos[self.hand_qpos].copy()


def _scene_text(
    hand: Hand, tau_max: float | None, physics: PhysicsSettings, mu: float, obj: RigidObject, pose: np.ndarray
) -> str:
    """The scene's MJCF text: ``hand`` 's MJCF with ``physics`` and friction ``mu`` set, and ``obj`` at ``pose`` (4, 4).

    The text of the whole tree (``ET.indent`` by two spaces, :func:`fivehand.export.mjcf.to_text`),
    made from the hand's part, serialised once per (hand, tau_max, physics, mu), and the object's
    parts put where the whole tree's serialisation puts them: its meshes last in ``<asset>``, its
    body last in ``<worldbody>``, the weld in a last ``<equality>``.
    """
    head, bodies, tail = _hand_text(hand, tau_max, physics, mu)
    assets, body, equality = _object_text(obj, pose, mu, physics)
    return f"{head}{assets}{_ASSET_END}{bodies}{body}{_WORLDBODY_END}{tail}{equality}{_ROOT_END}"


#: Where the object's parts go in the scene's text (:func:`_scene_text`).
_ASSET_END, _WORLDBODY_END, _ROOT_END = "\n  </asset>", "\n  </worldbody>", "\n</mujoco>\n"


@functools.lru_cache(maxsize=16)
def _hand_text(hand: Hand, tau_max: float | None, physics: PhysicsSettings, mu: float) -> tuple[str, str, str]:
    """The text of the hand's scene tree without the object: ``(head, bodies, tail)``.

    Cut at :data:`_ASSET_END` and :data:`_WORLDBODY_END`, and without :data:`_ROOT_END`. Cached:
    the grasps of a job share it.
    """
    from ..export.mjcf import build_mjcf, to_text

    root = build_mjcf(hand.params, _mjcf_options(tau_max, physics, mu), hand=hand)
    _set_physics(root, physics, mu)
    asset = root.find("asset")
    if root.find("equality") is not None or asset is None or not len(asset):  # pragma: no cover - build_mjcf's
        raise AssertionError("the hand's MJCF has an <equality> or no materials in <asset>")
    ET.indent(root, space="  ")
    text = to_text(root)
    head, asset_end, rest = text.partition(_ASSET_END)
    bodies, worldbody_end, rest = rest.partition(_WORLDBODY_END)
    if not (asset_end and worldbody_end and rest.endswith(_ROOT_END)):  # pragma: no cover - as above
        raise AssertionError("the hand's MJCF text has no <asset>, <worldbody> or </mujoco> at depth 1")
    return head, bodies, rest[: -len(_ROOT_END)]


def _object_text(obj: RigidObject, pose: np.ndarray, mu: float, physics: PhysicsSettings) -> tuple[str, str, str]:
    """The object's parts of the scene text: ``(mesh assets, body, <equality>)``, indented as in the whole tree."""
    root = ET.Element("mujoco")
    ET.SubElement(root, "asset")
    ET.SubElement(root, "worldbody")
    add_object_body(root, obj, pose, mu, physics)
    ET.indent(root, space="  ")
    asset, worldbody, equality = root.find("asset"), root.find("worldbody"), root.find("equality")
    assert asset is not None and worldbody is not None and equality is not None  # made just above

    def inner(element: ET.Element) -> str:  # the children with the whitespace before each, as in the whole tree
        if not len(element):
            return ""
        return cast(str, element.text) + "".join(ET.tostring(c, encoding="unicode") for c in element).rstrip(" \n")

    equality.tail = None
    return inner(asset), inner(worldbody), "\n  " + ET.tostring(equality, encoding="unicode")


def _mjcf_options(tau_max: float | None, physics: PhysicsSettings, mu: float) -> MjcfOptions:
    """The export options of the scene's hand: the grasp's torque bound, the physics' step, friction ``mu``."""
    from ..export.mjcf import MjcfOptions

    return MjcfOptions(tau_max=tau_max, timestep=physics.timestep, friction=min(mu, 10.0), keyframes=False)


def warm_up(
    settings: Iterable[tuple[HandParameters, float | None, float]], physics: PhysicsSettings | None = None
) -> None:
    """Import MuJoCo and build the hand's part of the scene text of each ``(hand, tau_max, mu)`` of ``settings``.

    Both are what :func:`build_scene` uses, cached per process, so that processes forked afterwards
    start their first hold test without building them (:func:`fivehand.synthesis.synthesize.warm_up`
    and ``simulate DIR`` call it). Does nothing without MuJoCo: each hold test then reports it.
    """
    from ..hand.hand import shared_hand

    try:
        mujoco_module()
    except MissingDependency:
        return
    physics = PhysicsSettings() if physics is None else physics
    for params, tau_max, mu in dict.fromkeys(settings):
        _hand_text(shared_hand(params), tau_max, physics, float(mu))


def build_scene(grasp: Grasp, physics: PhysicsSettings | None = None, plan: ExecutionPlan | None = None) -> HoldScene:
    """The hold-test scene of ``grasp`` (see the module doc).

    Args:
        grasp: A :class:`fivehand.Grasp` with ``hand``, ``q``, ``object`` and ``mu``
            (e.g. one that ``synthesize`` wrote).
        physics: Default :class:`PhysicsSettings()`.
        plan: The :class:`~fivehand.execution.ExecutionPlan` to execute; default the
            document's (:attr:`fivehand.Grasp.execution_plan`).

    Raises:
        InvalidParameter: the grasp lacks a hand, q, an object or mu.
        MissingDependency: MuJoCo is not installed (``pip install fivehand[sim]``).
    """
    from ..execution.plan import ExecutionPlan
    from ..export.mjcf import joint_qpos_index

    mujoco = mujoco_module()
    check_simulable(grasp)
    # check_simulable refused a grasp without q or mu
    q, mu_grasp = cast(np.ndarray, grasp.q), cast(float, grasp.mu)
    plan = grasp.execution_plan if plan is None else plan
    if (
        not isinstance(plan, ExecutionPlan)
        or len(plan.grasp) != len(q)
        or not np.allclose(plan.grasp, q, rtol=0, atol=1e-9)
    ):
        raise InvalidParameter("plan", type(plan).__name__, "an ExecutionPlan of this grasp (its grasp equal to q)")
    physics = PhysicsSettings() if physics is None else physics
    hand = cast("Hand", grasp.load_hand())  # check_simulable: the grasp has a hand
    mu = float(mu_grasp)
    xml = _scene_text(hand, grasp.tau_max, physics, mu, cast("RigidObject", grasp.rigid_object), grasp.pose)
    model = mujoco.MjModel.from_xml_string(xml)

    qadr = joint_qpos_index(model)
    hand_qpos = np.array([qadr[j] for j in sorted(hand.q_index, key=hand.q_index.__getitem__)], dtype=int)
    hand_ctrl = np.array(
        [
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{j}_act")
            for j in sorted(hand.q_index, key=hand.q_index.__getitem__)
        ],
        dtype=int,
    )
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, BODY)
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, BODY)
    # a position servo: force = kp (ctrl - q) - kv qdot; the plan's kp
    model.actuator_gainprm[hand_ctrl, 0] = plan.kp
    model.actuator_biasprm[hand_ctrl, 1] = -plan.kp
    qpos0 = model.qpos0.copy()
    qpos0[hand_qpos] = plan.pregrasp
    ctrl = {}
    for name in ("pregrasp", "grasp", "squeeze"):
        ctrl[name] = np.zeros(model.nu)
        ctrl[name][hand_ctrl] = getattr(plan, name)
    hold = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, HOLD)
    return HoldScene(
        grasp,
        physics,
        xml,
        model,
        hand_qpos,
        hand_ctrl,
        int(model.jnt_qposadr[joint]),
        int(body),
        int(hold),
        plan,
        ctrl["pregrasp"],
        ctrl["grasp"],
        ctrl["squeeze"],
        qpos0,
    )


def check_simulable(grasp: object) -> None:
    """Refuse a grasp the hold test cannot run.

    That is anything but a :class:`fivehand.Grasp`, or one without a hand, q, an object or mu
    (a bare-contact document).

    Raises:
        InvalidParameter: naming the missing field.
    """
    from ..document.grasp import Grasp

    if not isinstance(grasp, Grasp):
        raise InvalidParameter("grasp", type(grasp).__name__, "a fivehand.Grasp (a grasp document)")
    grasp.require_physical("cannot be simulated")


def _set_physics(root: ET.Element, physics: PhysicsSettings, mu: float) -> None:
    """Solver options, gravity off, and the contact settings on the hand's collision class."""
    option = root.find("option")
    if option is None:  # pragma: no cover - build_mjcf writes it
        raise AssertionError("the hand's MJCF has no <option>")
    option.set("timestep", repr(float(physics.timestep)))
    option.set("integrator", physics.integrator)
    option.set("cone", physics.cone)
    option.set("impratio", repr(float(physics.impratio)))
    option.set("noslip_iterations", str(physics.noslip_iterations))
    option.set("gravity", "0 0 0")
    for flag in option.findall("flag"):
        option.remove(flag)
    ET.SubElement(option, "flag", multiccd="enable" if physics.multiccd else "disable")
    collision = root.find("default/default[@class='fivehand']/default[@class='fivehand_collision']/geom")
    if collision is None:  # pragma: no cover - build_mjcf writes it
        raise AssertionError("the hand's MJCF has no fivehand_collision geom default")
    for key, value in contact_attributes(mu, physics).items():
        collision.set(key, value)
