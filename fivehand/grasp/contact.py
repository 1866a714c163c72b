"""Contact points between a finger and a grasped object.

Conventions (``docs/conventions.md``):

* ``position`` p is the contact point in the object frame [m];
* ``normal`` n is the unit normal pointing INTO the object, i.e. the direction in
  which the finger pushes (it is normalised on construction);
* ``mu`` is the Coulomb friction coefficient (dimensionless, >= 0);
* ``model`` is one of

  - ``"fpc"``  frictionless point contact, force λ n with λ >= 0;
  - ``"pcwf"`` point contact with friction (hard finger), ‖f_t‖ <= μ f_n;
  - ``"sfc"``  soft finger: pcwf plus a torsional moment m_n about n with
    ``|m_n| <= γ f_n``, ``gamma`` γ in metres (spatial grasps only).

A contact is *planar* when p and n have 2 components (the paper's section 4–5,
wrenches (f_x, f_y, m_z)) and *spatial* when they have 3.

Limits (refused with :class:`~fivehand.InvalidParameter` naming the field and
the range, before any work): coordinates within ±``MAX_COORDINATE`` = 10 m, μ within
[0, ``MAX_MU`` = 10], γ within [0, 10] m, at most ``MAX_CONTACTS`` = 200 contacts per
grasp. Inside these limits every verdict of :mod:`fivehand.grasp` is independent of
the units and the placement of the grasp (see :mod:`.wrench`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from .._util.errors import InvalidParameter

# The bounds (one place, fivehand._util.input_limits): |coordinate| [m] of a contact position or a torque
# reference (a hand grasps centimetre objects; 10 m leaves room for a world frame); friction μ
# (rubber on rubber is about 1-2); the soft finger's torsional length γ [m]; contacts per grasp
# (every metric stays within seconds up to this size, see bench/README.md).
from .._util.input_limits import MAX_CONTACTS, MAX_COORDINATE, MAX_GAMMA, MAX_MU
from .._util.validation import choice, number_in_range, real_number

#: The contact models, in the order the docs list them.
CONTACT_MODELS: tuple[str, ...] = ("fpc", "pcwf", "sfc")


def as_vector(name: str, value: Any, sizes: Sequence[int] = (2, 3)) -> np.ndarray:
    """``value`` as a finite float vector whose length is one of ``sizes``, else raise."""
    if type(value) is np.ndarray and value.ndim == 1 and value.dtype.kind in "fiu" and value.shape[0] in sizes:
        v = value.astype(float)  # a copy
        if np.logical_and.reduce(np.isfinite(v)):
            return v
    allowed = " or ".join(str(s) for s in sizes) + " finite numbers"
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise InvalidParameter(name, value, f"a list of {allowed}")
    if len(value) not in sizes:
        raise InvalidParameter(name, value, f"a list of {allowed}", f"got {len(value)}")
    return np.array([real_number(f"{name}[{i}]", v) for i, v in enumerate(value)], dtype=float)


def unit_vector(name: str, value: Any, sizes: Sequence[int] = (2, 3)) -> np.ndarray:
    """``value`` normalised to unit length; the zero vector is refused.

    Any finite non-zero vector is a direction: it is divided by its largest ``|component|``
    before its norm is taken, so neither 1e200 nor 1e-300 components overflow or
    underflow (and no numpy warning is raised).
    """
    v = as_vector(name, value, sizes)
    scale = float(np.max(np.abs(v)))
    if not scale > 0.0:
        raise InvalidParameter(name, v.tolist(), "a non-zero direction", "the normal has zero length")
    v = v / scale
    return v / float(np.sqrt(v @ v))


def coordinates(name: str, value: Any, sizes: Sequence[int] = (2, 3)) -> np.ndarray:
    """``value`` as a point [m] whose coordinates lie within ±``MAX_COORDINATE``."""
    v = as_vector(name, value, sizes)
    if np.max(np.abs(v)) > MAX_COORDINATE:
        raise InvalidParameter(name, v.tolist(), f"coordinates within ±{MAX_COORDINATE:g} m")
    return v


@dataclass(frozen=True)
class Contact:
    """One contact: point, inward unit normal, friction and contact model.

    Attributes:
        position: shape (2,) or (3,), contact point in the object frame [m].
        normal: same shape, unit normal pointing into the object.
        mu: Coulomb friction coefficient, >= 0 (ignored for ``fpc``).
        model: ``"fpc"`` | ``"pcwf"`` | ``"sfc"``.
        gamma: torsional friction length γ [m] of a soft finger (``sfc`` only), >= 0.
    """

    position: np.ndarray
    normal: np.ndarray
    mu: float = 0.5
    model: str = "pcwf"
    gamma: float = 0.0

    def __post_init__(self) -> None:
        p = coordinates("position", self.position)
        n = unit_vector("normal", self.normal)
        if p.shape != n.shape:
            raise InvalidParameter("normal", n.tolist(), f"{p.size} components, like position")
        model = choice("model", self.model, CONTACT_MODELS)
        mu = number_in_range("mu", self.mu, 0.0, MAX_MU)
        gamma = number_in_range("gamma", self.gamma, 0.0, MAX_GAMMA, "m")
        if model == "sfc" and p.size == 2:
            raise InvalidParameter(
                "model",
                model,
                "fpc | pcwf for a planar contact",
                "a soft finger's torsion is about the normal, out of the plane",
            )
        p.setflags(write=False)
        n.setflags(write=False)
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "gamma", gamma)

    @property
    def dim(self) -> int:
        """2 for a planar contact, 3 for a spatial one."""
        return int(self.position.size)

    @property
    def planar(self) -> bool:
        """True when the contact lives in the plane."""
        return self.dim == 2

    @property
    def n_vars(self) -> int:
        """Number of force coordinates of this contact in a force vector.

        ``dim`` force components in the object frame, plus one torsional
        moment m_n [N·m] for a soft finger.
        """
        return self.dim + (1 if self.model == "sfc" else 0)

    def moved(self, rotation: np.ndarray, translation: np.ndarray) -> Contact:
        """The same contact after the rigid motion x -> R x + t of the whole grasp."""
        rotation = np.asarray(rotation, dtype=float)
        return Contact(
            rotation @ self.position + np.asarray(translation, dtype=float),
            rotation @ self.normal,
            self.mu,
            self.model,
            self.gamma,
        )


def make_contacts(
    positions: Any,
    normals: Any,
    mu: float | Sequence[float] = 0.5,
    model: str = "pcwf",
    gamma: float = 0.0,
) -> list[Contact]:
    """Contacts from arrays of positions and normals, shape (m, 2|3) each.

    ``mu`` is one coefficient for all contacts or one per contact. An invalid entry
    is named by its place, e.g. ``normals[2]`` or ``mu[0]``.
    """
    positions = list(positions)
    normals = list(normals)
    if len(positions) > MAX_CONTACTS:
        raise InvalidParameter("positions", f"{len(positions)} contacts", f"at most {MAX_CONTACTS}")
    if len(positions) != len(normals):
        raise InvalidParameter("normals", f"{len(normals)} normals", f"{len(positions)} (one per position)")
    # np.ndim tells a scalar from a sequence, which the checker cannot follow
    mus = [cast(float, mu)] * len(positions) if np.ndim(mu) == 0 else list(cast(Sequence[float], mu))
    if len(mus) != len(positions):
        raise InvalidParameter("mu", mu, f"a scalar or {len(positions)} values")
    out = []
    for i, (p, n, m) in enumerate(zip(positions, normals, mus, strict=False)):
        p = coordinates(f"positions[{i}]", p)
        n = unit_vector(f"normals[{i}]", n)
        m = number_in_range("mu" if np.ndim(mu) == 0 else f"mu[{i}]", m, 0.0, MAX_MU)
        out.append(Contact(p, n, m, model, gamma))
    return out


def check_contacts(contacts: Sequence[Contact]) -> tuple[Contact, ...]:
    """``contacts`` as a non-empty tuple of at most ``MAX_CONTACTS`` Contacts of one dimension, else raise."""
    contacts = tuple(contacts)
    if not contacts:
        raise InvalidParameter("contacts", [], "at least one Contact")
    if len(contacts) > MAX_CONTACTS:
        raise InvalidParameter("contacts", f"{len(contacts)} contacts", f"at most {MAX_CONTACTS}")
    for i, c in enumerate(contacts):
        if not isinstance(c, Contact):
            raise InvalidParameter(f"contacts[{i}]", c, "a fivehand.grasp.Contact")
    dims = {c.dim for c in contacts}
    if len(dims) > 1:
        raise InvalidParameter("contacts", f"dimensions {sorted(dims)}", "all planar (2-D) or all spatial (3-D)")
    return contacts


@dataclass(frozen=True)
class ContactArrays:
    """The contacts of one grasp as arrays, the form every construction works on.

    Attributes:
        positions: shape (m, d) [m]; normals: shape (m, d), unit, inward.
        mu: shape (m,), the friction that acts: 0 for ``fpc`` contacts.
        gamma: shape (m,) [m], the torsion that acts: 0 unless ``sfc``.
        frictionless: shape (m,), True for ``fpc`` contacts (their tangential force is 0).
        soft: shape (m,), True for ``sfc`` contacts (one more force coordinate, m_n).
        plain: every contact is a hard finger with μ > 0 (k primitives each, no masks).
    """

    positions: np.ndarray
    normals: np.ndarray
    mu: np.ndarray
    gamma: np.ndarray
    frictionless: np.ndarray
    soft: np.ndarray
    plain: bool = False

    @property
    def dim(self) -> int:
        """2 for a planar grasp, 3 for a spatial one."""
        return int(self.positions.shape[1])

    def __len__(self) -> int:
        return int(self.positions.shape[0])


def contact_arrays(contacts: Sequence[Contact]) -> ContactArrays:
    """Validate ``contacts`` (:func:`check_contacts`) and gather them into arrays."""
    return gather_contacts(check_contacts(contacts))


def gather_contacts(cs: tuple[Contact, ...]) -> ContactArrays:
    """:class:`ContactArrays` of contacts already checked by :func:`check_contacts`."""
    m = len(cs)
    models = [c.model for c in cs]
    mus = [c.mu for c in cs]
    plain = all(md == "pcwf" for md in models)
    if plain:  # the common case: no per-model masks to build
        fpc = sfc = np.zeros(m, dtype=bool)
        gamma = np.zeros(m)
        plain = all(mu > 0.0 for mu in mus)
    else:
        fpc = np.array([md == "fpc" for md in models])
        sfc = np.array([md == "sfc" for md in models])
        mus = [0.0 if md == "fpc" else mu for md, mu in zip(models, mus, strict=False)]
        gamma = np.array([c.gamma if md == "sfc" else 0.0 for c, md in zip(cs, models, strict=False)])
    return ContactArrays(
        positions=np.array([c.position for c in cs]),
        normals=np.array([c.normal for c in cs]),
        mu=np.array(mus),
        gamma=gamma,
        frictionless=fpc,
        soft=sfc,
        plain=plain,
    )
