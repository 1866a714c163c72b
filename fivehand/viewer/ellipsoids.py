"""The compliance of a grasp drawn in a :class:`~fivehand.viewer.Scene`.

:func:`show_compliance` draws, at the grasp's centre c, the **compliance
ellipsoid**: the displacements of c under every force of ``force`` newtons
through it, {C_t f : ‖f‖ <= force} with C_t the translational compliance
(:meth:`~fivehand.compliance.GraspStiffness.translational_compliance`,
[m/N]), magnified so that it can be seen. Its semi-axes are
``magnification · force · c_i`` along the eigenvectors v_i of C_t (c_i its
eigenvalues): long axes are the soft directions. The principal directions are
drawn as arrows from c along each semi-axis, and the first controllable
internal forces (columns of E) as arrows ending at the contacts, the way
:meth:`Scene.show_forces` draws a finger's push.

:func:`show_grasp_compliance` draws a grasp document (hand, object, contacts) with
it: the page of ``fivehand stiffness --html``.

The geometry is computed by pure functions (:func:`compliance_ellipsoid`,
:func:`internal_force_arrows`) that the drawing only sends to meshcat.
Coordinates: the wrist frame [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import meshcat
import meshcat.geometry as mg
import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range, positive_number
from . import markers

if TYPE_CHECKING:
    from ..compliance import ComplianceAnalysis, GraspStiffness
    from ..document.grasp import Grasp
    from ..hand import Hand
    from ..objects import RigidObject
    from .scene import Scene

ELLIPSOID_COLOR = 0xFDB462
AXIS_COLORS = (0xE7298A, 0x66A61E, 0x7570B3)  # softest, middle, stiffest axis
INTERNAL_COLORS = (0x1B9E77, 0xD95F02, 0x7570B3, 0xE6AB02, 0xA6761D)


@dataclass(frozen=True)
class EllipsoidMarker:
    """An ellipsoid to draw: the unit sphere mapped by ``transform``.

    Attributes:
        center: shape (3,), its centre [m].
        axes: shape (3, 3), unit principal directions as columns, softest first.
        semi_axes: shape (3,), descending [m].
        transform: 4x4, ``[axes · diag(semi_axes), center; 0, 1]``.
        magnification: drawn length per metre of displacement.
        force: the force magnitude [N] it shows the displacements for.
    """

    center: np.ndarray
    axes: np.ndarray
    semi_axes: np.ndarray
    transform: np.ndarray
    magnification: float
    force: float


def ellipsoid_transform(center: npt.ArrayLike, axes: npt.ArrayLike, semi_axes: npt.ArrayLike) -> np.ndarray:
    """4x4 transform taking the unit sphere to the ellipsoid (``axes`` (3, 3) columns)."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(axes, dtype=float) * np.asarray(semi_axes, dtype=float)
    T[:3, 3] = center
    return T


def _stiffness(analysis: ComplianceAnalysis | GraspStiffness) -> GraspStiffness:
    return cast("GraspStiffness", getattr(analysis, "stiffness", analysis))  # an analysis's, or itself


def compliance_ellipsoid(
    analysis: ComplianceAnalysis | GraspStiffness,
    force: float = 1.0,
    magnification: float | None = None,
    size: float | None = None,
) -> EllipsoidMarker:
    """The compliance ellipsoid of a :class:`~fivehand.compliance.ComplianceAnalysis`.

    Args:
        analysis: the analysis (or its :class:`~fivehand.compliance.GraspStiffness`).
        force: force magnitude [N].
        magnification: drawn metres per metre of displacement; default such
            that the largest semi-axis is ``size``.
        size: largest drawn semi-axis [m] when ``magnification`` is None;
            default half the grasp's size L.

    Raises:
        SingularGrasp: a force through the centre is not resisted.
    """
    st = _stiffness(analysis)
    force = positive_number("force", force, "N")
    Ct = st.translational_compliance()
    c, V = np.linalg.eigh(0.5 * (Ct + Ct.T))
    c, V = np.clip(c[::-1], 0.0, None), V[:, ::-1]
    if magnification is None:
        size = 0.5 * st.length if size is None else positive_number("size", size, "m")
        magnification = size / (force * c[0]) if c[0] > 0 else 1.0
    else:
        magnification = positive_number("magnification", magnification)
    semi = magnification * force * c
    center = np.array(st.center, dtype=float)
    return EllipsoidMarker(center, V, semi, ellipsoid_transform(center, V, semi), float(magnification), force)


def internal_force_arrows(
    analysis: ComplianceAnalysis, count: int = 3, length: float | None = None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """The first ``count`` controllable internal forces as arrows at the contacts.

    Returns one ``(points (m, 3), vectors (m, 3))`` per column of E: each
    contact's force part [N], scaled so the longest arrow of the column is
    ``length`` [m] (default a third of the grasp size L).
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise InvalidParameter("count", count, "an integer >= 0")
    p = analysis.problem
    length = p.length / 3.0 if length is None else positive_number("length", length, "m")
    E = analysis.subspaces.controllable_internal_forces
    out = []
    for k in range(min(count, E.shape[1])):
        f = E[p.translation_index, k]  # (m, 3)
        top = float(np.max(np.linalg.norm(f, axis=1)))
        if top > 0:
            out.append((np.array(p.positions), f * (length / top)))
    return out


def _draw(node: meshcat.Visualizer, seg: markers.Segment, material: mg.Material) -> None:
    node.set_object(mg.Cylinder(seg.length, radiusTop=seg.radius_top, radiusBottom=seg.radius_bottom), material)
    node.set_transform(seg.transform)


def show_compliance(
    scene: Scene,
    analysis: ComplianceAnalysis,
    *,
    force: float = 1.0,
    magnification: float | None = None,
    size: float | None = None,
    internal_forces: int = 3,
    opacity: float = 0.45,
    name: str = "compliance",
) -> EllipsoidMarker:
    """Draw the compliance ellipsoid, its principal directions and internal forces.

    Args:
        scene: a :class:`~fivehand.viewer.Scene`.
        analysis: a :class:`~fivehand.compliance.ComplianceAnalysis`.
        force: as in :func:`compliance_ellipsoid`.
        magnification: as in :func:`compliance_ellipsoid`.
        size: as in :func:`compliance_ellipsoid`.
        internal_forces: how many columns of E to draw (0: none).
        opacity: of the ellipsoid, in (0, 1].
        name: the layer under the scene's root (redrawn on each call).

    Returns:
        The :class:`EllipsoidMarker` drawn.

    A transparent object drawn *before* it around the same centre hides the ellipsoid
    (three.js draws transparent objects at equal depth in the order they were added, and
    the object's faces then occlude it): draw the ellipsoid first, as
    :func:`show_grasp_compliance` does.
    """
    marker = compliance_ellipsoid(analysis, force, magnification, size)
    opacity = number_in_range("opacity", opacity, 0.0, 1.0, lo_open=True)
    layer = scene.root[name]
    layer.delete()
    layer["ellipsoid"].set_object(
        mg.Sphere(1.0), mg.MeshPhongMaterial(color=ELLIPSOID_COLOR, transparent=opacity < 1, opacity=opacity)
    )
    layer["ellipsoid"].set_transform(marker.transform)
    radius = max(float(marker.semi_axes[0]) / 40.0, 1e-4)
    for i in range(3):
        a = marker.semi_axes[i]
        if a <= 1e-12:
            continue
        vec = a * marker.axes[:, i]
        material = mg.MeshPhongMaterial(color=AXIS_COLORS[i])
        for part, seg in zip(("shaft", "head"), markers.arrow(marker.center + vec, vec, radius), strict=False):
            _draw(layer[f"axes/{i}/{part}"], seg, material)
    for k, (points, vectors) in enumerate(internal_force_arrows(analysis, internal_forces)):
        material = mg.MeshPhongMaterial(color=INTERNAL_COLORS[k % len(INTERNAL_COLORS)])
        for j, (p, v) in enumerate(zip(points, vectors, strict=False)):
            if np.linalg.norm(v) < 1e-9:
                continue
            for part, seg in zip(("shaft", "head"), markers.arrow(p, v, radius), strict=False):
                _draw(layer[f"internal/{k}/{j}/{part}"], seg, material)
    return marker


#: Opacity of the object under :func:`show_grasp_compliance` (the ellipsoid sits inside it).
OBJECT_OPACITY = 0.25


def show_grasp_compliance(
    scene: Scene, grasp: Grasp, analysis: ComplianceAnalysis, *, object_opacity: float = OBJECT_OPACITY, **options: Any
) -> EllipsoidMarker:
    """Draw a grasp document with its compliance.

    That is the hand at ``grasp.q``, the object (faint), the contacts, and
    :func:`show_compliance` of ``analysis`` (e.g.
    :func:`fivehand.compliance.document.grasp_compliance` of ``grasp``); ``options`` go to it.

    Returns:
        The :class:`EllipsoidMarker` drawn.

    Raises:
        SingularGrasp: a force through the centre is not resisted (no compliance ellipsoid).
    """
    compliance_ellipsoid(
        analysis, options.get("force", 1.0), options.get("magnification"), options.get("size")
    )  # raises before anything is drawn
    scene.show_hand(cast("Hand", grasp.load_hand()), grasp.q)  # a document to view has a hand
    marker = show_compliance(scene, analysis, **options)
    if grasp.object is not None:  # after the ellipsoid: see show_compliance
        scene.show_object(cast("RigidObject", grasp.rigid_object), grasp.pose, opacity=object_opacity)
    scene.show_contacts(np.array([c.position for c in grasp.contacts]))
    return marker
