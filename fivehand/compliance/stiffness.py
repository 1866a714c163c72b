"""The stiffness model: contact springs Ks, joint springs Kq.

**Contact stiffness** (per contact, in its own frame: normal n, tangent plane):

    Ks_i = k_n n nᵀ + k_t (I − n nᵀ)          [N/m], a 3 x 3 block
    (soft finger) + k_θ about n               [N m/rad], a fourth coordinate

The default comes from a **linearised Hertz pad**: the link's pad is an
elastic sphere of radius R (Young's modulus E, Poisson's ratio ν) pressed on a
rigid object with the preload P. Its contact radius and tangent stiffnesses are
(Johnson, *Contact Mechanics*, 1985, §4.2 and §7.2; Mindlin 1949 for the
tangential spring without slip; Lubkin 1951 for the torsional one)::

    E* = E / (1 − ν²),   G = E / (2 (1 + ν))
    a   = (3 P R / (4 E*))^(1/3)                [m]
    k_n = 2 E* a                                [N/m]   (= dP/dδ of Hertz's P ∝ δ^{3/2})
    k_t = 8 G a / (2 − ν)                       [N/m]
    k_θ = 16 G a³ / 3                           [N m/rad]

The model is linear about the preload P: it is the stiffness of small changes
of the contact force around P. R is the radius of the link's round collision
geometry (the fingertip sphere, the phalanx capsule); a link without one (the
palm box) uses ``PadModel.flat_radius``, standing for the object's curvature.
Defaults (E = 1 MPa, ν = 0.5, P = 1 N) describe a firm silicone pad; for the
index fingertip of the default hand (R = 7.2 mm) they give a = 1.6 mm,
k_n ≈ 4.3 kN/m, k_t ≈ 2.8 kN/m, k_θ ≈ 7.2 mN m/rad.

**Joint stiffness** Kq (25,) [N m/rad], Pinocchio's q order: by default the
position-servo gains ``kp`` of :func:`fivehand.hand.actuators.joint_gains`, the very
gains the MJCF export gives the simulated hand. ``inf`` makes a joint rigid.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .._util.errors import InvalidParameter, UnknownName
from .._util.validation import number_in_range
from ..hand.names import JOINTS
from ..hand.tables import default_joint_stiffness, hand_table, link_pad_radii, parent_joint

if TYPE_CHECKING:
    from ..hand import Hand

#: Allowed ranges of the pad model's parameters.
MODULUS_RANGE = (1e3, 1e12)  # Pa: from soft gels to steel
POISSON_RANGE = (0.0, 0.5)
PRELOAD_RANGE = (1e-6, 1e5)  # N
RADIUS_RANGE = (1e-5, 10.0)  # m


@dataclass(frozen=True)
class PadModel:
    """Linearised Hertz pad (formulas in the module docstring).

    Attributes:
        modulus: Young's modulus E of the pad [Pa], in ``MODULUS_RANGE``.
        poisson: Poisson's ratio ν, in [0, 0.5].
        preload: Normal force P the stiffness is linearised at [N].
        flat_radius: Curvature radius [m] used for links without a round pad (the palm).
    """

    modulus: float = 1.0e6
    poisson: float = 0.5
    preload: float = 1.0
    flat_radius: float = 0.02

    def __post_init__(self) -> None:
        object.__setattr__(self, "modulus", number_in_range("modulus", self.modulus, *MODULUS_RANGE, "Pa"))
        object.__setattr__(self, "poisson", number_in_range("poisson", self.poisson, *POISSON_RANGE))
        object.__setattr__(self, "preload", number_in_range("preload", self.preload, *PRELOAD_RANGE, "N"))
        object.__setattr__(self, "flat_radius", number_in_range("flat_radius", self.flat_radius, *RADIUS_RANGE, "m"))

    def contact_radius(self, radius: float) -> float:
        """Hertz contact radius a [m] of a pad of ``radius`` R [m] under the preload."""
        R = number_in_range("pad radius", radius, *RADIUS_RANGE, "m")
        e_star = self.modulus / (1.0 - self.poisson**2)
        return (3.0 * self.preload * R / (4.0 * e_star)) ** (1.0 / 3.0)

    def stiffness(self, radius: float) -> tuple[float, float, float]:
        """``(k_n [N/m], k_t [N/m], k_θ [N m/rad])`` of a pad of ``radius`` R [m]."""
        a = self.contact_radius(radius)
        E, nu = self.modulus, self.poisson
        e_star = E / (1.0 - nu**2)
        G = E / (2.0 * (1.0 + nu))
        return 2.0 * e_star * a, 8.0 * G * a / (2.0 - nu), 16.0 * G * a**3 / 3.0


#: The default pad: E = 1 MPa, ν = 0.5, P = 1 N, flat radius 20 mm.
DEFAULT_PAD = PadModel()


def _positive_array(name: str, value: Any, n: int, unit: str) -> np.ndarray:
    allowed = f"a finite number > 0 [{unit}] or {n} of them"
    try:
        a = np.array(value, dtype=float)
        if a.shape != (n,):
            a = np.full(n, a) if a.ndim == 0 else np.array(np.broadcast_to(a, (n,)))
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, allowed) from None
    if not (np.isfinite(a).all() and (a > 0).all()):
        raise InvalidParameter(name, value, allowed)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class ContactStiffness:
    """Contact springs of m contacts (see the module docstring).

    Attributes:
        normal: shape (m,), k_n [N/m].
        tangential: shape (m,), k_t [N/m].
        torsional: shape (m,), k_θ [N m/rad] (used by soft-finger contacts only).
    """

    normal: np.ndarray
    tangential: np.ndarray
    torsional: np.ndarray

    def __post_init__(self) -> None:
        n = int(np.size(self.normal))
        if n == 0:
            raise InvalidParameter("normal", self.normal, "at least one stiffness [N/m]")
        object.__setattr__(self, "normal", _positive_array("normal", self.normal, n, "N/m"))
        object.__setattr__(self, "tangential", _positive_array("tangential", self.tangential, n, "N/m"))
        object.__setattr__(self, "torsional", _positive_array("torsional", self.torsional, n, "N m/rad"))

    @classmethod
    def uniform(
        cls, n_contacts: int, normal: float, tangential: float | None = None, torsional: float = 1.0
    ) -> ContactStiffness:
        """The same springs at ``n_contacts`` contacts; ``tangential`` defaults to ``normal``."""
        if isinstance(n_contacts, bool) or not isinstance(n_contacts, (int, np.integer)) or n_contacts < 1:
            raise InvalidParameter("n_contacts", n_contacts, "an integer >= 1")
        t = normal if tangential is None else tangential
        return cls(
            np.broadcast_to(normal, (n_contacts,)),
            np.broadcast_to(t, (n_contacts,)),
            np.broadcast_to(torsional, (n_contacts,)),
        )

    def __len__(self) -> int:
        return int(self.normal.size)

    def block(self, i: int, n: np.ndarray) -> np.ndarray:
        """Ks_i = k_n n nᵀ + k_t (I − n nᵀ), shape (3, 3) [N/m], for unit normal ``n`` (3,)."""
        nn = np.outer(n, n)
        return self.normal[i] * nn + self.tangential[i] * (np.eye(3) - nn)


def pad_radius(hand: Hand, link: str, pad: PadModel | None = None) -> float:
    """The pad radius R [m] of ``link``: its round collision radius, else ``pad.flat_radius``."""
    parent_joint(hand, link)  # UnknownName listing the links
    r = link_pad_radii(hand)[link]
    return (pad or DEFAULT_PAD).flat_radius if r is None else r


def contact_stiffness(hand: Hand, links: Sequence[str], pad: PadModel | None = None) -> ContactStiffness:
    """Default contact springs of contacts on ``links`` from the pad model ``pad``."""
    pad = DEFAULT_PAD if pad is None else pad
    cache = hand_table(hand, "contact_stiffness")
    key = (pad, tuple(links))
    ks = cache.get(key)
    if ks is None:  # immutable: kept per hand, pad and links
        values = np.array([_pad_springs(pad, pad_radius(hand, link, pad)) for link in links])
        ks = ContactStiffness(values[:, 0], values[:, 1], values[:, 2])
        if len(cache) < 4096:
            cache[key] = ks
    return ks


@functools.lru_cache(maxsize=1024)
def _pad_springs(pad: PadModel, radius: float) -> tuple[float, float, float]:
    return pad.stiffness(radius)


def joint_stiffness(hand: Hand, kq: Any = None) -> np.ndarray:
    """Joint stiffness Kq (25,) [N m/rad], Pinocchio's q order.

    Args:
        hand: A :class:`fivehand.Hand`.
        kq: ``None``: :func:`default_joint_stiffness`; a number for every joint;
            an array (25,) in q order; or ``{joint name: value}`` overriding the
            default for the named joints. Values > 0; ``inf`` makes a joint rigid.
    """
    default = default_joint_stiffness(hand)
    if kq is None:
        return default
    if isinstance(kq, Mapping):
        out = default.copy()
        for name, value in kq.items():
            if name not in hand.q_index:
                raise UnknownName("joint", name, JOINTS)
            out[hand.q_index[name]] = _stiffness_value(f"kq[{name!r}]", value)
        out.setflags(write=False)
        return out
    return stiffness_vector("kq", kq, hand.nq)


def _stiffness_value(name: str, value: Any) -> float:
    if isinstance(value, (int, float, np.integer, np.floating)) and value == math.inf:
        return math.inf
    return number_in_range(name, value, 0.0, math.inf, "N m/rad", lo_open=True)


def stiffness_vector(name: str, value: Any, n: int, unit: str = "N m/rad") -> np.ndarray:
    """``value`` (a number or n numbers, > 0, ``inf`` allowed) as a read-only array (n,)."""
    allowed = f"a number > 0 [{unit}] (inf: rigid) or {n} of them"
    try:
        a = np.array(np.broadcast_to(np.asarray(value, dtype=float), (n,)))
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, allowed) from None
    if np.isnan(a).any() or not (a > 0).all():
        raise InvalidParameter(name, value, allowed)
    a.setflags(write=False)
    return a
