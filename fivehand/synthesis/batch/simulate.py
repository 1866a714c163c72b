"""The MuJoCo hold test of every grasp of a results folder (``fivehand simulate DIR``), resumably.

:func:`run_simulations` opens a folder written by ``fivehand synthesize``
(:meth:`fivehand.synthesis.batch.store.ResultStore.existing`: its manifest, jobs and
lock), reads and checks every grasp document of its finished jobs before any
work, then sends one task per grasp not yet tested to the batch runner's
machinery (:func:`fivehand.synthesis.batch.runner.run_tasks`: local processes, all cores
by default, or the Dask cluster at ``scheduler``). Each task runs
:func:`fivehand.sim.hold_test` on the grasp; each result is written
atomically as it comes back, as ``sim/<job_id>-<k>.json`` beside
``grasps/<job_id>-<k>.json`` (layout and format in :mod:`fivehand.synthesis.batch.store`).
``results.csv`` gains the hold-test columns
(:data:`~fivehand.synthesis.batch.store.SIM_COLUMNS`) whenever all grasps of a job are
tested and at the end, and ``sim_summary.csv`` gives the hold rates per object
and grasp kind (:func:`hold_rates`).

A kill at any moment keeps every written result; ``resume=True`` tests only
the grasps without one (a result counts only while its grasp file is byte for
byte the one tested). Without ``resume`` a folder that already holds hold
tests is refused, so no verdict is silently replaced. A grasp whose test
raises is recorded in :attr:`SimSummary.failed` and the others go on; a
resumed run tries it again.
"""

from __future__ import annotations

import csv
import io
import multiprocessing
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path
from typing import Any, cast

from ..._util.atomic import OutputError, write_text_atomic
from ..._util.errors import InvalidParameter
from ..._util.progress import ProgressBar
from ...document.grasp import Grasp
from ...document.read import DocumentError
from ...hand.parameters import HandParameters
from .runner import RunCounts, check_workers, dask_client, run_tasks
from .store import SIM_DIR, SIM_SUMMARY_CSV, ResultStore, sim_columns

#: Columns of ``sim_summary.csv``.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "object",
    "kind",
    "grasps",
    "tested",
    "held_gravity",
    "gravity_rate",
    "directions_held",
    "direction_rate",
    "held_all_6",
    "all_6_rate",
)


@dataclass(frozen=True)
class SimTask:
    """One hold test: grasp ``rank`` of job ``job_id`` (the document of ``grasps/<job_id>-<rank>.json``)."""

    job_id: str
    rank: int
    grasp: Grasp


def simulate_task(task: SimTask) -> dict[str, Any]:
    """The work of one task, in a worker: ``hold_test(task.grasp).to_dict()``."""
    from ...sim import hold_test

    return hold_test(task.grasp).to_dict()


@dataclass
class SimSummary(RunCounts):
    """What a ``simulate DIR`` run did.

    Attributes:
        out_dir: The results folder.
        jobs: Jobs of the folder's run; ``unfinished``: those without a result (their grasps are not tested).
        total: Grasps of the finished jobs.
        skipped: Grasps tested before (resume), not tested again.
        done: Grasps tested by this run.
        failed: ``"<job_id>-<rank>" -> error`` of the grasps whose test raised.
        rates: The rows of ``sim_summary.csv`` (:func:`hold_rates`).
        seconds: Wall time [s].
    """

    out_dir: Path
    jobs: int
    unfinished: int
    total: int
    _: KW_ONLY
    rates: list[dict[str, Any]] = field(default_factory=list)


def run_simulations(
    out_dir: str | os.PathLike,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: bool = True,
    test_fn: Callable[[SimTask], Mapping[str, Any]] | None = None,
) -> SimSummary:
    """Hold-test every grasp of the results folder ``out_dir`` (see the module doc).

    Args:
        out_dir: A folder written by ``fivehand synthesize`` (or :func:`fivehand.synthesis.batch.runner.run_jobs`).
        workers: Local processes (default ``os.cpu_count()``); not with ``scheduler``.
        scheduler: Address of a Dask scheduler, e.g. ``"tcp://127.0.0.1:8786"``.
        resume: Finish an earlier run: test only the grasps without a hold-test file.
        progress: Draw a progress bar on stderr (a terminal; one line in a log).
        test_fn: Picklable module-level ``SimTask -> HoldResult.to_dict()``; default :func:`simulate_task`.

    Raises:
        InvalidParameter: a bad ``workers`` or ``scheduler``.
        OutputError: ``out_dir`` is not a results folder, or holds hold tests and ``resume`` is False.
        FolderInUse: another run is writing ``out_dir``.
        DocumentError: a grasp document does not load or cannot be simulated (nothing is written).
        MissingDependency, SchedulerError: as :func:`fivehand.synthesis.batch.runner.run_jobs`.
        KeyboardInterrupt: after stopping the workers; written results are kept and the tables rebuilt.
    """
    t0 = time.perf_counter()
    check_workers(workers, scheduler)
    test_fn = simulate_task if test_fn is None else test_fn
    store = ResultStore.existing(out_dir)
    client = dask_client(scheduler) if scheduler is not None else None  # before anything is written
    try:
        store.lock()  # one run at a time per folder (synthesize included), until this function returns
        finished = {j.job_id: r for j in store.jobs if (r := store.load(j)) is not None}
        tasks = _read_grasps(store, finished)  # every document checked before anything is written
        if not resume and any(store.load_sim(t.job_id, t.rank) is not None for t in tasks):
            raise OutputError(
                f"{str(store.root)!r} already holds hold tests of its grasps: pass --resume to finish that run, "
                f"or delete {str(store.root / SIM_DIR)!r} to test every grasp again"
            )
        store.prepare()  # restores a grasp file a finished job lists but the folder lacks, loads the hold tests
        digests = {(t.job_id, t.rank): store.grasp_digest(t.job_id, t.rank) for t in tasks}
        pending = [t for t in tasks if (t.job_id, t.rank) not in store.sims]
        summary = SimSummary(
            store.root,
            len(store.jobs),
            len(store.jobs) - len(store.results),
            total=sum(len(r.grasps) for r in store.results.values()),
        )
        summary.skipped = summary.total - len(pending)
        left = {job_id: 0 for job_id in store.results}
        for t in pending:
            left[t.job_id] += 1
        bar = ProgressBar("simulation", "grasps") if progress else None
        if bar is not None:
            bar.update(summary.skipped, summary.total)

        def record(task: SimTask, result: object, error: BaseException | None) -> None:
            key = f"{task.job_id}-{task.rank}"
            if error is None:
                try:
                    # add_sim refuses (ValueError, TypeError) what is not a hold test's dict; prepare() restored
                    # every grasp file, so each has its digest
                    store.add_sim(
                        task.job_id,
                        task.rank,
                        cast(Mapping[str, Any], result),
                        cast(str, digests[(task.job_id, task.rank)]),
                    )
                    summary.done += 1
                except (ValueError, TypeError) as exc:  # not a hold test's result
                    error = exc
            if error is not None:
                summary.fail(key, error)
            left[task.job_id] -= 1
            if left[task.job_id] == 0:
                store.write_tables()  # a job's grasps all tested: its rows complete
            if bar is not None:
                bar.update(1, summary.total)

        try:
            if (
                pending
                and client is None
                and (workers or os.cpu_count() or 1) > 1
                and multiprocessing.get_start_method() == "fork"
            ):
                from ...sim.scene import warm_up

                # MuJoCo and the scene's hand text, built once here and inherited by the forked workers
                # (_read_grasps checked that every grasp has a hand and mu)
                warm_up((cast(HandParameters, t.grasp.hand), t.grasp.tau_max, cast(float, t.grasp.mu)) for t in pending)
            run_tasks(test_fn, pending, record, workers=workers, client=client, name="simulate")
        finally:
            if bar is not None:
                bar.close()
            store.write_tables()  # also after Ctrl-C: the table matches the results on disk
        summary.rates = hold_rates(store)
        write_text_atomic(store.root / SIM_SUMMARY_CSV, rates_csv(summary.rates))
    finally:
        store.unlock()
        if client is not None:
            client.close()
    summary.seconds = time.perf_counter() - t0
    return summary


def _read_grasps(store: ResultStore, finished: Mapping[str, Any]) -> list[SimTask]:
    """One task per grasp of the finished jobs, in table order, checked for the hold test.

    Each is its grasp file (or, when the folder lacks it, the job file's copy, which
    :meth:`ResultStore.prepare` writes back).

    Raises:
        DocumentError: naming the grasp file that does not load or lacks a hand, q, an object or mu.
    """
    from ...sim.scene import check_simulable

    tasks = []
    for job in store.jobs:
        result = finished.get(job.job_id)
        for rank, copy in enumerate(result.grasps if result is not None else (), start=1):
            path = store.grasp_path(job.job_id, rank)
            grasp = Grasp.load(path) if path.exists() else copy
            try:
                check_simulable(grasp)
            except InvalidParameter as exc:
                raise DocumentError(path, str(exc)) from None
            tasks.append(SimTask(job.job_id, rank, grasp))
    return tasks


def hold_rates(store: ResultStore) -> list[dict[str, Any]]:
    """The rows of ``sim_summary.csv``, per object and grasp kind, then totals.

    Per object (the manifest's order) and grasp kind (precision, power, then any other, by name),
    then each object over its kinds (``kind`` "all"), each kind over the objects (``object``
    "all"), and everything. ``grasps`` counts the finished grasps, ``tested`` those with a hold
    test; ``held_gravity`` / ``gravity_rate``: held along the job's gravity, of those tested with gravity;
    ``directions_held`` / ``direction_rate``: axis directions held, of 6 x tested; ``held_all_6`` /
    ``all_6_rate``: grasps held in all six. A rate is empty when nothing was tested, else rounded to 4
    decimals; nothing in it depends on timing, so two runs give the same file.
    """
    entries = []  # (object, kind, columns or None)
    for job in store.jobs:
        result = store.results.get(job.job_id)
        for rank, grasp in enumerate(result.grasps if result is not None else (), start=1):
            entries.append((store.names[job.job_id], grasp.kind, store.sims.get((job.job_id, rank))))
    objects = list(dict.fromkeys(e[0] for e in entries))
    order: dict[str | None, int] = {"precision": 0, "power": 1}
    kinds = sorted({e[1] for e in entries}, key=lambda k: (order.get(k, 2), k))
    groups = (
        [(o, k) for o in objects for k in kinds]
        + [(o, "all") for o in objects]
        + [("all", k) for k in kinds]
        + [("all", "all")]
    )
    rows = []
    for obj, kind in groups:
        sel = [c for o, k, c in entries if obj in ("all", o) and kind in ("all", k)]
        if not sel:
            continue
        tested = [c for c in sel if c is not None]
        along = [c["sim_hold_gravity"] for c in tested if "sim_hold_gravity" in c]
        dirs = sum(c["sim_hold_6"] for c in tested)
        all6 = sum(c["sim_hold_6"] == 6 for c in tested)
        rows.append(
            {
                "object": obj,
                "kind": kind,
                "grasps": len(sel),
                "tested": len(tested),
                "held_gravity": sum(along),
                "gravity_rate": _rate(sum(along), len(along)),
                "directions_held": dirs,
                "direction_rate": _rate(dirs, 6 * len(tested)),
                "held_all_6": all6,
                "all_6_rate": _rate(all6, len(tested)),
            }
        )
    return rows


def _rate(n: int, of: int) -> float | str:
    return round(n / of, 4) if of else ""


def rates_csv(rows: Sequence[Mapping[str, Any]]) -> str:
    """``sim_summary.csv``'s text of :func:`hold_rates` rows."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(SUMMARY_COLUMNS), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def rates_table(rows: Sequence[Mapping[str, Any]]) -> str:
    """A readable table of :func:`hold_rates` rows (what ``fivehand simulate DIR`` prints)."""

    def pct(v: float | str) -> str:
        return "-" if v == "" else f"{100 * v:.0f} %"

    lines = [f"{'object':<14} {'kind':<10} {'tested':>9} {'gravity':>8} {'6 dir':>6} {'all 6':>6}"]
    for r in rows:
        lines.append(
            f"{str(r['object'])[:14]:<14} {r['kind']:<10} {r['tested']:>4}/{r['grasps']:<4} "
            f"{pct(r['gravity_rate']):>8} {pct(r['direction_rate']):>6} {pct(r['all_6_rate']):>6}"
        )
    return "\n".join(lines) + "\n"


__all__ = [
    "SUMMARY_COLUMNS",
    "SimSummary",
    "SimTask",
    "hold_rates",
    "rates_csv",
    "rates_table",
    "run_simulations",
    "sim_columns",
    "simulate_task",
]
