"""Contacts between the hand's links and a grasped object, as compliance analysis reads them.

A :class:`HandContact` is a hand link, a point and a normal, all in the **wrist
frame** at the grasp's configuration q:

* ``link``: the hand link that touches (e.g. ``"index_tip"``, ``"thumb_distal"``,
  ``"wrist"`` for the palm); the contact point is rigidly attached to it;
* ``position`` p (3,) [m]: the contact point;
* ``normal`` n (3,): the unit normal pointing INTO the object (the direction
  the finger pushes), normalised on construction;
* ``model``: ``"pcwf"`` (hard finger: a 3-D force, three springs) or ``"sfc"``
  (soft finger: also a moment about n, a fourth, torsional spring). The names
  are those of :mod:`fivehand.grasp`; a frictionless ``"fpc"`` contact has no
  tangential stiffness and is refused.

The same fields are what synthesis writes for each contact of a grasp
(``fivehand.document.grasp.GraspContact``), so its contacts are read as they are.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import choice

#: Contact models of compliance analysis: hard finger and soft finger.
HAND_CONTACT_MODELS: tuple[str, ...] = ("pcwf", "sfc")


@dataclass(frozen=True, eq=False)
class HandContact:
    """One contact of a hand link on the object (fields in the module docstring).

    Attributes:
        link: Hand link name.
        position: shape (3,), contact point, wrist frame [m].
        normal: shape (3,), unit normal into the object, wrist frame.
        model: ``"pcwf"`` | ``"sfc"``.
    """

    link: str
    position: np.ndarray
    normal: np.ndarray
    model: str = "pcwf"

    def __post_init__(self) -> None:
        if not isinstance(self.link, str) or not self.link:
            raise InvalidParameter("link", self.link, "a hand link name (str)")
        p = vector3("position", self.position, "m")
        n = vector3("normal", self.normal)
        norm = math.sqrt(float(n @ n))
        if not norm > 1e-12:
            raise InvalidParameter("normal", n.tolist(), "a non-zero direction")
        n = n / norm
        if self.model == "fpc":
            raise InvalidParameter(
                "model",
                self.model,
                " | ".join(HAND_CONTACT_MODELS),
                "a frictionless contact has no tangential stiffness; use pcwf",
            )
        model = self.model if self.model in HAND_CONTACT_MODELS else choice("model", self.model, HAND_CONTACT_MODELS)
        p.setflags(write=False)
        n.setflags(write=False)
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "model", model)

    @property
    def n_coords(self) -> int:
        """Coordinates of this contact in a stacked force vector: 3 (pcwf) or 4 (sfc)."""
        return 4 if self.model == "sfc" else 3


def vector3(name: str, value: Any, unit: str = "") -> np.ndarray:
    """``value`` as a finite float array of shape (3,), else InvalidParameter."""
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (3,) or not np.isfinite(v).all():
        raise InvalidParameter(name, value, "3 finite numbers" + (f" [{unit}]" if unit else ""))
    return v


def _fields(i: int, c: Any, model: str | None) -> tuple[Any, Any, Any, Any]:
    """``(link, position, normal, model)`` of one contact, unvalidated."""
    if isinstance(c, tuple) and len(c) == 3:
        return c[0], c[1], c[2], model or "pcwf"
    if isinstance(c, HandContact):
        return c.link, c.position, c.normal, model or c.model
    if isinstance(c, Mapping):
        try:
            return c["link"], c["position"], c["normal"], model or c.get("model", "pcwf")
        except KeyError as exc:
            raise InvalidParameter(
                f"contacts[{i}]", dict(c), "a mapping with link, position, normal", f"missing {exc.args[0]!r}"
            ) from None
    if all(hasattr(c, a) for a in ("link", "position", "normal")):
        return c.link, c.position, c.normal, model or getattr(c, "model", None) or "pcwf"
    if isinstance(c, list) and len(c) == 3:
        return c[0], c[1], c[2], model or "pcwf"
    raise InvalidParameter(
        f"contacts[{i}]",
        c,
        "a HandContact, an object or mapping with link, position and normal, or a (link, position, normal) tuple",
    )


def _one(i: int, c: Any, model: str | None) -> HandContact:
    if isinstance(c, HandContact):
        return c if model is None or model == c.model else HandContact(c.link, c.position, c.normal, model)
    if isinstance(c, tuple) and len(c) == 3:
        link, position, normal = c
        model = model or "pcwf"
    elif isinstance(c, Mapping):
        try:
            link, position, normal = c["link"], c["position"], c["normal"]
        except KeyError as exc:
            raise InvalidParameter(
                f"contacts[{i}]", dict(c), "a mapping with link, position, normal", f"missing {exc.args[0]!r}"
            ) from None
        model = model or c.get("model", "pcwf")
    elif all(hasattr(c, a) for a in ("link", "position", "normal")):
        link, position, normal = c.link, c.position, c.normal
        model = model or getattr(c, "model", None) or "pcwf"
    elif isinstance(c, list) and len(c) == 3:
        link, position, normal = c
        model = model or "pcwf"
    else:
        raise InvalidParameter(
            f"contacts[{i}]",
            c,
            "a HandContact, an object or mapping with link, position and normal, or a (link, position, normal) tuple",
        )
    if model == "fpc":
        raise InvalidParameter(
            f"contacts[{i}].model",
            model,
            " | ".join(HAND_CONTACT_MODELS),
            "a frictionless contact has no tangential stiffness; use pcwf",
        )
    try:
        return HandContact(link, position, normal, model)
    except InvalidParameter as exc:
        raise exc.renamed(f"contacts[{i}].{exc.name}") from None


def _models(contacts: Sequence[Any], contact_model: str | Sequence[str] | None) -> list:
    if isinstance(contacts, (str, bytes, Mapping)) or not hasattr(contacts, "__iter__"):
        raise InvalidParameter("contacts", contacts, "a sequence of contacts")
    if len(contacts) == 0:
        raise InvalidParameter("contacts", [], "at least one contact")
    if contact_model is None or isinstance(contact_model, str):
        return [contact_model] * len(contacts)
    models = list(contact_model)
    if len(models) != len(contacts):
        raise InvalidParameter(
            "contact_model", contact_model, f"one model for all or {len(contacts)} (one per contact)"
        )
    return models


def contact_arrays(
    contacts: Sequence[Any], contact_model: str | Sequence[str] | None = None
) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, tuple[str, ...]]:
    """``(links, positions (m, 3), unit normals (m, 3), models)`` of ``contacts``, validated.

    Accepts what :func:`as_hand_contacts` does, with the same errors; this is
    the analyses' fast path (no :class:`HandContact` objects are built).
    """
    contacts = contacts if isinstance(contacts, (list, tuple)) else list(contacts)
    if (
        (contact_model is None or type(contact_model) is str)
        and contacts
        and all(type(c) is tuple and len(c) == 3 and type(c[0]) is str and c[0] for c in contacts)
    ):
        fast = _tuple_arrays(contacts, contact_model or "pcwf")  # (link, point, normal) tuples
        if fast is not None:
            return fast
    models_in = _models(contacts, contact_model)
    fields = [_fields(i, c, m) for i, (c, m) in enumerate(zip(contacts, models_in, strict=False))]
    links = tuple(f[0] for f in fields)
    models = tuple(f[3] for f in fields)
    P: np.ndarray | None
    N: np.ndarray | None
    try:
        P = np.array([f[1] for f in fields], dtype=float)
        N = np.array([f[2] for f in fields], dtype=float)
    except (TypeError, ValueError):
        P = N = None
    m = len(fields)
    ok = (
        P is not None
        and N is not None
        and P.shape == (m, 3)
        and N.shape == (m, 3)
        and np.isfinite(P).all()
        and np.isfinite(N).all()
        and all(isinstance(x, str) and x for x in links)
        and all(x in HAND_CONTACT_MODELS for x in models)
    )
    if ok and N is not None:  # ok implies N is not None (for the type checker)
        norm = np.sqrt(np.einsum("ij,ij->i", N, N))
        ok = bool((norm > 1e-12).all())
    if not ok:  # name the first offending contact and field
        as_hand_contacts(contacts, contact_model)
        raise InvalidParameter("contacts", contacts, "contacts of link, point and normal")  # pragma: no cover
    assert P is not None and N is not None  # ok implies both arrays (for the type checker)
    return links, P, N / norm[:, None], models


def _tuple_arrays(
    contacts: Sequence[Any], model: str
) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, tuple[str, ...]] | None:
    """:func:`contact_arrays` of (link, point, normal) tuples with one model.

    None lets the general path validate (and name what is wrong).
    """
    if model not in HAND_CONTACT_MODELS:
        return None
    m = len(contacts)
    try:
        X = np.array([c[1] for c in contacts] + [c[2] for c in contacts], dtype=float)
    except (TypeError, ValueError):
        return None
    if X.shape != (2 * m, 3) or not np.isfinite(X).all():
        return None
    N = X[m:]
    norm = np.sqrt(np.add.reduce(N * N, axis=1))
    if not np.minimum.reduce(norm) > 1e-12:
        return None
    return tuple(c[0] for c in contacts), X[:m], N / norm[:, None], (model,) * m


def as_hand_contacts(
    contacts: Sequence[Any], contact_model: str | Sequence[str] | None = None
) -> tuple[HandContact, ...]:
    """``contacts`` as a non-empty tuple of :class:`HandContact`.

    Args:
        contacts: Each a :class:`HandContact`; any object with ``link``,
            ``position`` and ``normal`` attributes (e.g. a synthesised grasp's
            contacts); a mapping with those keys (and optionally ``model``);
            or a ``(link, position, normal)`` tuple.
        contact_model: ``"pcwf"`` | ``"sfc"`` for all contacts, one per contact,
            or ``None`` to keep each contact's own model (default ``"pcwf"``).
    """
    contacts = contacts if isinstance(contacts, (list, tuple)) else list(contacts)
    models = _models(contacts, contact_model)
    return tuple(_one(i, c, m) for i, (c, m) in enumerate(zip(contacts, models, strict=False)))
