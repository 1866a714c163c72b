"""The results folder of a batch run.

Layout of ``DIR``::

    manifest.json            format "fivehand-batch/2", the run's jobs (job_id, object name, job), job file
    jobs/<job_id>.json       SynthesisResult.to_dict() of each finished job (its grasps as documents)
    grasps/<job_id>-<k>.json grasp k (1 = best), a grasp document ``fivehand-grasp/1``
                             (:mod:`fivehand.document.grasp`; ``fivehand analyze`` / ``view --grasp``)
    results.csv              one row per grasp: job_id, object, job fields, rank, kind, grasp type,
                             contact links, grasp file and every metric (then the hold-test
                             columns :data:`SIM_COLUMNS`, when any grasp has them)
    jobs.csv                 one row per finished job: job fields, grasps found,
                             attempts, seconds and the reason when fewer were found
    sim/<job_id>-<k>.json    ``fivehand simulate DIR`` (:mod:`fivehand.synthesis.batch.simulate`): the hold test
                             of grasps/<job_id>-<k>.json, format "fivehand-sim/1": the grasp file, the
                             SHA-256 of its bytes and ``HoldResult.to_dict()``
    sim_summary.csv          ``fivehand simulate DIR``: hold rates per object and grasp kind

Every file is written atomically (:mod:`fivehand._util.atomic`). A job counts as
finished once ``jobs/<job_id>.json`` exists and loads; its grasp files are
written before it, and both tables are rebuilt from the finished jobs (in the
manifest's order, so two runs of one job file give the same ``results.csv``
byte for byte) after each job. A kill at any moment therefore leaves every
finished job intact and loadable; the tables are rebuilt on the next run.

A hold-test file counts only while the SHA-256 it records is that of its grasp
file as it is now: a grasp written again (a re-run job) is tested again, never
merged with an old verdict. Its columns in ``results.csv`` are booleans and
counts only (no distances, no timings), so the table stays byte for byte the
same from run to run; the distances and times are in the file (they repeat
bit for bit within a process, and to the last digits only from one process
to another).

Folders written by fivehand 0.1 (format ``fivehand-batch/1``, whose grasp
files were not grasp documents) are refused by :meth:`ResultStore.open` and
:func:`check_results_folder` with a message saying how to re-run them.

One run at a time writes a folder: :meth:`ResultStore.lock` takes an
``flock`` on ``DIR/.lock`` (which holds the holder's process id), so a
second run or ``--resume`` on a folder in use is refused, naming that process.

A folder belongs to one job file: opening a folder that already holds results
needs ``resume=True``, and with ``resume=True`` its manifest must list the
same jobs (a folder holding another job file's results is refused with
:class:`~fivehand.OutputError`, so results are never silently mixed).
"""

from __future__ import annotations

import csv
import fcntl
import hashlib
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any, cast

from ..._util.atomic import OutputError, write_text_atomic
from ..._util.input_limits import MAX_RESULT_BYTES, MAX_RESULT_VALUES
from ...document.grasp import Grasp
from ...document.read import DocumentError, read_value
from ...sim.result import AXIS_LABELS
from ..job import SynthesisJob, SynthesisResult

MANIFEST = "manifest.json"
#: The lock file of a folder in use (holds the holder's process id).
LOCK = ".lock"
RESULTS_CSV = "results.csv"
JOBS_CSV = "jobs.csv"
FORMAT = "fivehand-batch/2"
#: Folder of the hold-test files and their format (``fivehand simulate DIR``).
SIM_DIR = "sim"
SIM_FORMAT = "fivehand-sim/1"
SIM_SUMMARY_CSV = "sim_summary.csv"
#: Column name of each pulling direction's verdict: "+x" -> sim_held_px, "-x" -> sim_held_mx, ...
HELD_COLUMNS: dict[str, str] = {lab: f"sim_held_{'p' if lab[0] == '+' else 'm'}{lab[1]}" for lab in AXIS_LABELS}
#: The hold-test columns of results.csv, last and in this order: held along the job's gravity (0/1,
#: empty without gravity), axis directions held of 6, then each direction held (0/1).
SIM_COLUMNS: tuple[str, ...] = ("sim_hold_gravity", "sim_hold_6", *HELD_COLUMNS.values())
#: Results-folder formats that are refused, with how to re-run them.
OLD_FORMATS: tuple[str, ...] = ("fivehand-batch/1",)
#: Metrics every grasp carries (see :class:`fivehand.synthesis.job.Grasp`), first in the table.
CORE_METRICS: tuple[str, ...] = (
    "score",
    "epsilon",
    "force_closure",
    "total_normal_force",
    "equilibrium_residual",
    "max_gap",
    "max_penetration",
    "max_torque_ratio",
    "n_contacts",
)
#: Job columns of both tables, in order.
JOB_COLUMNS: tuple[str, ...] = (
    "job_id",
    "object",
    "object_type",
    "object_spec",
    "hl",
    "hb",
    "side",
    "proportions",
    "radius_scale",
    "hand_density",
    "mu",
    "kind_wanted",
    "type_wanted",
    "n_grasps",
    "seed",
    "gravity_x",
    "gravity_y",
    "gravity_z",
    "worst_axis",
    "simulate",
    "tau_max",
    "max_attempts",
)


class FolderInUse(OutputError):
    """A results folder is being written by another process (see :meth:`ResultStore.lock`)."""


class ResultStore:
    """The results folder ``root`` for the jobs ``jobs`` (see the module docstring).

    Build it with :meth:`open`, which checks the folder without writing; then
    :meth:`prepare` creates it, and :meth:`add` records each finished job.

    Attributes:
        root: The folder.
        jobs: The run's jobs, in table order.
        names: ``job_id -> object name``.
        results: ``job_id -> SynthesisResult`` of the finished jobs.
        sims: ``(job_id, rank) -> results.csv hold-test columns`` of the grasps whose hold-test
            file (``sim/``) loads and matches the grasp file (see the module doc).
    """

    def __init__(
        self, root: Path, jobs: Sequence[SynthesisJob], names: Mapping[str, str], job_file: str | None = None
    ) -> None:
        self.root = Path(root)
        self.jobs = tuple(jobs)
        self.names = {j.job_id: names.get(j.job_id, j.object_spec["type"]) for j in self.jobs}
        self.job_file = job_file
        self.results: dict[str, SynthesisResult] = {}
        self.sims: dict[tuple[str, int], dict[str, int]] = {}
        self._rows: dict[str, tuple[dict, list[dict]]] = {}  # job_id -> table rows of its result
        self._lines: dict[str, tuple[tuple[str, ...], str, str]] = {}  # job_id -> (metric columns, CSV lines)
        self.resume = False
        self._lock_fd: int | None = None

    # -- opening -----------------------------------------------------------------------------------------------

    @classmethod
    def open(
        cls,
        root: str | os.PathLike,
        jobs: Sequence[SynthesisJob],
        names: Mapping[str, str] | None = None,
        job_file: str | None = None,
        resume: bool = False,
    ) -> ResultStore:
        """Check that ``root`` may take these jobs; writes nothing.

        Raises:
            OutputError: ``root`` is a file; it holds results but ``resume`` is
                False; or it holds the results of other jobs.
        """
        store = cls(Path(root).expanduser(), jobs, names or {}, job_file)
        store.resume = resume
        store._check()
        return store

    @classmethod
    def existing(cls, root: str | os.PathLike) -> ResultStore:
        """The results folder ``root`` as its manifest describes it (its jobs, names and job file).

        Opened to resume; writes nothing. ``fivehand simulate DIR`` opens its folder so.

        Raises:
            OutputError: ``root`` is not a directory, has no manifest (not a results folder), has one of an
                older format, or one that does not list jobs.
        """
        root = Path(root).expanduser()
        if not root.is_dir():
            raise OutputError(f"{str(root)!r} is not a directory (a folder written by fivehand synthesize)")
        check_results_folder(root)
        path = root / MANIFEST
        try:
            data = read_value(path, max_bytes=MAX_RESULT_BYTES, max_values=MAX_RESULT_VALUES)
            entries = data["jobs"]
            jobs = [SynthesisJob.from_dict(e["job"]) for e in entries]
            names = {j.job_id: str(e["object"]) for j, e in zip(jobs, entries, strict=False)}
            job_file = data.get("job_file")
        except (DocumentError, KeyError, TypeError, ValueError, AttributeError):
            raise OutputError(f"{str(path)!r} is not a fivehand batch manifest (it does not list its jobs)") from None
        if any(str(e.get("job_id")) != j.job_id for j, e in zip(jobs, entries, strict=False)):
            raise OutputError(f"{str(path)!r} lists jobs whose ids do not match them: the folder was edited")
        return cls.open(root, jobs, names, job_file if isinstance(job_file, str) else None, resume=True)

    def _check(self) -> None:
        """The checks of :meth:`open` (run again under the lock, see :meth:`lock`)."""
        root = self.root
        if root.exists() and not root.is_dir():
            raise OutputError(f"--out {str(root)!r} exists and is not a directory")
        check_results_folder(root, missing_ok=True)
        old_ids = self._manifest_ids()
        found = self._result_files()
        if (old_ids is not None or found) and not self.resume:
            raise OutputError(
                f"--out {str(root)!r} already holds the results of a run ({len(found)} finished jobs): pass --resume "
                "to finish that run, or choose another --out"
            )
        mine = {j.job_id for j in self.jobs}
        foreign = sorted((set(old_ids or ()) | {p.stem for p in found}) - mine)
        if foreign or (old_ids is not None and set(old_ids) != mine):
            raise OutputError(
                f"--out {str(root)!r} holds the results of another job file ({len(foreign)} of its jobs are not in "
                "this one): choose another --out, or resume with the job file that made it"
            )

    # -- the lock ----------------------------------------------------------------------------------------------

    def lock(self) -> None:
        """Create the folder and take its lock (``DIR/.lock``, ``flock``), then check it again.

        One run at a time writes a folder: a second run, or a ``--resume``, on a
        folder in use is refused naming the holder's process id. The lock is the
        kernel's, released when the holder exits however it exits (a kill
        included), so a killed run's folder can be resumed at once; the file stays.

        Raises:
            FolderInUse: another process holds the lock.
            OutputError: the folder cannot be created, or the checks of :meth:`open`
                now fail (another run finished into it meanwhile).
        """
        if self._lock_fd is not None:
            return
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.root / LOCK, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC | os.O_NOFOLLOW, 0o666)
        except OSError as exc:
            raise OutputError(f"cannot use --out {str(self.root)!r}: {exc.strerror or exc}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
            os.close(fd)
            raise FolderInUse(
                f"--out {str(self.root)!r} is in use by another fivehand run (pid {holder}): wait for it to finish, "
                "or choose another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._lock_fd = fd
        try:
            self._check()
        except BaseException:
            self.unlock()
            raise

    def unlock(self) -> None:
        """Release the lock taken by :meth:`lock` (no-op if not held)."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    def prepare(self) -> set[str]:
        """Take the lock (:meth:`lock`), create the folder and the manifest; load the finished jobs.

        Returns their ids.

        A result file that does not load (or is for another job) counts as not
        finished: its job runs again and the file is replaced.
        """
        self.lock()
        for sub in (self.root, self.root / "jobs", self.root / "grasps"):
            try:
                sub.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise OutputError(f"cannot create {str(sub)!r}: {exc.strerror}") from None
        for folder in (self.root, self.root / "jobs", self.root / "grasps", self.root / SIM_DIR):
            for tmp in folder.glob(".*.tmp"):  # left by a kill during an atomic write
                tmp.unlink(missing_ok=True)
        manifest = {
            "format": FORMAT,
            "job_file": self.job_file,
            "jobs": [{"job_id": j.job_id, "object": self.names[j.job_id], "job": j.to_dict()} for j in self.jobs],
        }
        write_text_atomic(self.root / MANIFEST, json.dumps(manifest, indent=2) + "\n")
        self._rows.clear()
        self._lines.clear()
        self.sims.clear()
        for job in self.jobs:
            result = self.load(job)
            if result is not None:
                self.results[job.job_id] = result
                self._write_grasps(result, only_missing=True)
                self._load_sims(result)
        self.write_tables()
        return set(self.results)

    def load(self, job: SynthesisJob) -> SynthesisResult | None:
        """The finished result of ``job``, or None if it is missing or does not load."""
        path = self.job_path(job.job_id)
        try:
            data = read_value(path, max_bytes=MAX_RESULT_BYTES, max_values=MAX_RESULT_VALUES)
            result = SynthesisResult.from_dict(data)
        except (DocumentError, ValueError, KeyError, TypeError, AttributeError):
            return None
        return result if result.job.job_id == job.job_id else None

    # -- writing ---------------------------------------------------------------------------------------------

    def job_path(self, job_id: str) -> Path:
        """Result file of job ``job_id``."""
        return self.root / "jobs" / f"{job_id}.json"

    def grasp_path(self, job_id: str, rank: int) -> Path:
        """Grasp file of the ``rank``-th best grasp (1 = best)."""
        return self.root / "grasps" / f"{job_id}-{rank}.json"

    def add(self, result: SynthesisResult) -> None:
        """Record a finished job: its grasp files, then its job file, then the tables."""
        job_id = result.job.job_id
        if job_id not in self.names:
            raise OutputError(f"result for job {job_id}, which is not one of this run's jobs")
        if self.job_file is not None:  # the documents say which command wrote them
            command = f"fivehand synthesize {self.job_file}"
            result = replace(result, grasps=tuple(g.with_provenance(created_by=command) for g in result.grasps))
        self._write_grasps(result)
        write_text_atomic(self.job_path(job_id), json.dumps(result.to_dict(), indent=2) + "\n")
        self.results[job_id] = result
        self._rows.pop(job_id, None)
        self._lines.pop(job_id, None)
        self._load_sims(result)  # an earlier hold test counts only if the grasp file is byte for byte the same
        self.write_tables()

    # -- hold tests (fivehand simulate DIR) ---------------------------------------------------------------------

    def sim_path(self, job_id: str, rank: int) -> Path:
        """Hold-test file of the grasp file :meth:`grasp_path` ``(job_id, rank)``."""
        return self.root / SIM_DIR / f"{job_id}-{rank}.json"

    def grasp_digest(self, job_id: str, rank: int) -> str | None:
        """SHA-256 (hex) of the grasp file's bytes, or None when it cannot be read."""
        try:
            return hashlib.sha256(self.grasp_path(job_id, rank).read_bytes()).hexdigest()
        except OSError:
            return None

    def add_sim(self, job_id: str, rank: int, result: Mapping[str, Any], digest: str) -> dict[str, int]:
        """Record the hold test of grasp ``(job_id, rank)``.

        ``result`` is ``HoldResult.to_dict()`` of the grasp file whose SHA-256 is ``digest``.
        Writes its file atomically and returns its results.csv columns; the tables are rebuilt
        by the next :meth:`write_tables`.

        Raises:
            ValueError: ``result`` is not a hold test's dict (see :func:`sim_columns`).
        """
        if job_id not in self.results or not 1 <= rank <= len(self.results[job_id].grasps):
            raise OutputError(f"hold test for grasp {job_id}-{rank}, which is not a finished grasp of this folder")
        columns = sim_columns(result)
        record = {
            "format": SIM_FORMAT,
            "grasp_file": self._grasp_file(job_id, rank),
            "grasp_sha256": digest,
            "columns": columns,
            "result": json_safe(result),
        }
        (self.root / SIM_DIR).mkdir(exist_ok=True)
        write_text_atomic(self.sim_path(job_id, rank), json.dumps(record, indent=2, allow_nan=False) + "\n")
        self.sims[(job_id, rank)] = columns
        self._rows.pop(job_id, None)
        self._lines.pop(job_id, None)
        return columns

    def load_sim(self, job_id: str, rank: int, digest: str | None = None) -> dict[str, int] | None:
        """The results.csv columns of grasp ``(job_id, rank)``'s hold-test file, or None.

        None when the file is missing, does not load, is not a hold test, or records another
        SHA-256 than ``digest`` (default: the grasp file's own now).
        """
        digest = self.grasp_digest(job_id, rank) if digest is None else digest
        path = self.sim_path(job_id, rank)
        if digest is None or not path.is_file():
            return None
        try:
            data = read_value(path, max_bytes=MAX_RESULT_BYTES, max_values=MAX_RESULT_VALUES)
            if (
                data["format"] != SIM_FORMAT
                or data["grasp_file"] != self._grasp_file(job_id, rank)
                or data["grasp_sha256"] != digest
            ):
                return None
            return sim_columns(data["result"])
        except (DocumentError, KeyError, TypeError, ValueError):
            return None

    def _load_sims(self, result: SynthesisResult) -> None:
        job_id = result.job.job_id
        for key in [k for k in self.sims if k[0] == job_id]:
            del self.sims[key]
        if not (self.root / SIM_DIR).is_dir():
            return
        for rank in range(1, len(result.grasps) + 1):
            columns = self.load_sim(job_id, rank)
            if columns is not None:
                self.sims[(job_id, rank)] = columns

    def _grasp_file(self, job_id: str, rank: int) -> str:
        return self.grasp_path(job_id, rank).relative_to(self.root).as_posix()

    def _write_grasps(self, result: SynthesisResult, only_missing: bool = False) -> None:
        for rank, grasp in enumerate(result.grasps, start=1):
            path = self.grasp_path(result.job.job_id, rank)
            if not (only_missing and path.exists()):
                grasp.save(path)

    def write_tables(self) -> None:
        """Rebuild ``results.csv`` and ``jobs.csv`` from the finished jobs, atomically.

        Each finished job's CSV lines are rendered once (:meth:`_table_lines`, again only when a new
        metric adds a column); a rebuild joins them, so a run's tables cost linear time in its job
        count.
        """
        done = [j.job_id for j in self.jobs if j.job_id in self.results]
        present = {k for job_id in done for g in self.results[job_id].grasps for k in g.metrics}
        present |= {k for columns in self.sims.values() for k in columns}
        extra = sorted(present - set(CORE_METRICS) - set(SIM_COLUMNS))
        metrics = (*CORE_METRICS, *extra, *(c for c in SIM_COLUMNS if c in present))
        grasp_cols = [*JOB_COLUMNS, "attempts", "rank", "kind", "grasp_type", "links", "grasp_file", *metrics]
        job_cols = [*JOB_COLUMNS, "n_found", "attempts", "seconds", "reason"]
        lines = [self._table_lines(job_id, metrics) for job_id in done]
        write_text_atomic(self.root / RESULTS_CSV, _csv(grasp_cols, []) + "".join(g for _, g in lines))
        write_text_atomic(self.root / JOBS_CSV, _csv(job_cols, []) + "".join(j for j, _ in lines))

    def _table_lines(self, job_id: str, metrics: tuple[str, ...]) -> tuple[str, str]:
        """The jobs.csv line and the results.csv lines of a finished job for these metric columns, cached."""
        cached = self._lines.get(job_id)
        if cached is None or cached[0] != metrics:
            job_row, grasps = self._table_rows(job_id)
            grasp_rows = [
                {
                    **{k: v for k, v in g.items() if k != "metrics"},
                    **{m: _cell(g["metrics"].get(m, "")) for m in metrics},
                }
                for g in grasps
            ]
            grasp_cols = [*JOB_COLUMNS, "attempts", "rank", "kind", "grasp_type", "links", "grasp_file", *metrics]
            job_cols = [*JOB_COLUMNS, "n_found", "attempts", "seconds", "reason"]
            cached = (metrics, _csv(job_cols, [job_row], header=False), _csv(grasp_cols, grasp_rows, header=False))
            self._lines[job_id] = cached
        return cached[1], cached[2]

    # -- helpers -----------------------------------------------------------------------------------------------

    def _table_rows(self, job_id: str) -> tuple[dict, list[dict]]:
        """The jobs.csv row and the results.csv rows (metrics still as a dict) of a finished job, cached."""
        cached = self._rows.get(job_id)
        if cached is None:
            result = self.results[job_id]
            fields = self._job_fields(result.job)
            job_row = {
                **fields,
                "n_found": len(result.grasps),
                "attempts": result.attempts,
                "seconds": result.seconds,
                "reason": result.reason or "",
            }
            grasps = [
                {
                    **fields,
                    "attempts": result.attempts,
                    **self._grasp_fields(result, rank, grasp),
                    "metrics": {**grasp.metrics, **self.sims.get((job_id, rank), {})},
                }
                for rank, grasp in enumerate(result.grasps, start=1)
            ]
            cached = self._rows[job_id] = (job_row, grasps)
        return cached

    def _job_fields(self, job: SynthesisJob) -> dict[str, Any]:
        h = job.hand
        return {
            "job_id": job.job_id,
            "object": self.names[job.job_id],
            "object_type": job.object_spec["type"],
            "object_spec": json.dumps(job.object_spec, sort_keys=True),
            "hl": h.hl,
            "hb": h.hb,
            "side": h.side,
            "proportions": h.proportions,
            "radius_scale": h.radius_scale,
            "hand_density": h.density,
            "mu": job.mu,
            "kind_wanted": job.kind,
            "type_wanted": job.grasp_type or "",
            "n_grasps": job.count,
            "seed": job.seed,
            "gravity_x": job.gravity[0],
            "gravity_y": job.gravity[1],
            "gravity_z": job.gravity[2],
            "worst_axis": int(job.worst_axis),
            "simulate": int(job.simulate),
            "tau_max": job.tau_max,
            "max_attempts": job.max_attempts,
        }

    def _grasp_fields(self, result: SynthesisResult, rank: int, grasp: Grasp) -> dict[str, Any]:
        path = self.grasp_path(result.job.job_id, rank).relative_to(self.root)
        return {
            "rank": rank,
            "kind": grasp.kind,
            "grasp_type": grasp.grasp_type or "",
            "links": ";".join(cast(str, c.link) for c in grasp.contacts),  # synthesis names every link
            "grasp_file": path.as_posix(),
        }

    def _manifest_ids(self) -> list[str] | None:
        path = self.root / MANIFEST
        if not path.exists():
            return None
        try:
            return [
                str(j["job_id"])
                for j in read_value(path, max_bytes=MAX_RESULT_BYTES, max_values=MAX_RESULT_VALUES)["jobs"]
            ]
        except (DocumentError, KeyError, TypeError):
            raise OutputError(f"{str(path)!r} is not a fivehand batch manifest: choose another --out") from None

    def _result_files(self) -> list[Path]:
        folder = self.root / "jobs"
        return sorted(folder.glob("*.json")) if folder.is_dir() else []


def check_results_folder(root: str | Path, missing_ok: bool = False) -> None:
    """Refuse a results folder of an older format (or, unless ``missing_ok``, one without a manifest).

    Raises:
        OutputError: saying how to re-run the old folder's job file.
    """
    path = Path(root).expanduser() / MANIFEST
    if not path.exists():
        if missing_ok:
            return
        raise OutputError(f"{str(root)!r} is not a fivehand synthesize results folder (no {MANIFEST})")
    try:
        data = read_value(path, max_bytes=MAX_RESULT_BYTES, max_values=MAX_RESULT_VALUES)
    except DocumentError as exc:
        raise OutputError(str(exc)) from None
    fmt = data.get("format") if isinstance(data, dict) else None
    if fmt == FORMAT:
        return
    if isinstance(fmt, str) and fmt.startswith("fivehand-design/"):
        raise OutputError(
            f"{str(root)!r} is a design study, not a fivehand synthesize results folder (its "
            f"synthesis runs are in {str(Path(root) / 'synthesis')!r})"
        )
    job_file = data.get("job_file") if isinstance(data, dict) else None
    rerun = f"fivehand synthesize {job_file or 'JOBFILE'} --out NEWDIR"
    if fmt in OLD_FORMATS:
        raise OutputError(f"{str(root)!r} was written by an older fivehand (format {fmt}): re-run it with `{rerun}`")
    raise OutputError(
        f"{str(path)!r} has format {fmt!r}, not {FORMAT!r}: choose another --out, or re-run with `{rerun}`"
    )


def sim_columns(result: Mapping[str, Any]) -> dict[str, int]:
    """The results.csv columns (:data:`SIM_COLUMNS`) of a hold test, ``HoldResult.to_dict()``.

    ``sim_hold_gravity`` (0/1; left out without gravity), ``sim_hold_6`` and each direction's 0/1.

    Raises:
        ValueError: ``result`` lacks the six runs in order with boolean verdicts, or its counts
            disagree with them.
    """
    try:
        axes = list(result["axes"])
        labels = [r["label"] for r in axes]
        held = [r["held"] for r in axes]
        count, along = result["hold_count"], result["held_gravity"]
    except (KeyError, TypeError) as exc:
        raise ValueError(f"not a hold test's result (missing {exc})") from None
    if labels != list(AXIS_LABELS) or not all(isinstance(h, bool) for h in held):
        raise ValueError(
            f"not a hold test's result: runs {labels!r}, expected {list(AXIS_LABELS)} with held true/false"
        )
    if count != sum(held) or not (along is None or isinstance(along, bool)):
        raise ValueError(f"a hold test's counts disagree with its runs (hold_count {count!r}, held {held})")
    columns = {} if along is None else {"sim_hold_gravity": int(along)}
    columns["sim_hold_6"] = int(count)
    columns.update({HELD_COLUMNS[lab]: int(h) for lab, h in zip(labels, held, strict=False)})
    return columns


def json_safe(value: Any) -> Any:
    """``value`` for strict JSON: infinities and NaN (a run that diverged) as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if hasattr(value, "item"):  # numpy scalar
        return json_safe(value.item())
    return value


def _cell(value: Any) -> Any:
    """A metric as a CSV cell: Python int/float (``repr`` round-trips exactly)."""
    if isinstance(value, bool):
        return int(value)
    if hasattr(value, "item"):  # numpy scalar
        value = value.item()
    return value


def _csv(columns: Sequence[str], rows: Sequence[Mapping[str, Any]], header: bool = True) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(columns), lineterminator="\n")
    if header:
        writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()
