"""Job files: a YAML (or JSON) list of objects x hand sizes x mu x grasps wanted.

A job file is a mapping; every key but ``objects`` and ``mu`` is optional::

    objects:                       # required, >= 1; each a make_object spec plus a name
      - {name: ball,  type: sphere, radius: 0.03, mass: 0.1}
      - {name: block, type: box, size: [0.05, 0.04, 0.06], mass: 0.15}
      - {name: part,  type: mesh, path: meshes/part.stl, scale: 0.001, density: 1200}
    hands:                         # default [{hl: 0.19, hb: 0.09}]
      - {hl: 0.19, hb: 0.09}       # HandParameters fields: hl, hb [m], side,
      - {hl: 0.17, hb: 0.08, side: left}   # proportions, radius_scale, density
    mu: [0.5, 1.0]                 # required: a number or a list, each in [0, 10]
    grasps: {kind: any, count: 5}  # or a list of them; kind: any | precision | power;
                                   # count: grasps wanted >= 1 (default 5);
                                   # max_attempts: candidates tried (default 200)
    seed: 0                        # seed of every job (default 0)
    gravity: [0, 0, -9.81]         # wrist frame [m/s^2] (default [0, 0, -9.81])
    worst_axis: false              # also the worst of the six axis directions
    tau_max: 1.0                   # joint torque bound [N m] (default 1.0)

It expands into one :class:`~fivehand.synthesis.job.SynthesisJob` per
(object, hand, mu, grasps entry), in that nesting order (objects outermost).
Object ``name`` (default ``type`` followed by its index, e.g. ``sphere0``)
labels the results table and is not part of the job; names must be unique.
A mesh ``path`` is taken relative to the job file and stored absolute in the
job. Every field is validated here, before any work starts: each object is
built once with :func:`fivehand.objects.make_object` (so an unreadable or
non-watertight mesh is caught), each hand with
:class:`~fivehand.HandParameters`. A problem raises :class:`JobFileError`
naming the file and the field, e.g. ``jobs.yaml: objects[1] (block): mass=-1
is invalid: allowed (0, inf] kg``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..errors import FivehandError, InvalidParameter, UnknownName
from ..parameters import HandParameters
from ..synthesis.job import GRASP_KINDS, SynthesisJob
from ..validation import number_in_range

#: Keys a job file may hold.
JOB_FILE_KEYS: tuple[str, ...] = ("objects", "hands", "mu", "grasps", "seed", "gravity", "worst_axis", "tau_max")
#: Keys of one ``grasps`` entry.
GRASPS_KEYS: tuple[str, ...] = ("kind", "count", "max_attempts")
#: Keys of one ``hands`` entry (the fields of HandParameters).
HAND_KEYS: tuple[str, ...] = ("hl", "hb", "side", "proportions", "radius_scale", "density")
DEFAULT_HANDS: tuple[dict[str, float], ...] = ({"hl": 0.19, "hb": 0.09},)
DEFAULT_GRASPS: dict[str, Any] = {"kind": "any", "count": 5}
#: Largest friction coefficient (SynthesisJob's bound).
MU_MAX = 10.0


class JobFileError(FivehandError, ValueError):
    """A job file cannot be read, or one of its fields is wrong.

    Attributes:
        path: The job file.
        field: Where in the file, e.g. ``"objects[1] (block)"`` (empty for the whole file).
        reason: What is wrong and what is allowed.
    """

    def __init__(self, path: str | Path, field: str, reason: str) -> None:
        self.path = str(path)
        self.field = field
        self.reason = reason
        super().__init__(f"{self.path}: {field + ': ' if field else ''}{reason}")


@dataclass(frozen=True)
class JobList:
    """The jobs of one job file.

    Attributes:
        path: The job file, absolute.
        jobs: One job per (object, hand, mu, grasps entry), objects outermost.
        names: ``job_id -> object name``, for the results table.
    """

    path: Path
    jobs: tuple[SynthesisJob, ...]
    names: Mapping[str, str]

    def __len__(self) -> int:
        return len(self.jobs)


def load_job_file(path: str | Path) -> JobList:
    """Read, validate and expand a job file (format in this module's docstring).

    Raises:
        JobFileError: the file is unreadable, malformed, or a field is wrong.
    """
    path = Path(path).expanduser()
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise JobFileError(path, "", f"cannot read the job file: {reason}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "invalid syntax"
        raise JobFileError(path, "", f"not valid YAML/JSON{where}: {problem}") from None
    return expand_jobs(data, path)


def expand_jobs(data: Any, path: str | Path = "<job file>") -> JobList:
    """Validate a parsed job file ``data`` and expand it into jobs.

    ``path`` names the file in messages and is the base of relative mesh paths.

    Raises:
        JobFileError: naming the field that is wrong.
    """
    path = Path(path).expanduser().absolute()
    base_dir = path.parent
    if not isinstance(data, Mapping):
        raise JobFileError(path, "", "a job file must be a mapping with at least 'objects' and 'mu' "
                                     f"(got {type(data).__name__})")
    for key in data:
        if key not in JOB_FILE_KEYS:
            raise JobFileError(path, "", str(UnknownName("job-file key", key, JOB_FILE_KEYS)))
    if "objects" not in data:
        raise JobFileError(path, "objects", "missing: list at least one object")
    if "mu" not in data:
        raise JobFileError(path, "mu", "missing: give a friction coefficient or a list of them, each in [0, 10]")

    objects = _objects(_nonempty_list(path, "objects", data["objects"]), base_dir, path)
    hands = _hands(_nonempty_list(path, "hands", data.get("hands", list(DEFAULT_HANDS))), path)
    mus = _nonempty_list(path, "mu", data["mu"], scalar_ok=True)
    grasps = _grasps(_nonempty_list(path, "grasps", data.get("grasps", DEFAULT_GRASPS), mapping_ok=True), path)
    common = {
        "seed": data.get("seed", 0),
        "gravity": data.get("gravity", (0.0, 0.0, -9.81)),
        "worst_axis": data.get("worst_axis", False),
        "tau_max": data.get("tau_max", 1.0),
    }
    if not isinstance(common["worst_axis"], bool):
        raise JobFileError(path, "worst_axis", f"{common['worst_axis']!r} is invalid: allowed true | false")
    gravity = common["gravity"]
    if isinstance(gravity, (str, bytes)) or not hasattr(gravity, "__len__") or len(gravity) != 3:
        raise JobFileError(path, "gravity", f"{gravity!r} is invalid: allowed 3 numbers [m/s^2]")
    common["gravity"] = tuple(gravity)
    try:
        mus = [number_in_range(f"mu[{i}]", mu, 0.0, MU_MAX) for i, mu in enumerate(mus)]
    except InvalidParameter as exc:
        raise JobFileError(path, "", str(exc)) from None

    jobs: list[SynthesisJob] = []
    names: dict[str, str] = {}
    for name, spec in objects:
        for h, hand in enumerate(hands):
            for i, mu in enumerate(mus):
                for g, want in enumerate(grasps):
                    try:
                        job = SynthesisJob(hand=hand, object_spec=spec, mu=mu, kind=want["kind"],
                                           n_grasps=want["count"], max_attempts=want["max_attempts"], **common)
                    except FivehandError as exc:  # seed, gravity, tau_max
                        raise JobFileError(path, "", str(exc)) from None
                    if job.job_id in names:
                        raise JobFileError(path, f"object {name!r} x hands[{h}] x mu[{i}] x grasps[{g}]",
                                           f"repeats a job of object {names[job.job_id]!r} (same object, hand, mu "
                                           "and grasps): remove the duplicate")
                    names[job.job_id] = name
                    jobs.append(job)
    return JobList(path, tuple(jobs), names)


def _nonempty_list(path: Path, key: str, value: Any, scalar_ok: bool = False, mapping_ok: bool = False) -> list:
    if scalar_ok and not isinstance(value, (list, tuple, Mapping, str)):
        value = [value]
    if mapping_ok and isinstance(value, Mapping):
        value = [value]
    if not isinstance(value, (list, tuple)):
        raise JobFileError(path, key, f"{value!r} is invalid: allowed a list")
    if not value:
        raise JobFileError(path, key, "empty: no jobs to run (list at least one)")
    return list(value)


def _objects(entries: list, base_dir: Path, path: Path) -> list[tuple[str, dict]]:
    from ..objects import make_object

    out: list[tuple[str, dict]] = []
    seen: dict[str, int] = {}
    for i, entry in enumerate(entries):
        field = f"objects[{i}]"
        if not isinstance(entry, Mapping):
            raise JobFileError(path, field, f"{entry!r} is invalid: allowed a mapping with a 'type' key, "
                                            "e.g. {type: sphere, radius: 0.03, mass: 0.1}")
        spec = dict(entry)
        name = spec.pop("name", None)
        if name is None:
            name = f"{spec.get('type', 'object')}{i}"
        if not isinstance(name, str) or not name:
            raise JobFileError(path, f"{field}.name", f"{name!r} is invalid: allowed a non-empty string")
        field = f"{field} ({name})"
        if name in seen:
            raise JobFileError(path, f"{field}.name", f"{name!r} is already the name of objects[{seen[name]}]")
        seen[name] = i
        if spec.get("type") == "mesh" and isinstance(spec.get("path"), str) and spec["path"]:
            mesh = Path(spec["path"]).expanduser()
            spec["path"] = str((mesh if mesh.is_absolute() else base_dir / mesh).resolve())
        try:
            make_object(spec)
        except FivehandError as exc:
            raise JobFileError(path, field, str(exc)) from exc
        out.append((name, spec))
    return out


def _hands(entries: list, path: Path) -> list[HandParameters]:
    out = []
    for i, entry in enumerate(entries):
        field = f"hands[{i}]"
        if not isinstance(entry, Mapping):
            raise JobFileError(path, field, f"{entry!r} is invalid: allowed a mapping, e.g. {{hl: 0.19, hb: 0.09}}")
        for key in entry:
            if key not in HAND_KEYS:
                raise JobFileError(path, field, str(UnknownName("hand field", key, HAND_KEYS)))
        try:
            out.append(HandParameters(**entry))
        except FivehandError as exc:
            raise JobFileError(path, field, str(exc)) from exc
    return out


def _grasps(entries: list, path: Path) -> list[dict[str, Any]]:
    out = []
    for i, entry in enumerate(entries):
        field = f"grasps[{i}]"
        if not isinstance(entry, Mapping):
            raise JobFileError(path, field, f"{entry!r} is invalid: allowed a mapping, e.g. {{kind: any, count: 5}}")
        for key in entry:
            if key not in GRASPS_KEYS:
                raise JobFileError(path, field, str(UnknownName("grasps field", key, GRASPS_KEYS)))
        kind = entry.get("kind", "any")
        if kind not in GRASP_KINDS:
            raise JobFileError(path, f"{field}.kind", f"{kind!r} is invalid: allowed one of {' | '.join(GRASP_KINDS)}")
        want = {"kind": kind}
        for key, default, hi in (("count", DEFAULT_GRASPS["count"], 10_000), ("max_attempts", 200, 10**7)):
            value = entry.get(key, default)
            if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= hi:
                raise JobFileError(path, f"{field}.{key}", f"{value!r} is invalid: allowed an integer in [1, {hi}]")
            want[key] = value
        out.append(want)
    return out
