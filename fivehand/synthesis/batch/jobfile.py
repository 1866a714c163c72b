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
                                   # or type: a grasp type (fivehand types), or all (every
                                   # type that applies to the object), instead of kind;
                                   # count: grasps wanted >= 1 (default 5; of each type);
                                   # max_attempts: candidates tried (default 200)
    seed: 0                        # seed of every job (default 0)
    gravity: [0, 0, -9.81]         # wrist frame [m/s^2] (default [0, 0, -9.81])
    worst_axis: false              # also the worst of the six axis directions
    simulate: false                # MuJoCo hold test of every grasp (fivehand.sim; pip install fivehand[sim])
    plan_check: true               # keep only grasps whose execution plan the compliant check says hold
    tau_max: 1.0                   # joint torque bound [N m] (default 1.0)

It expands into one :class:`~fivehand.synthesis.job.SynthesisJob` per
(object, hand, mu, grasps entry), in that nesting order (objects outermost).
Object ``name`` (default ``type`` followed by its index, e.g. ``sphere0``)
labels the results table and is not part of the job; names must be unique.
A mesh ``path`` is taken relative to the job file and stored absolute in the
job. Every field is validated here, before any work starts: the file against
its schema (:class:`fivehand.document.job.JobFileModel`, ``fivehand schema
job``; objects are the one object schema of :mod:`fivehand.document.object`),
then each object is built once with :func:`fivehand.objects.make_object` (so an
unreadable or non-watertight mesh is caught) and each hand with
:class:`~fivehand.HandParameters`. A problem raises :class:`JobFileError`
naming the file and the field, e.g. ``jobs.yaml: objects[1] (block):
mass=-1 is invalid: allowed a number > 0``.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..._util.errors import FivehandError, InvalidParameter
from ..._util.input_limits import MAX_JOBS
from ...document.read import DocumentError, read_value
from ...hand.parameters import HandParameters
from ..job import SynthesisJob

if TYPE_CHECKING:
    from pydantic import BaseModel


class JobFileError(DocumentError):
    """A job file cannot be read, or one of its fields is wrong.

    Attributes:
        path: The job file.
        field: Where in the file, e.g. ``"objects[1] (block)"`` (empty for the whole file).
        reason: What is wrong and what is allowed.
    """

    def __init__(self, path: str | Path, field: str, reason: str, hint: str = "") -> None:
        super().__init__(path, f"{field + ': ' if field else ''}{reason}", hint)
        self.field = field
        self.reason = reason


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

    def with_simulate(self) -> JobList:
        """The same jobs with ``simulate=True`` (``fivehand synthesize --simulate``)."""
        from dataclasses import replace

        jobs = tuple(replace(j, simulate=True) for j in self.jobs)
        names = {new.job_id: self.names[old.job_id] for old, new in zip(self.jobs, jobs, strict=False)}
        return JobList(self.path, jobs, names)


def load_job_file(path: str | Path) -> JobList:
    """Read, validate and expand a job file (format in this module's docstring).

    Raises:
        JobFileError: the file is unreadable, malformed, or a field is wrong.
    """
    path = Path(path).expanduser()
    return expand_jobs(read_spec(path, JobFileError), path)


def read_spec(path: Path, error: type[JobFileError]) -> Any:
    """The parsed YAML or JSON of a job or sweep file; an unreadable or malformed one raises ``error``."""
    try:
        return read_value(path, syntax="yaml")
    except DocumentError as exc:
        raise error(path, "", exc.reason, exc.hint) from None


def expand_jobs(data: Any, path: str | Path = "<job file>") -> JobList:
    """Validate a parsed job file ``data`` and expand it into jobs.

    ``path`` names the file in messages and is the base of relative mesh paths.

    Raises:
        JobFileError: naming the field that is wrong.
    """
    from ...document.job import JobFileModel

    path = Path(path).expanduser().absolute()
    model = validate_file(JobFileModel, data, path, "job file", JobFileError, needs="'objects' and 'mu'")

    n_jobs = (
        len(model.objects)
        * len(model.hands)
        * (len(model.mu) if isinstance(model.mu, list) else 1)
        * (len(model.grasps) if isinstance(model.grasps, list) else 1)
    )
    if n_jobs > MAX_JOBS:
        raise JobFileError(
            path,
            "",
            f"{n_jobs} jobs (objects x hands x mu x grasps), more than {MAX_JOBS}: split it into several job files",
        )
    objects = read_objects(data["objects"], path)
    hands = _hands([h.model_dump() for h in model.hands], path)
    mus = model.mu if isinstance(model.mu, list) else [model.mu]
    grasps = model.grasps if isinstance(model.grasps, list) else [model.grasps]
    common: dict[str, Any] = {
        "seed": model.seed,
        "gravity": tuple(model.gravity),
        "worst_axis": model.worst_axis,
        "simulate": model.simulate,
        "plan_check": model.plan_check,
        "tau_max": model.tau_max,
    }
    jobs: list[SynthesisJob] = []
    names: dict[str, str] = {}
    for name, spec in objects:
        for h, hand in enumerate(hands):
            for i, mu in enumerate(mus):
                for g, want in enumerate(grasps):
                    try:
                        job = SynthesisJob(
                            hand=hand,
                            object_spec=spec,
                            mu=mu,
                            kind=want.kind,
                            count=want.count,
                            max_attempts=want.max_attempts,
                            best_of=want.best_of,
                            grasp_type=want.type,
                            **common,
                        )
                    except FivehandError as exc:  # gravity beyond SynthesisJob's bound
                        raise JobFileError(path, "", str(exc)) from None
                    if job.job_id in names:
                        raise JobFileError(
                            path,
                            f"object {name!r} x hands[{h}] x mu[{i}] x grasps[{g}]",
                            f"repeats a job of object {names[job.job_id]!r} (same object, hand, mu "
                            "and grasps): remove the duplicate",
                        )
                    names[job.job_id] = name
                    jobs.append(job)
    return JobList(path, tuple(jobs), names)


def validate_file(
    model: type[BaseModel],
    data: Any,
    path: Path,
    root: str,
    error: type[JobFileError] = JobFileError,
    needs: str | None = None,
) -> Any:  # an instance of model (its callers read the fields they asked for)
    """``data`` checked against the pydantic ``model``; a bad field raises ``error(path, field, reason)``.

    A field inside ``objects[i]`` is named by the object's name, e.g. ``objects[1] (block): mass=-1 ...``
    (job files and design sweep files share this). With ``needs`` (the keys a file must have at
    least, e.g. ``"'objects' and 'mu'"``), ``data`` that is no mapping raises ``error`` saying so.
    """
    from ...document.validate import validate

    if needs is not None and not isinstance(data, Mapping):
        raise error(path, "", f"a {root} must be a mapping with at least {needs} (got {type(data).__name__})")
    try:
        return validate(model, data, root=root)
    except InvalidParameter as exc:
        m = re.match(r"objects\[(\d+)\]\.?(.*)", exc.name)
        if m is None:
            raise error(path, "", exc.head, exc.hint) from None
        i, rest = int(m.group(1)), m.group(2)
        raise error(
            path, f"objects[{i}] ({_name(data['objects'][i], i)})", exc.renamed(rest or "object").head, exc.hint
        ) from None


def _name(entry: Any, i: int) -> str:
    name = entry.get("name") if isinstance(entry, Mapping) else None
    if isinstance(name, str) and name:
        return name
    kind = entry.get("type") if isinstance(entry, Mapping) else None
    return f"{kind if isinstance(kind, str) else 'object'}{i}"


def read_objects(entries: list, path: Path) -> list[tuple[str, dict]]:
    """``(name, object spec)`` of each entry: names unique, mesh paths absolute, each object built once."""
    from ...document.object import build_object

    out: list[tuple[str, dict]] = []
    seen: dict[str, int] = {}
    for i, entry in enumerate(entries):
        spec = dict(entry)
        name = _name(spec, i)
        spec.pop("name", None)
        field = f"objects[{i}] ({name})"
        if name in seen:
            raise JobFileError(path, f"{field}.name", f"{name!r} is already the name of objects[{seen[name]}]")
        seen[name] = i
        if spec["type"] == "mesh":
            mesh = Path(spec["path"]).expanduser()
            spec["path"] = os.path.realpath(mesh if mesh.is_absolute() else path.parent / mesh)  # never raises
        try:
            build_object(spec, prefix="")
        except FivehandError as exc:
            raise JobFileError(path, field, str(exc)) from exc
        out.append((name, spec))
    return out


def _hands(entries: list[dict], path: Path) -> list[HandParameters]:
    out = []
    for i, entry in enumerate(entries):
        try:
            out.append(HandParameters(**entry))
        except FivehandError as exc:
            raise JobFileError(path, f"hands[{i}]", str(exc)) from exc
    return out
