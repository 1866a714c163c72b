"""fivehand's file formats, one module per concept.

Each is a pydantic model that validates a file and publishes its JSON Schema
(``fivehand schema``):

- :mod:`.grasp`: the grasp document ``fivehand-grasp/1`` and :class:`Grasp`;
- :mod:`.object`: the one object schema (job files, grasp documents, viewer);
- :mod:`.pose`: a placement, ``{position, quaternion_xyzw}``;
- :mod:`.configuration`: joint angles by joint name (``q``, ``--q`` files);
- :mod:`.hand`: the hand's parameters;
- :mod:`.job`: the job file of ``fivehand synthesize``;
- :mod:`.read`: the one function that reads a file into a JSON/YAML value;
- :mod:`.schema`: the JSON Schemas; :mod:`.analyze`: analysis of a document.
"""

from .grasp import FORMAT, LOAD_TOL, UNITS, Grasp, GraspContact
from .read import DocumentError, read_value

__all__ = ["DocumentError", "FORMAT", "Grasp", "GraspContact", "LOAD_TOL", "UNITS", "read_value"]
