"""JSON Schemas (draft 2020-12) of fivehand's file formats, from the models that validate them.

``fivehand schema grasp|job|object|design`` prints them. The schema states the shape,
types, ranges and allowed values of a file; the rules that span fields (a
planar document's 2-component vectors, exactly one of mass and density, q
within the joint limits, a contact's ``loaded`` matching its force) are
checked by the readers and stated in each module's documentation.
"""

from __future__ import annotations

from typing import Any

#: The formats with a schema.
SCHEMAS: tuple[str, ...] = ("grasp", "job", "object", "design")

_TITLES = {
    "grasp": "fivehand grasp document (fivehand-grasp/1)",
    "job": "fivehand synthesize job file",
    "object": "fivehand object spec",
    "design": "fivehand design sweep file",
}


def json_schema(name: str) -> dict[str, Any]:
    """The JSON Schema of the format ``name`` (one of :data:`SCHEMAS`)."""
    from pydantic import TypeAdapter

    from .._util.validation import choice

    choice("schema", name, SCHEMAS)
    if name == "grasp":
        from .grasp import GraspModel

        schema = GraspModel.model_json_schema()
    elif name == "job":
        from .job import JobFileModel

        schema = JobFileModel.model_json_schema()
    elif name == "design":
        from .sweep import SweepFileModel

        schema = SweepFileModel.model_json_schema()
    else:
        from .object import ObjectSpec

        schema = TypeAdapter(ObjectSpec).json_schema()
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": _TITLES[name], **schema}
