"""Compliance analysis of a grasp document (:class:`fivehand.Grasp`): what ``fivehand stiffness`` prints.

A document is analysed with the conventions it states for its other metrics,
so that the numbers of ``fivehand stiffness``, ``fivehand analyze`` and the
synthesiser agree:

* it needs ``hand``, ``q`` and a ``link`` on every contact (the hand's
  Jacobians); a bare-contact document is refused (:class:`InvalidParameter`
  naming ``hand``);
* the contact model is the document's ``contact_model``: ``pcwf`` or ``sfc``;
  a frictionless ``fpc`` contact has no tangential stiffness and is refused;
* the centre c of K and of the wrenches is
  :meth:`~fivehand.Grasp.analysis_center`: the document's ``center``, else the
  object's centre of mass at its pose (the reference of ε and of the weight);
* the torque length ρ of ``sigma_min_G`` and the isotropy is
  :meth:`~fivehand.Grasp.analysis_torque_length` (the document's
  ``torque_length``, else the object's max radius), else the largest contact
  distance from c: the scale ε is computed at, so ``sigma_min_G`` is
  dimensionless and comparable across objects. SynGrasp's physical units are
  ``torque_length=1`` m in :func:`~fivehand.compliance.analyze_compliance`;
* **every contact is a spring, loaded or not.** A contact with ``loaded:
  false`` touches the object: it carries no force in the stored
  minimal-force solution, but that is one of many equilibria, and a grasp is
  held squeezed (internal forces preload every contact; the default pad model
  is linearised at a preload of 1 N at every contact). A small displacement
  that presses into it meets its spring. ``loaded_only=True`` drops them (a
  lower bound: the grasp held by the loaded contacts alone).

:func:`compliance_metrics` gives the two numbers a results table records per
grasp (``stiffness_min`` [N/m] and ``sigma_min_G``); :func:`compliance_report`
the JSON-able dict the command prints.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from ..hand.names import JOINTS
from .analysis import ComplianceAnalysis
from .problem import build_compliance_problem
from .stiffness import ContactStiffness, PadModel, contact_stiffness

if TYPE_CHECKING:
    from ..document.grasp import Grasp
    from ..hand import Hand

#: The metrics a synthesised document and ``results.csv`` carry (see :func:`compliance_metrics`).
METRICS: tuple[str, ...] = ("stiffness_min", "sigma_min_G")


def check_document(grasp: Grasp) -> None:
    """Raise :class:`InvalidParameter` unless ``grasp`` can be analysed (module doc): hand, q, links, pcwf | sfc."""
    if grasp.planar:
        raise InvalidParameter(
            "planar",
            True,
            "a spatial grasp document with hand and q",
            "compliance analysis needs the hand's kinematics",
        )
    if grasp.hand is None or grasp.q is None:
        raise InvalidParameter(
            "hand",
            "<missing>",
            "a grasp document with hand and q",
            "a bare-contact document has no hand to be compliant; "
            "analyse a document that 'fivehand synthesize' wrote, or add hand and q",
        )
    for i, c in enumerate(grasp.contacts):
        if c.link is None:
            raise InvalidParameter(f"contacts[{i}].link", "<missing>", "the hand link touching the object")
    if grasp.contact_model == "fpc":
        raise InvalidParameter(
            "contact_model", "fpc", "pcwf | sfc", "a frictionless contact has no tangential stiffness"
        )


def _document_hand(grasp: Grasp, hand: Hand | None) -> Hand:
    """``hand``, else the document's (``grasp.load_hand()``; a checked document has one)."""
    return cast("Hand", grasp.load_hand()) if hand is None else hand


def analysed_contacts(grasp: Grasp, loaded_only: bool = False) -> list[int]:
    """Indices of the document's contacts that are analysed: all, or the loaded ones.

    A contact without a stored force counts as loaded (nothing says it is not).
    """
    if not loaded_only:
        return list(range(len(grasp.contacts)))
    keep = [i for i, c in enumerate(grasp.contacts) if c.loaded is not False]
    if not keep:
        raise InvalidParameter("loaded_only", True, "a document with at least one loaded contact")
    return keep


def grasp_compliance(
    grasp: Grasp,
    *,
    hand: Hand | None = None,
    contact_model: str | None = None,
    ks: ContactStiffness | PadModel | None = None,
    kq: Any = None,
    loaded_only: bool = False,
) -> ComplianceAnalysis:
    """The :class:`ComplianceAnalysis` of a grasp document (conventions in the module doc).

    Args:
        grasp: A :class:`fivehand.Grasp` with ``hand``, ``q`` and contact links.
        hand: The :class:`fivehand.Hand` of ``grasp.hand`` if already built
            (default ``grasp.load_hand()``).
        contact_model: ``"pcwf"`` | ``"sfc"`` instead of the document's.
        ks: Contact springs: a :class:`PadModel` (default ``PadModel()``) or a
            :class:`ContactStiffness` of **every** contact of the document
            (the analysed ones are taken from it).
        kq: Joint stiffness (:func:`~fivehand.compliance.joint_stiffness`).
        loaded_only: Analyse only the contacts that carry load.

    Raises:
        InvalidParameter: a bare-contact or planar document, an ``fpc`` model, bad springs.
    """
    check_document(grasp)
    model = grasp.contact_model if contact_model is None else contact_model
    if model == "fpc":
        raise InvalidParameter(
            "contact_model", "fpc", "pcwf | sfc", "a frictionless contact has no tangential stiffness"
        )
    hand = _document_hand(grasp, hand)
    keep = analysed_contacts(grasp, loaded_only)
    contacts = [grasp.contacts[i] for i in keep]
    if isinstance(ks, ContactStiffness):
        if len(ks) != len(grasp.contacts):
            raise InvalidParameter(
                "ks", f"springs for {len(ks)} contacts", f"springs for the document's {len(grasp.contacts)} contacts"
            )
        ks = ContactStiffness(ks.normal[keep], ks.tangential[keep], ks.torsional[keep])
    problem = build_compliance_problem(
        hand, grasp.q, contacts, contact_model=model, ks=ks, kq=kq, center=grasp.analysis_center()
    )
    rho = grasp.analysis_torque_length()
    return ComplianceAnalysis(problem, problem.length if rho is None else rho)


def default_springs(grasp: Grasp, pad: PadModel | None = None, hand: Hand | None = None) -> ContactStiffness:
    """The pad model's springs of every contact of ``grasp`` (by link), to edit and pass as ``ks``."""
    check_document(grasp)
    hand = _document_hand(grasp, hand)
    links = [cast(str, c.link) for c in grasp.contacts]  # check_document: every contact has its link
    return contact_stiffness(hand, links, pad)


def compliance_columns(
    hand: Hand,
    q: npt.ArrayLike,
    contacts: Sequence[Any],
    center: npt.ArrayLike,
    torque_length: float | None = None,
    contact_model: str = "pcwf",
) -> dict[str, float]:
    """``{"stiffness_min": [N/m], "sigma_min_G": ...}`` of a grasp given as pieces, default springs.

    Args:
        hand: A :class:`fivehand.Hand`.
        q: The configuration (25,) [rad], Pinocchio's order.
        contacts: Every contact (link, position, normal; wrist frame), loaded or not.
        center: The object's centre of mass at its pose [m] (K's and σ(G)'s reference).
        torque_length: ρ [m] of σ(G) (the object's max radius); ``None``: the largest
            contact distance from ``center``.
        contact_model: ``"pcwf"`` | ``"sfc"``.

    The one definition behind :func:`compliance_metrics` (a document) and the
    synthesiser (which has these pieces before it writes the document).
    """
    problem = build_compliance_problem(hand, q, contacts, contact_model=contact_model, center=center)
    cols = ComplianceAnalysis(problem, problem.length if torque_length is None else torque_length).columns()
    return {k: float(v) for k, v in cols.items()}


def compliance_metrics(grasp: Grasp, hand: Hand | None = None) -> dict[str, float]:
    """``{"stiffness_min": [N/m], "sigma_min_G": ...}`` of a document with the default springs.

    What synthesis records per grasp and ``fivehand analyze`` recomputes
    (:func:`compliance_columns` with the document's centre, torque length and
    contact model); ``{}`` when the document cannot be analysed for compliance
    (no hand or q, a contact without link, planar, or ``fpc`` contacts).
    """
    try:
        check_document(grasp)
    except InvalidParameter:
        return {}
    return compliance_columns(
        _document_hand(grasp, hand),
        cast(np.ndarray, grasp.q),  # check_document: q is given
        grasp.contacts,
        grasp.analysis_center(),
        grasp.analysis_torque_length(),
        grasp.contact_model,
    )


def _directions(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ascending eigenvalues and unit eigenvectors (columns) of the symmetric 3 x 3 ``M``.

    Each vector's largest component is made positive (a sign convention for printing).
    """
    w, V = np.linalg.eigh(0.5 * (M + M.T))
    signs = np.sign(V[np.argmax(np.abs(V), axis=0), np.arange(3)])
    return w, V * np.where(signs == 0, 1.0, signs)


def compliance_report(
    analysis: ComplianceAnalysis, grasp: Grasp, *, hand: Hand | None = None, wrench: Any = None
) -> dict[str, Any]:
    """The JSON-able report of ``fivehand stiffness`` on ``grasp`` 's ``analysis``.

    Top-level keys: everything of :meth:`ComplianceAnalysis.summary`, plus
    ``contacts`` (``index`` in the document, ``link``, ``loaded``, ``k_n`` and
    ``k_t`` [N/m], ``k_theta`` [N m/rad]), ``joint_stiffness`` by joint
    [N m/rad] (``None``: rigid), ``principal_translational`` and
    ``principal_rotational`` (each ``stiffness`` [N/m | N m/rad], ascending,
    with its unit ``direction``, wrist frame), ``stiffness_matrix`` K (6 x 6)
    about ``center``, ``free_motions`` (twists [m; rad] K does not resist),
    ``controllable_internal_force_directions`` (per column of E, each contact's
    force part; unit norm over the stacked vector), and ``response``: ``None``,
    or with ``wrench`` (6,) [N; N m] about the centre, ``translation`` [m] and
    ``rotation`` [rad] of the object, the per-contact ``contact_forces``
    changes [N] (``torsion_moments`` [N m] for soft fingers) and
    ``joint_torques`` changes by joint [N m].

    ``analysis`` is :func:`grasp_compliance` of ``grasp`` (all its contacts, or with
    ``loaded_only`` its loaded ones: told apart by their number).

    Raises:
        fivehand.compliance.SingularGrasp: ``wrench`` has a component the grasp does not resist.
    """
    p, st = analysis.problem, analysis.stiffness
    hand = _document_hand(grasp, hand)
    keep = analysed_contacts(grasp, p.n_contacts < len(grasp.contacts))
    if len(keep) != p.n_contacts:
        raise InvalidParameter(
            "analysis",
            f"an analysis of {p.n_contacts} contacts",
            f"grasp_compliance of this grasp ({len(grasp.contacts)} contacts, "
            f"{len(analysed_contacts(grasp, True))} loaded)",
        )

    def by_joint(values: np.ndarray) -> dict[str, float | None]:
        return {j: (float(values[hand.q_index[j]]) if np.isfinite(values[hand.q_index[j]]) else None) for j in JOINTS}

    links = cast("tuple[str, ...]", p.links)  # the analysis of a document has its contacts' links
    out: dict[str, Any] = dict(analysis.summary())
    out["contacts"] = [
        {
            "index": k,
            "link": links[i],
            "loaded": grasp.contacts[k].loaded,
            "k_n": float(p.stiffness.normal[i]),
            "k_t": float(p.stiffness.tangential[i]),
            "k_theta": float(p.stiffness.torsional[i]),
        }
        for i, k in enumerate(keep)
    ]
    out["joint_stiffness"] = by_joint(p.kq)
    kt, Vt = _directions(np.asarray(st.matrix[:3, :3]))
    kr, Vr = _directions(np.asarray(st.matrix[3:, 3:]))
    out["principal_translational"] = [
        {"stiffness": float(k), "direction": v.tolist()} for k, v in zip(kt, Vt.T, strict=False)
    ]
    out["principal_rotational"] = [
        {"stiffness": float(k), "direction": v.tolist()} for k, v in zip(kr, Vr.T, strict=False)
    ]
    out["stiffness_matrix"] = np.asarray(st.matrix).tolist()
    out["free_motions"] = np.asarray(st.free_motions).T.tolist()
    E = analysis.subspaces.controllable_internal_forces
    out["controllable_internal_force_directions"] = [E[p.translation_index, k].tolist() for k in range(E.shape[1])]
    out["response"] = None
    if wrench is not None:
        r = analysis.respond(wrench=wrench)
        soft = p.torsion_index >= 0
        out["response"] = {
            "wrench": r.wrench.tolist(),
            "translation": r.object_motion[:3].tolist(),
            "rotation": r.object_motion[3:].tolist(),
            "contact_forces": [r.contact_force(i).tolist() for i in range(p.n_contacts)],
            "torsion_moments": [float(r.contact_forces[k]) if k >= 0 else 0.0 for k in p.torsion_index]
            if soft.any()
            else None,
            "joint_torques": by_joint(r.joint_torques),
        }
    return out


__all__ = [
    "METRICS",
    "analysed_contacts",
    "check_document",
    "compliance_columns",
    "compliance_metrics",
    "compliance_report",
    "default_springs",
    "grasp_compliance",
]
