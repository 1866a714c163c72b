"""Grasp types of the Feix taxonomy: templates as data, the definition check, object shapes.

- :mod:`.template`: :class:`GraspType` and the package's table (``templates.yaml``):
  :func:`grasp_types`, :func:`grasp_type`;
- :mod:`.definition`: whether a grasp is of a type, from its own data (:func:`type_mismatch`);
- :mod:`.shape`: an object's shape class and grasp width (:func:`shape_class`);
- :mod:`.sides`: the radial side of the finger links, for side opposition (:func:`radial_directions`).

Synthesis of a type by name is :class:`fivehand.synthesis.SynthesisJob` ``(grasp_type=...)``; the
types and their definitions in words are in ``docs/grasp-types.md``.
"""

from .definition import THUMB_ABDUCTED, THUMB_ADDUCTED, link_part, type_mismatch
from .shape import shape_class
from .sides import radial_directions
from .template import GraspType, grasp_type, grasp_types

__all__ = [
    "GraspType",
    "THUMB_ABDUCTED",
    "THUMB_ADDUCTED",
    "grasp_type",
    "grasp_types",
    "link_part",
    "radial_directions",
    "shape_class",
    "type_mismatch",
]
