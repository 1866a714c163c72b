"""A grasp type's template (:class:`GraspType`) and the package's table of them.

A template says, in terms of the hand's own digits and segments, what a grasp of the type
is (which parts touch the object and how, where the thumb is, how the fingers' contacts are
arranged) and which objects it applies to; :mod:`.definition` checks a grasp against it and
:mod:`fivehand.synthesis` generates candidates from it. The table is package data,
``templates.yaml``, read once; the definitions in words are in ``docs/grasp-types.md``.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from types import MappingProxyType
from typing import Any

import yaml

from .._util.errors import InvalidParameter, UnknownName
from ..hand.names import FINGERS

#: The parts a contact rule names: the five digits and the palm.
PARTS: tuple[str, ...] = (*FINGERS, "palm")
#: Contact rules: ``pad`` touches with its distal pad only, ``any`` touches with some segment,
#: ``side`` touches with the radial side of a segment (:mod:`.sides`), ``optional`` may touch,
#: ``none`` must not touch.
RULES: tuple[str, ...] = ("pad", "any", "side", "optional", "none")
#: Feix's power classes, opposition types and thumb positions.
POWER_CLASSES: tuple[str, ...] = ("power", "intermediate", "precision")
OPPOSITIONS: tuple[str, ...] = ("palm", "pad", "side")
THUMB_POSITIONS: tuple[str, ...] = ("abducted", "adducted")
#: How a template's candidates are made: fingertip pads placed by IK (``pads``), the
#: object on the palm with the fingers closed round it (``wrap``), or the object against the
#: radial side of a curled finger and the thumb's pad pressing it there (``side``).
GENERATORS: tuple[str, ...] = ("pads", "wrap", "side")
#: How the fingers' pad contacts lie against the thumb's: side by side pushing one way
#: (``row``) or spread round the object (``circle``); ``None``: not checked.
ARRANGEMENTS: tuple[str, ...] = ("row", "circle")
#: Object shape classes (:func:`fivehand.grasp_types.shape.shape_class`).
SHAPES: tuple[str, ...] = ("long", "disk", "compact")


@dataclass(frozen=True)
class GraspType:
    """One grasp type of the Feix taxonomy, as fivehand synthesises and checks it.

    Attributes:
        name: Its key, e.g. ``"tripod"``.
        feix: Its number in Feix et al. (2016), 1-33.
        title: Feix's name, e.g. ``"Tripod"``.
        definition: The type in one sentence (the digits and segments that touch, the thumb, the objects).
        power: ``power`` | ``intermediate`` | ``precision``.
        opposition: ``palm`` | ``pad`` | ``side``.
        thumb: ``abducted`` | ``adducted``: where the thumb must be.
        vf2: The fingers of virtual finger 2 (the digits that oppose VF1, the thumb or palm).
        vf3: The digits of virtual finger 3 (against a side of the object), often none.
        generator: ``pads`` | ``wrap`` (see :data:`GENERATORS`).
        contacts: ``{part: rule}`` for every part of :data:`PARTS` (unlisted parts: ``none``).
        min_fingers: How many of the fingers index-little must touch, at least.
        arrangement: ``row`` | ``circle`` | None (see :data:`ARRANGEMENTS`).
        closes_thumb: Whether the ``wrap`` generator closes the thumb on the object.
        shapes: Object shape classes it applies to (:data:`SHAPES`).
        width: ``(lo, hi)``: the object widths it applies to, as fractions of the hand length HL.
    """

    name: str
    feix: int
    title: str
    definition: str
    power: str
    opposition: str
    thumb: str
    vf2: tuple[str, ...]
    vf3: tuple[str, ...]
    generator: str
    contacts: Mapping[str, str]
    min_fingers: int
    arrangement: str | None
    closes_thumb: bool
    shapes: tuple[str, ...]
    width: tuple[float, float]

    @property
    def kind(self) -> str:
        """The synthesis kind its grasps verify as: ``precision`` (pads only) or ``power``."""
        return "precision" if all(r in ("pad", "none") for r in self.contacts.values()) else "power"

    @property
    def side_digit(self) -> str | None:
        """The digit whose radial side the object rests against (rule ``side``), if any."""
        return next((f for f in FINGERS if self.contacts[f] == "side"), None)

    @property
    def fingers(self) -> tuple[str, ...]:
        """The digits that must touch (rule ``pad`` or ``any``), thumb first."""
        return tuple(f for f in FINGERS if self.contacts[f] in ("pad", "any", "side"))

    def applies_to(self, shape: str, width: float, hl: float) -> bool:
        """Whether an object of shape class ``shape`` and grasp width ``width`` [m] suits it (hand length ``hl``)."""
        return shape in self.shapes and self.width[0] * hl <= width <= self.width[1] * hl

    def to_dict(self) -> dict[str, Any]:
        """The template as a JSON-able dict (``fivehand types --json``)."""
        return {
            "name": self.name,
            "feix": self.feix,
            "title": self.title,
            "definition": self.definition,
            "power": self.power,
            "opposition": self.opposition,
            "thumb": self.thumb,
            "vf2": list(self.vf2),
            "vf3": list(self.vf3),
            "contacts": dict(self.contacts),
            "min_fingers": self.min_fingers,
            "arrangement": self.arrangement,
            "objects": {"shapes": list(self.shapes), "width_hl": list(self.width)},
        }


def _one_of(where: str, value: Any, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise InvalidParameter(where, value, f"one of {', '.join(allowed)}")
    return str(value)


def _digits(where: str, value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or any(v not in FINGERS for v in value):
        raise InvalidParameter(where, value, f"a list of digits among {', '.join(FINGERS)}")
    return tuple(value)


def parse_template(name: str, d: Mapping[str, Any]) -> GraspType:
    """The :class:`GraspType` of one ``templates.yaml`` entry; InvalidParameter naming a wrong field."""
    known = {
        "feix", "title", "definition", "power", "opposition", "thumb", "vf2", "vf3", "generator", "contacts",
        "min_fingers", "arrangement", "closes_thumb", "objects",
    }  # fmt: skip
    extra = set(d) - known
    if extra:
        raise InvalidParameter(f"{name}: field", sorted(extra)[0], f"one of {', '.join(sorted(known))}")
    feix = d.get("feix")
    if not isinstance(feix, int) or not 1 <= feix <= 33:
        raise InvalidParameter(f"{name}.feix", feix, "an integer in [1, 33]")
    raw = d.get("contacts")
    if not isinstance(raw, Mapping):
        raise InvalidParameter(f"{name}.contacts", raw, "a mapping part -> rule")
    contacts = {p: "none" for p in PARTS}
    for part, rule in raw.items():
        _one_of(f"{name}.contacts", part, PARTS)
        contacts[part] = _one_of(f"{name}.contacts.{part}", rule, RULES)
    if contacts["palm"] == "pad":
        raise InvalidParameter(f"{name}.contacts.palm", "pad", "any, optional or none (the palm has no pad)")
    objects = d.get("objects")
    if not isinstance(objects, Mapping):
        raise InvalidParameter(f"{name}.objects", objects, "a mapping with shapes and width")
    shapes = tuple(_one_of(f"{name}.objects.shapes", s, SHAPES) for s in objects.get("shapes", ()))
    width = objects.get("width")
    if not (isinstance(width, list) and len(width) == 2 and 0 < width[0] < width[1] <= 1):
        raise InvalidParameter(f"{name}.objects.width", width, "[lo, hi] with 0 < lo < hi <= 1 (fractions of HL)")
    arrangement = d.get("arrangement")
    n_fingers = sum(contacts[f] in ("pad", "any", "side") for f in FINGERS[1:])
    t = GraspType(
        name=name,
        feix=feix,
        title=str(d.get("title", name)),
        definition=str(d.get("definition", "")),
        power=_one_of(f"{name}.power", d.get("power"), POWER_CLASSES),
        opposition=_one_of(f"{name}.opposition", d.get("opposition"), OPPOSITIONS),
        thumb=_one_of(f"{name}.thumb", d.get("thumb"), THUMB_POSITIONS),
        vf2=_digits(f"{name}.vf2", d.get("vf2", [])),
        vf3=_digits(f"{name}.vf3", d.get("vf3", [])),
        generator=_one_of(f"{name}.generator", d.get("generator"), GENERATORS),
        contacts=MappingProxyType(contacts),
        min_fingers=int(d.get("min_fingers", n_fingers)),
        arrangement=None if arrangement is None else _one_of(f"{name}.arrangement", arrangement, ARRANGEMENTS),
        closes_thumb=bool(d.get("closes_thumb", True)),
        shapes=shapes,
        width=(float(width[0]), float(width[1])),
    )
    if t.generator == "pads" and (t.contacts["thumb"] != "pad" or len(t.fingers) < 3):
        raise InvalidParameter(f"{name}.contacts", dict(raw), "the thumb's pad and at least two fingers' pads (pads)")
    if t.generator == "side" and (t.contacts["thumb"] != "pad" or t.side_digit is None):
        raise InvalidParameter(f"{name}.contacts", dict(raw), "the thumb's pad and one finger's side (side)")
    return t


@functools.cache
def grasp_types() -> Mapping[str, GraspType]:
    """Every template of the package, ``{name: GraspType}`` in Feix order (read once)."""
    text = resources.files("fivehand.grasp_types").joinpath("templates.yaml").read_text(encoding="utf-8")
    raw = yaml.safe_load(text)["types"]
    types = sorted((parse_template(name, d) for name, d in raw.items()), key=lambda t: t.feix)
    return MappingProxyType({t.name: t for t in types})


def grasp_type(name: str) -> GraspType:
    """The template called ``name``; UnknownName listing them."""
    types = grasp_types()
    try:
        return types[name]
    except (KeyError, TypeError):
        raise UnknownName("grasp type", name, tuple(types)) from None
