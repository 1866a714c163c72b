"""The grasp document ``fivehand-grasp/2`` and :class:`Grasp`, the one grasp of fivehand.

``synthesize`` returns and writes these grasps, ``analyze`` analyses them,
``view --grasp`` draws them. A document is a JSON object (docs/grasp-document.md
shows a complete, annotated one):

* ``format``: ``"fivehand-grasp/2"`` (always written; optional when read;
  ``fivehand-grasp/1``, the same document without ``plan``, is read too);
* ``units``: ``{"length": "m", "angle": "rad", "mass": "kg", "force": "N",
  "torque": "N m", "acceleration": "m/s^2"}`` (fixed; written for readers);
* ``frame``: ``"wrist"``: every position, normal, force, gravity, centre and
  wrench of the document is in the hand's wrist frame (root link ``wrist``);
* ``hand``: every :class:`~fivehand.HandParameters` field (:mod:`~fivehand.document.hand`);
* ``q``: joint angles [rad] by joint name (:mod:`.configuration`);
* ``object``: an object spec (:mod:`.object`), ``object_pose`` its placement
  in the wrist frame (:mod:`.pose`), ``mass`` [kg] (equal to the object's);
* ``gravity`` [m/s^2], ``mu`` (default of every contact), ``contact_model``
  (``fpc | pcwf | sfc``, default ``pcwf``), ``friction_edges`` (default 8),
  ``gamma`` [m] (soft-finger torsion), ``tau_max`` [N m] (joint torque bound);
* ``contacts``: each ``link`` (the hand link touching), ``position`` [m] on
  the object surface, ``normal`` (unit, pointing **into** the object, the
  direction the finger pushes), ``force`` [N] the finger applies at the
  stored force solution, ``loaded`` (false for a contact that touches but
  carries no load there: ``|force| <= LOAD_TOL``), optional ``mu``, ``gamma``;
* ``plan``: the execution plan, servo targets ``pregrasp``, ``grasp`` (= q)
  and ``squeeze`` with the ``kp``, ``tau_max``, contact stiffness and squeeze
  forces they assume (:mod:`~fivehand.document.plan`, :mod:`fivehand.execution`); written by
  ``synthesize``, absent from a document that has no hand or object. A
  document read without one (a ``/1`` document) gets its plan computed when
  it is executed (:attr:`Grasp.execution_plan`; ``fivehand plan DOC`` writes it);
* ``kind`` (``precision | power``), ``grasp_type`` (the Feix type the grasp meets, a name of
  :func:`fivehand.grasp_types.grasp_types`, when it was synthesised by type), ``metrics`` (typed: booleans, integers,
  numbers; see :data:`METRIC_TYPES`), ``provenance`` (``fivehand_version``,
  ``created_by``, ``job_id``, ``seed``, ``attempt``).

The analysis settings ``planar``, ``center`` [m] (torque reference, default the
object's COM at its pose, else the origin), ``torque_length`` [m] (default the
object's max radius, else ``max |p_i - c|``), ``external_wrench`` [N, N m] (default
the weight, mass x gravity, when both are given), ``min_normal_force``,
``max_normal_force`` [N] and ``objective`` (``l2 | normal``) complete it.

**A bare-contact document** (what ``fivehand analyze`` read before, e.g.
``examples/grasps/*.json``) is the subset without ``hand``, ``q`` and
``object``: contacts and analysis settings only, in any one frame; with
``"planar": true`` its vectors have 2 components and wrenches 3
(f_x, f_y, m_z). Any document without ``format`` is read as this version.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, cast

import numpy as np
import numpy.typing as npt
from pydantic import Field

from .._util.errors import InvalidParameter, UnknownName
from .._util.input_limits import (
    MAX_CONTACTS,
    MAX_COORDINATE,
    MAX_FORCE,
    MAX_FRICTION_EDGES,
    MAX_GAMMA,
    MAX_GRAVITY,
    MAX_MASS,
    MAX_MU,
    MAX_TAU,
    MAX_TORQUE_LENGTH,
    MIN_FRICTION_EDGES,
    MIN_TORQUE_LENGTH,
)
from .._util.validation import choice, number_in_range
from ..hand.parameters import HandParameters
from .configuration import angles_dict, angles_from, q_vector
from .hand import HandRecord, hand_dict, hand_parameters
from .object import ObjectSpec, build_object, object_spec
from .plan import PlanModel, plan_dict, plan_from
from .pose import PoseModel, pose_dict, pose_matrix
from .read import DocumentError, read_value
from .validate import Coordinate, FileModel, ForceComponent, Gamma, Mu, Name, Text, validate

if TYPE_CHECKING:
    from ..execution.plan import ExecutionPlan
    from ..grasp.contact import Contact
    from ..hand import Hand
    from ..objects import RigidObject

#: The ``format`` of the documents this module writes.
FORMAT = "fivehand-grasp/2"
#: The formats read: ``/1`` is ``/2`` without ``plan``.
READ_FORMATS = ("fivehand-grasp/1", "fivehand-grasp/2")
#: The units of every document.
UNITS: Mapping[str, str] = {
    "length": "m",
    "angle": "rad",
    "mass": "kg",
    "force": "N",
    "torque": "N m",
    "acceleration": "m/s^2",
}
#: A contact force of norm <= LOAD_TOL [N] is "no load" (``loaded: false``).
LOAD_TOL = 1e-9
#: Types of the metrics that are not numbers (the rest are floats).
METRIC_TYPES: Mapping[str, type] = {
    "force_closure": bool,
    "n_contacts": int,
    "worst_axis_infeasible": int,
    "sim_hold_gravity": bool,
    "sim_hold_6": int,
    "plan_holds": bool,
    "plan_contacts": int,
}
CONTACT_MODELS = ("fpc", "pcwf", "sfc")
GRASP_KINDS = ("precision", "power")

Vector = Annotated[list[float], Field(min_length=2, max_length=3, description="3 components (2 when planar)")]
Position = Annotated[
    list[Coordinate], Field(min_length=2, max_length=3, description="[m], 3 components (2 when planar)")
]
ForceVector = Annotated[
    list[ForceComponent], Field(min_length=2, max_length=3, description="[N], 3 components (2 when planar)")
]
NormalForce = Annotated[float, Field(ge=0, le=MAX_FORCE, description="[N]")]


class UnitsModel(FileModel):
    """The document's units (fixed)."""

    length: Literal["m"] = "m"
    angle: Literal["rad"] = "rad"
    mass: Literal["kg"] = "kg"
    force: Literal["N"] = "N"
    torque: Literal["N m"] = "N m"
    acceleration: Literal["m/s^2"] = "m/s^2"


class ProvenanceModel(FileModel):
    """Where a document came from."""

    fivehand_version: Text | None = None
    created_by: Annotated[Text | None, Field(description="the command or function that wrote it")] = None
    job_id: Text | None = None
    seed: Annotated[int | None, Field(ge=0, le=2**63 - 1)] = None
    attempt: Annotated[int | None, Field(ge=0, le=2**63 - 1, description="the synthesis candidate index")] = None
    mesh_repairs: Annotated[
        list[Text] | None,
        Field(max_length=16, description="what repair: true did to the object's mesh (fivehand.objects.mesh_check)"),
    ] = None


class ContactRecord(FileModel):
    """One contact (wrist frame)."""

    link: Annotated[Name | None, Field(description="hand link touching the object")] = None
    position: Annotated[Position, Field(description="contact point on the object surface [m]")]
    normal: Annotated[Vector, Field(description="unit normal INTO the object")]
    force: Annotated[ForceVector | None, Field(description="force the finger applies [N]")] = None
    loaded: Annotated[bool | None, Field(description="false: touches but |force| <= 1e-9 N")] = None
    mu: Mu | None = None
    gamma: Gamma | None = None


class GraspModel(FileModel):
    """A grasp document ``fivehand-grasp/2`` (see :mod:`fivehand.document.grasp`)."""

    format: Literal["fivehand-grasp/1", "fivehand-grasp/2"] | None = None
    kind: Literal["precision", "power"] | None = None
    grasp_type: Annotated[str | None, Field(min_length=1, max_length=64, description="grasp type (fivehand types)")] = (
        None
    )
    units: UnitsModel | None = None
    frame: Literal["wrist"] | None = None
    hand: HandRecord | None = None
    q: Annotated[
        dict[Name, float] | Annotated[list[float], Field(max_length=64)] | None,
        Field(description="{joint: angle [rad]}"),
    ] = None
    order: Annotated[list[Name] | None, Field(max_length=64, description="joint names of a list q")] = None
    object: ObjectSpec | None = None
    object_pose: PoseModel | None = None
    mass: Annotated[float | None, Field(gt=0, le=MAX_MASS, description="[kg]")] = None
    gravity: Annotated[
        list[Annotated[float, Field(ge=-MAX_GRAVITY, le=MAX_GRAVITY)]] | None,
        Field(min_length=3, max_length=3, description="[m/s^2]"),
    ] = None
    planar: bool = False
    mu: Mu | None = None
    contact_model: Literal["fpc", "pcwf", "sfc"] = "pcwf"
    friction_edges: Annotated[int, Field(ge=MIN_FRICTION_EDGES, le=MAX_FRICTION_EDGES)] = 8
    gamma: Gamma = 0.0
    tau_max: Annotated[float | None, Field(gt=0, le=MAX_TAU, description="joint torque bound [N m]")] = None
    center: Position | None = None
    torque_length: Annotated[float | None, Field(ge=MIN_TORQUE_LENGTH, le=MAX_TORQUE_LENGTH, description="[m]")] = None
    external_wrench: Annotated[list[ForceComponent] | None, Field(min_length=3, max_length=6)] = None
    min_normal_force: NormalForce = 0.0
    max_normal_force: NormalForce | None = None
    objective: Literal["l2", "normal"] = "l2"
    contacts: Annotated[list[ContactRecord], Field(min_length=1, max_length=MAX_CONTACTS)]
    plan: PlanModel | None = None
    metrics: Annotated[dict[Name, bool | int | float], Field(max_length=256)] = {}
    provenance: ProvenanceModel | None = None


@dataclass(frozen=True, eq=False)
class GraspContact:
    """One hand-object contact.

    Attributes:
        link: The hand link touching the object (e.g. ``"index_tip"``), or None.
        position: Contact point on the object surface [m], (3,) ((2,) planar).
        normal: Unit normal INTO the object (the push direction), same shape.
        force: Force the finger applies on the object [N] at the stored force
            solution, same shape, or None.
        mu: Friction coefficient of this contact (None: the grasp's ``mu``).
        gamma: Soft-finger torsion coefficient [m] (None: the grasp's ``gamma``).
    """

    link: str | None
    position: np.ndarray
    normal: np.ndarray
    force: np.ndarray | None = None
    mu: float | None = None
    gamma: float | None = None

    def __post_init__(self) -> None:
        for name in ("position", "normal", "force"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, np.array(value, dtype=float))

    @property
    def loaded(self) -> bool | None:
        """False when the contact carries no load (``|force| <= LOAD_TOL``); None without a force."""
        return None if self.force is None else bool(np.linalg.norm(self.force) > LOAD_TOL)

    def to_dict(self) -> dict[str, Any]:
        """The contact's file form: ``link`` (if any), ``position``, ``normal``, ``force`` and ``loaded``."""
        d: dict[str, Any] = {} if self.link is None else {"link": self.link}
        d["position"] = _floats(self.position)
        d["normal"] = _floats(self.normal)
        if self.force is not None:
            d["force"] = _floats(self.force)
            d["loaded"] = self.loaded
        for key in ("mu", "gamma"):
            if getattr(self, key) is not None:
                d[key] = float(getattr(self, key))
        return d


@dataclass(frozen=True, eq=False)
class Grasp:
    """A grasp: contacts, and optionally the hand, its configuration and the object.

    The fields are those of the document (module doc), in code form: ``q`` is
    the (25,) configuration in Pinocchio's order (:attr:`angles` gives it by
    name), ``object_pose`` a 4x4 transform (object frame -> wrist frame),
    vectors are numpy arrays. Everything is checked on construction; a bad
    value raises :class:`~fivehand.InvalidParameter` naming the
    document field (e.g. ``contacts[1].normal``). Normals are normalised.

    Build one with :meth:`load` / :meth:`from_dict`, or directly; write it with
    :meth:`save` (atomic) / :meth:`to_dict`.
    """

    contacts: tuple[GraspContact, ...]
    hand: HandParameters | None = None
    q: np.ndarray | None = None
    object: Mapping[str, Any] | None = None
    object_pose: np.ndarray | None = None
    mass: float | None = None
    gravity: np.ndarray | None = None
    mu: float | None = None
    contact_model: str = "pcwf"
    friction_edges: int = 8
    gamma: float = 0.0
    tau_max: float | None = None
    planar: bool = False
    center: np.ndarray | None = None
    torque_length: float | None = None
    external_wrench: np.ndarray | None = None
    min_normal_force: float = 0.0
    max_normal_force: float | None = None
    objective: str = "l2"
    kind: str | None = None
    grasp_type: str | None = None
    #: The :class:`fivehand.execution.ExecutionPlan`, or None (see :attr:`execution_plan`).
    plan: Any = None
    metrics: Mapping[str, bool | int | float] = field(default_factory=dict)
    provenance: Mapping[str, Any] = field(default_factory=dict)
    #: Folder that relative mesh paths of ``object`` are taken from (not written).
    base_dir: Path | None = field(default=None, repr=False)
    #: The pose's quaternion [x, y, z, w] as written (``object_pose`` is derived from it, so that
    #: a document reads back bit for bit); computed from ``object_pose`` when not given.
    quaternion_xyzw: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        _check(self)

    # -- the document ----------------------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str | Path) -> Grasp:
        """Read and check the grasp document at ``path``.

        Raises:
            DocumentError: one line naming the file, the field and the allowed values.
        """
        data = read_value(path)
        try:
            return cls.from_dict(data, base_dir=Path(path).expanduser().parent)
        except (InvalidParameter, UnknownName, DocumentError) as exc:
            raise DocumentError(path, str(exc)) from None

    def save(self, path: str | Path) -> None:
        """Write the document to ``path`` atomically (UTF-8 JSON)."""
        from .._util.atomic import write_text_atomic

        write_text_atomic(path, self.to_json())

    def to_json(self) -> str:
        """The document as JSON text (indented, NaN refused)."""
        return json.dumps(self.to_dict(), indent=2, allow_nan=False) + "\n"

    def to_dict(self) -> dict[str, Any]:
        """The document (JSON-able); ``Grasp.from_dict(g.to_dict())`` is ``g``."""
        d: dict[str, Any] = {"format": FORMAT}
        if self.kind is not None:
            d["kind"] = self.kind
        if self.grasp_type is not None:
            d["grasp_type"] = self.grasp_type
        d["units"] = dict(UNITS)
        if not self.planar:
            d["frame"] = "wrist"
        if self.hand is not None:
            d["hand"] = hand_dict(self.hand)
            d["q"] = angles_dict(_hand(self.hand), cast(np.ndarray, self.q))  # q comes with hand (checked)
        if self.object is not None:
            d["object"] = dict(self.object)
            d["object_pose"] = {
                "position": _floats(self.pose[:3, 3]),
                "quaternion_xyzw": _floats(cast(np.ndarray, self.quaternion_xyzw)),  # set with object
            }
        for key in ("mass", "gravity", "mu"):
            if getattr(self, key) is not None:
                d[key] = _plain(getattr(self, key))
        d["planar"] = self.planar
        d["contact_model"] = self.contact_model
        d["friction_edges"] = self.friction_edges
        if self.gamma or self.contact_model == "sfc":
            d["gamma"] = self.gamma
        for key in ("tau_max", "center", "torque_length", "external_wrench"):
            if getattr(self, key) is not None:
                d[key] = _plain(getattr(self, key))
        d["min_normal_force"] = self.min_normal_force
        d["max_normal_force"] = self.max_normal_force
        d["objective"] = self.objective
        d["contacts"] = [c.to_dict() for c in self.contacts]
        if self.plan is not None:
            d["plan"] = plan_dict(_hand(self.hand), self.plan)
        if self.metrics:
            d["metrics"] = dict(self.metrics)
        if self.provenance:
            d["provenance"] = dict(self.provenance)
        return d

    @classmethod
    def from_dict(cls, data: Any, base_dir: str | Path | None = None) -> Grasp:
        """Check a decoded document (module doc) and build the grasp.

        ``base_dir``: the folder relative mesh paths are taken from.

        Raises:
            InvalidParameter: naming the first bad field and the allowed values.
        """
        _refuse_old_formats(data)
        m = validate(GraspModel, data, root="grasp")
        raw = data if isinstance(data, dict) else {}
        hand = None if m.hand is None else hand_parameters(raw["hand"])
        q = None
        if m.q is not None:
            if hand is None:
                raise InvalidParameter("hand", "<missing>", "the hand's parameters, required with q")
            q = q_vector(_hand(hand), angles_from(raw["q"], raw.get("order")))
        elif m.order is not None:
            raise InvalidParameter("order", m.order, "absent without q")
        contacts = []
        for i, (c, _rc) in enumerate(zip(m.contacts, raw["contacts"], strict=False)):
            contact = GraspContact(c.link, c.position, c.normal, c.force, c.mu, c.gamma)  # type: ignore[arg-type]  # lists: GraspContact makes them arrays
            if c.loaded is not None and c.loaded != contact.loaded:
                allowed = (
                    "absent without a force"
                    if contact.force is None
                    else f"{contact.loaded} (|force| {'>' if contact.loaded else '<='} {LOAD_TOL:g} N)"
                )
                raise InvalidParameter(f"contacts[{i}].loaded", c.loaded, allowed)
            contacts.append(contact)
        return cls(
            contacts=tuple(contacts),
            hand=hand,
            q=q,
            object=None if m.object is None else object_spec(raw["object"]),
            object_pose=None if m.object_pose is None else pose_matrix(m.object_pose),
            quaternion_xyzw=None if m.object_pose is None else m.object_pose.quaternion_xyzw,  # type: ignore[arg-type]  # lists: _check makes them arrays
            mass=m.mass,
            gravity=m.gravity,  # type: ignore[arg-type]
            mu=m.mu,
            contact_model=m.contact_model,
            friction_edges=m.friction_edges,
            gamma=m.gamma,
            tau_max=m.tau_max,
            planar=m.planar,
            center=m.center,  # type: ignore[arg-type]
            torque_length=m.torque_length,
            external_wrench=m.external_wrench,  # type: ignore[arg-type]
            min_normal_force=m.min_normal_force,
            max_normal_force=m.max_normal_force,
            objective=m.objective,
            kind=m.kind,
            grasp_type=m.grasp_type,
            plan=None if m.plan is None else plan_from(_hand(hand), raw["plan"], m.plan),
            metrics=dict(m.metrics),
            provenance={} if m.provenance is None else m.provenance.model_dump(exclude_none=True),
            base_dir=None if base_dir is None else Path(base_dir),
        )

    # -- derived values ----------------------------------------------------------------------------------------

    @functools.cached_property
    def execution_plan(self) -> ExecutionPlan:
        """The :class:`fivehand.execution.ExecutionPlan`: :attr:`plan`, else computed from the document.

        Computed by :func:`fivehand.execution.plan_grasp`.

        Raises:
            InvalidParameter: a document without a hand, q, an object or mu.
        """
        if self.plan is not None:
            return self.plan
        from ..execution.plan import plan_grasp

        return plan_grasp(self).plan

    @property
    def angles(self) -> dict[str, float] | None:
        """``{joint: angle}`` [rad] in :data:`fivehand.JOINTS` order, or None without q."""
        return None if self.q is None else angles_dict(_hand(self.hand), self.q)

    @property
    def pose(self) -> np.ndarray:
        """``object_pose``, identity when not given, (4, 4)."""
        return np.eye(4) if self.object_pose is None else self.object_pose

    @functools.cached_property
    def rigid_object(self) -> RigidObject | None:
        """The :class:`~fivehand.objects.RigidObject` of ``object`` (object frame), or None."""
        return None if self.object is None else build_object(dict(self.object), self.base_dir)

    def load_hand(self) -> Hand | None:
        """The :class:`~fivehand.Hand` of ``hand`` (cached), or None."""
        return None if self.hand is None else _hand(self.hand)

    def analysis_center(self) -> np.ndarray:
        """Torque reference [m]: ``center``, else the object's COM at its pose, else the origin."""
        if self.center is not None:
            return self.center
        if self.object is not None:
            return self.pose[:3, :3] @ cast("RigidObject", self.rigid_object).com + self.pose[:3, 3]
        return np.zeros(2 if self.planar else 3)

    def analysis_torque_length(self) -> float | None:
        """``torque_length``, else the object's max radius, else None (``max |p_i - c|``)."""
        if self.torque_length is not None:
            return self.torque_length
        return None if self.object is None else float(cast("RigidObject", self.rigid_object).max_radius)

    def analysis_wrench(self) -> np.ndarray | None:
        """``external_wrench``, else the weight ``[mass * gravity, 0, 0, 0]`` when both are known."""
        if self.external_wrench is not None:
            return self.external_wrench
        if self.mass is not None and self.gravity is not None:
            return np.r_[self.mass * self.gravity, np.zeros(3)]
        return None

    def analysis_contacts(self) -> tuple[Contact, ...]:
        """The contacts as :class:`fivehand.grasp.Contact` (their mu, model and gamma)."""
        from ..grasp.contact import Contact

        return tuple(
            Contact(
                c.position,
                c.normal,
                self.mu if c.mu is None else c.mu,  # type: ignore[arg-type]  # no mu: Contact raises InvalidParameter
                self.contact_model,
                self.gamma if c.gamma is None else c.gamma,
            )
            for c in self.contacts
        )

    def with_provenance(self, **fields: Any) -> Grasp:
        """A copy whose provenance has ``fields`` added or replaced."""
        return replace(self, provenance={**self.provenance, **fields})

    def require_physical(self, without: str) -> None:
        """Check that the document has what a physical use needs: a hand, q, an object and mu.

        Args:
            without: What a bare-contact document cannot do, e.g. ``"cannot be simulated"``,
                said in the message.

        Raises:
            InvalidParameter: naming the first of the four fields the document lacks.
        """
        for name in ("hand", "q", "object", "mu"):
            if getattr(self, name) is None:
                raise InvalidParameter(
                    name,
                    "<missing>",
                    f"a grasp document with a hand, q, an object and mu (a bare-contact document {without})",
                )


# -- checks --------------------------------------------------------------------------------------------------------


def _check(g: Grasp) -> None:
    """Every rule of the document on a grasp built in code or from a file (see module doc)."""

    def setattr_(name: str, value: Any) -> None:
        object.__setattr__(g, name, value)

    if not isinstance(g.planar, bool):
        raise InvalidParameter("planar", g.planar, "true | false")
    dim = 2 if g.planar else 3
    choice("contact_model", g.contact_model, CONTACT_MODELS)
    if g.planar and g.contact_model == "sfc":
        raise InvalidParameter("contact_model", g.contact_model, "fpc | pcwf for a planar grasp")
    if (
        isinstance(g.friction_edges, bool)
        or not isinstance(g.friction_edges, (int, np.integer))
        or not MIN_FRICTION_EDGES <= g.friction_edges <= MAX_FRICTION_EDGES
    ):
        raise InvalidParameter(
            "friction_edges", g.friction_edges, f"an integer in [{MIN_FRICTION_EDGES}, {MAX_FRICTION_EDGES}]"
        )
    setattr_("friction_edges", int(g.friction_edges))
    setattr_("gamma", number_in_range("gamma", g.gamma, 0.0, MAX_GAMMA, "m"))
    if g.mu is not None:
        setattr_("mu", number_in_range("mu", g.mu, 0.0, MAX_MU))
    if g.kind is not None:
        choice("kind", g.kind, GRASP_KINDS)
    if g.grasp_type is not None:
        from ..grasp_types import grasp_type

        grasp_type(g.grasp_type)  # UnknownName listing the types
    choice("objective", g.objective, ("l2", "normal"))
    if g.planar and (g.hand is not None or g.object is not None):
        raise InvalidParameter("planar", True, "false for a document with a hand or an object")

    contacts = tuple(g.contacts) if isinstance(g.contacts, (list, tuple)) else None
    if not contacts or not all(isinstance(c, GraspContact) for c in contacts):
        raise InvalidParameter("contacts", g.contacts, "a non-empty list of contacts")
    if len(contacts) > MAX_CONTACTS:
        raise InvalidParameter("contacts", f"<{len(contacts)} contacts>", f"at most {MAX_CONTACTS} contacts")
    hand = None
    if g.hand is not None:
        if not isinstance(g.hand, HandParameters):
            raise InvalidParameter("hand", g.hand, "a fivehand.HandParameters")
        hand = _hand(g.hand)
        if g.q is None:
            raise InvalidParameter("q", "<missing>", "the hand's configuration, required with hand")
        q = _vector("q", g.q, hand.model.nq)
        bad = np.flatnonzero((q < hand.lower - 1e-12) | (q > hand.upper + 1e-12))
        if len(bad):
            joint = next(j for j, i in hand.q_index.items() if i == bad[0])
            q_vector(hand, {joint: q[bad[0]]})  # raises naming q.<joint> and its limits
        setattr_("q", q)
    elif g.q is not None:
        raise InvalidParameter("hand", "<missing>", "the hand's parameters, required with q")

    checked = []
    for i, c in enumerate(contacts):
        name = f"contacts[{i}]"
        if c.link is not None:
            if not isinstance(c.link, str):
                raise InvalidParameter(f"{name}.link", c.link, "a link name")
            if hand is not None and not hand.model.existFrame(c.link):
                raise InvalidParameter(
                    f"{name}.link", c.link, "a link of the hand, e.g. index_tip, thumb_distal, wrist"
                )
        p = _vector(f"{name}.position", c.position, dim, MAX_COORDINATE, "m")
        n = _vector(f"{name}.normal", c.normal, dim)
        peak = float(np.max(np.abs(n)))
        if not peak > 0.0:
            raise InvalidParameter(f"{name}.normal", n.tolist(), "a non-zero vector (unit, into the object)")
        length = peak * float(np.linalg.norm(n / peak))  # no overflow or underflow for any finite n
        f = None if c.force is None else _vector(f"{name}.force", c.force, dim, MAX_FORCE, "N")
        mu = None if c.mu is None else number_in_range(f"{name}.mu", c.mu, 0.0, MAX_MU)
        gamma = None if c.gamma is None else number_in_range(f"{name}.gamma", c.gamma, 0.0, MAX_GAMMA, "m")
        if mu is None and g.mu is None:
            raise InvalidParameter("mu", "<missing>", "a friction coefficient >= 0 (or one in every contact)")
        n = n if abs(length - 1.0) <= 1e-12 else (n / peak) / (length / peak)  # a unit normal is kept bit for bit
        checked.append(GraspContact(c.link, p, n, f, mu, gamma))
    setattr_("contacts", tuple(checked))
    if g.tau_max is not None:
        setattr_("tau_max", number_in_range("tau_max", g.tau_max, 0.0, MAX_TAU, "N m", lo_open=True))

    if g.object is not None:
        setattr_("object", object_spec(dict(g.object)) if isinstance(g.object, Mapping) else object_spec(g.object))
        obj = cast("RigidObject", g.rigid_object)  # g.object is given
        obj_mass = cast(float, obj.mass)  # a RigidObject resolves its mass on construction
        if g.mass is None:
            setattr_("mass", float(obj_mass))
        elif abs(g.mass - obj_mass) > 1e-9 * obj_mass:
            raise InvalidParameter("mass", g.mass, f"the object's mass, {obj_mass:.12g} kg")
    elif g.object_pose is not None:
        raise InvalidParameter("object_pose", "<given>", "absent without an object")
    if g.object is not None:
        pose = pose_dict(g.pose)  # checks it is rigid
        if g.quaternion_xyzw is not None:  # the written quaternion, unless the matrix was changed since
            written = pose_matrix(PoseModel(position=pose["position"], quaternion_xyzw=_floats(g.quaternion_xyzw)))
            if np.allclose(written, g.pose, atol=1e-12):
                pose["quaternion_xyzw"] = _floats(g.quaternion_xyzw)
        setattr_("object_pose", pose_matrix(PoseModel(**pose)))
        setattr_("quaternion_xyzw", np.array(pose["quaternion_xyzw"]))
    if g.mass is not None:
        setattr_("mass", number_in_range("mass", g.mass, 0.0, MAX_MASS, "kg", lo_open=True))
    if g.gravity is not None:
        setattr_("gravity", _vector("gravity", g.gravity, 3, MAX_GRAVITY, "m/s^2"))
    if g.center is not None:
        setattr_("center", _vector("center", g.center, dim, MAX_COORDINATE, "m"))
    if g.torque_length is not None:
        setattr_(
            "torque_length",
            number_in_range("torque_length", g.torque_length, MIN_TORQUE_LENGTH, MAX_TORQUE_LENGTH, "m"),
        )
    if g.external_wrench is not None:
        setattr_(
            "external_wrench", _vector("external_wrench", g.external_wrench, 3 if g.planar else 6, MAX_FORCE, "N, N m")
        )
    setattr_("min_normal_force", number_in_range("min_normal_force", g.min_normal_force, 0.0, MAX_FORCE, "N"))
    if g.max_normal_force is not None:
        setattr_(
            "max_normal_force",
            number_in_range(
                "max_normal_force",
                g.max_normal_force,
                g.min_normal_force,
                MAX_FORCE,
                "N",
                hint="must be >= min_normal_force",
            ),
        )
    if g.plan is not None:
        _check_plan(g, hand)
    setattr_("metrics", typed_metrics(g.metrics))
    setattr_("provenance", dict(g.provenance))


def _check_plan(g: Grasp, hand: Hand | None) -> None:
    """The plan belongs to this document.

    Its grasp is q, its tau_max the document's, one force per contact, its targets within
    the joint limits.
    """
    from ..execution.plan import ExecutionPlan

    plan = g.plan
    if not isinstance(plan, ExecutionPlan):
        raise InvalidParameter("plan", type(plan).__name__, "a fivehand.execution.ExecutionPlan")
    if hand is None or g.object is None:
        raise InvalidParameter("plan", "<given>", "absent without a hand and an object")
    if len(plan.grasp) != hand.model.nq or not np.allclose(plan.grasp, cast(np.ndarray, g.q), rtol=0, atol=1e-9):
        raise InvalidParameter(
            "plan.grasp",
            "<differs from q>",
            "the document's q (within 1e-9 rad)",
            hint="the plan is stale: recompute it (fivehand plan DOC)",
        )
    if len(plan.forces) != len(g.contacts):
        raise InvalidParameter("plan.forces", f"<{len(plan.forces)} forces>", f"one per contact ({len(g.contacts)})")
    if (plan.tau_max is None) != (g.tau_max is None) or (
        plan.tau_max is not None and abs(plan.tau_max - cast(float, g.tau_max)) > 1e-12 * cast(float, g.tau_max)
    ):
        raise InvalidParameter("plan.tau_max", plan.tau_max, f"the document's tau_max ({g.tau_max})")
    for key in ("pregrasp", "squeeze"):
        v = getattr(plan, key)
        bad = np.flatnonzero((v < hand.lower - 1e-9) | (v > hand.upper + 1e-9))
        if len(bad):
            joint = next(j for j, i in hand.q_index.items() if i == bad[0])
            q_vector(hand, {joint: v[bad[0]]}, prefix=f"plan.{key}")  # raises naming the joint and its limits


def typed_metrics(metrics: Mapping[str, Any]) -> dict[str, bool | int | float]:
    """Metrics as the document types them: :data:`METRIC_TYPES`, floats for the rest."""
    out: dict[str, bool | int | float] = {}
    for name, value in metrics.items():
        kind = METRIC_TYPES.get(name, float)
        v = value.item() if hasattr(value, "item") else value
        if kind is bool:
            if v not in (0, 1, True, False):
                raise InvalidParameter(f"metrics.{name}", v, "true | false")
            out[name] = bool(v)
        elif kind is int:
            if isinstance(v, bool) or not float(v).is_integer():
                raise InvalidParameter(f"metrics.{name}", v, "an integer")
            out[name] = int(v)
        else:
            out[name] = number_in_range(f"metrics.{name}", v, -np.inf, np.inf)
    return out


def _refuse_old_formats(data: Any) -> None:
    """The grasp files of fivehand 0.1's ``synthesize`` / ``view`` get a message saying how to convert."""
    if not isinstance(data, dict) or "format" in data:
        return
    obj = data.get("object")
    if (
        "contacts_frame" in data
        or (isinstance(obj, dict) and "pose" in obj)
        or (isinstance(data.get("q"), list) and "order" not in data)
    ):
        raise InvalidParameter(
            "format",
            "<missing>",
            f"{FORMAT!r}",
            hint="this is a grasp file of an older fivehand (results format fivehand-batch/1): re-run "
            "`fivehand synthesize JOBFILE --out NEWDIR` to get grasp documents, or write q by joint name, "
            "the object as in job files and object_pose as {position, quaternion_xyzw}",
        )


def _hand(params: HandParameters | None) -> Hand:
    """The shared :class:`~fivehand.Hand` of ``params`` (the checks refuse q or a plan without a hand)."""
    from ..hand.hand import shared_hand

    if params is None:  # pragma: no cover - refused by the document's checks
        raise AssertionError("a grasp document with q or a plan has a hand")
    return shared_hand(params)


def _vector(name: str, value: Any, n: int, bound: float = np.inf, unit: str = "") -> np.ndarray:
    """``value`` as a (n,) float array of finite components within ±``bound``."""
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(name, value, f"{n} numbers") from None
    if a.shape != (n,):
        raise InvalidParameter(name, a.tolist() if a.size < 40 else f"<shape {a.shape}>", f"{n} numbers")
    if not np.all(np.isfinite(a)):
        raise InvalidParameter(name, a.tolist(), f"{n} finite numbers")
    if np.any(np.abs(a) > bound):
        raise InvalidParameter(name, a.tolist(), f"{n} numbers within ±{bound:g}" + (f" {unit}" if unit else ""))
    return a


def _floats(a: npt.ArrayLike) -> list[float]:
    return [float(x) for x in np.asarray(a, dtype=float).ravel()]


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return _floats(v)
    return float(v) if isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool) else v


__all__ = [
    "FORMAT",
    "READ_FORMATS",
    "Grasp",
    "GraspContact",
    "GraspModel",
    "LOAD_TOL",
    "METRIC_TYPES",
    "UNITS",
    "typed_metrics",
]
