"""The documented limits on what fivehand reads: one place for every bound.

Every file a user passes may come from someone else (a shared job file, a
grasp from another lab, a mesh from the web). These bounds are checked at the
file boundary, before any work: a value outside them is refused with exit
code 2 and one line naming the file and the field, in bounded time and memory.
The "Limits" table of docs/parameters.md lists them; tests read them from here.

Reading (:func:`fivehand.document.read.read_value`):

* regular files only (no devices, FIFOs or directories), at most
  :data:`MAX_DOCUMENT_BYTES` (a results folder's own files:
  :data:`MAX_RESULT_BYTES`);
* at most :data:`MAX_DEPTH` nested lists/objects and :data:`MAX_VALUES` values,
  counted after YAML aliases are expanded (so an alias "bomb" is refused
  without being expanded; an alias cycle is refused);
* integers of at most :data:`MAX_INT_DIGITS` digits (a longer one is refused
  naming its field; every accepted integer converts to a float).

Values (the schemas of :mod:`fivehand.document`): lengths and coordinates within
±:data:`MAX_COORDINATE` m, object dimensions at least
:data:`MIN_OBJECT_LENGTH`, friction μ within [0, :data:`MAX_MU`], forces within
±:data:`MAX_FORCE` N, at most :data:`MAX_CONTACTS` contacts per grasp and
[:data:`MIN_FRICTION_EDGES`, :data:`MAX_FRICTION_EDGES`] pyramid edges; every
number finite. Meshes: at most :data:`MAX_MESH_BYTES` and
:data:`MAX_MESH_FACES` triangles. Job files: at most :data:`MAX_JOBS` jobs.

The grasp kernels (:mod:`fivehand.grasp`) check the same contact, edge,
coordinate, μ, γ, force and torque-length bounds for callers that build
problems in code; the numbers here are theirs.
"""

from __future__ import annotations

MiB = 1 << 20

# -- files -------------------------------------------------------------------------------------------------------

#: Largest grasp document, job file, ``--q`` file or object file [bytes].
MAX_DOCUMENT_BYTES = 10 * MiB
#: Largest file of a results folder (``jobs/<id>.json`` holds up to 10,000 grasp documents) [bytes].
MAX_RESULT_BYTES = 128 * MiB
#: Largest mesh file (STL, OBJ, PLY) [bytes].
MAX_MESH_BYTES = 64 * MiB
#: Most triangles of a mesh object (simplify a larger mesh first).
MAX_MESH_FACES = 100_000
#: Most nested lists/objects in a document (a grasp document needs 4, a job file 5).
MAX_DEPTH = 32
#: Most values (numbers, strings, lists, objects) in a document, YAML aliases expanded.
MAX_VALUES = 1_000_000
#: Most values in a results-folder file (10,000 grasps of ~150 values each).
MAX_RESULT_VALUES = 4_000_000
#: Most digits of an integer (every accepted integer then converts to a float).
MAX_INT_DIGITS = 100
#: Longest name (object name, link name, metric name) [characters].
MAX_NAME_CHARS = 256
#: Longest other string (a mesh path, provenance) [characters].
MAX_TEXT_CHARS = 4096

# -- values ------------------------------------------------------------------------------------------------------

#: Largest ``|coordinate|`` [m] of a position, a torque reference, an object pose or an object dimension.
MAX_COORDINATE = 10.0
#: Smallest object dimension (radius, side, height, length) [m].
MIN_OBJECT_LENGTH = 1e-4
#: Largest friction coefficient μ.
MAX_MU = 10.0
#: Largest soft-finger torsion coefficient γ [m].
MAX_GAMMA = 10.0
#: Most contacts per grasp.
MAX_CONTACTS = 200
#: Fewest and most edges of a friction pyramid.
MIN_FRICTION_EDGES, MAX_FRICTION_EDGES = 3, 64
#: Largest ``|component|`` of a force, an external wrench [N, N m] or a normal-force bound [N].
MAX_FORCE = 1e6
#: Range of the torque length ρ that turns moments into force units [m].
MIN_TORQUE_LENGTH, MAX_TORQUE_LENGTH = 1e-12, 1e9
#: Largest object mass [kg].
MAX_MASS = 1e3
#: Largest object density [kg/m^3] (osmium: 22,590).
MAX_DENSITY = 1e5
#: Largest ``|component|`` of gravity [m/s^2].
MAX_GRAVITY = 1e3
#: Largest joint-torque bound τ_max [N m].
MAX_TAU = 1e3
#: Range of a mesh's ``scale`` [m per file unit].
MIN_MESH_SCALE, MAX_MESH_SCALE = 1e-6, 1e3
#: Largest ``|component|`` of a quaternion as written (it must have norm 1 within 1e-3).
MAX_QUATERNION_COMPONENT = 1.5
#: Most jobs one job file expands into (objects x hands x mu x grasps entries).
MAX_JOBS = 10_000

# -- messages ----------------------------------------------------------------------------------------------------

#: Longest error line the command line prints before its advice (the echoed input, the field,
#: what is allowed) [characters].
MAX_MESSAGE_CHARS = 300
#: Longest advice ("did you mean 0.19 m?", how to fix it) that ends an error line, never cut
#: below this (fivehand's own hints are far shorter) [characters].
MAX_HINT_CHARS = 300
#: Longest rendering of a value inside a message [characters].
MAX_VALUE_CHARS = 60
