"""Run a design sweep, resumably, on local processes or a Dask cluster.

:func:`run_design` checks the results folder (:class:`.store.DesignStore`,
and its ``synthesis/`` sub-folder, a :class:`fivehand.synthesis.batch.store.ResultStore`)
before any work, then sends every unfinished task to the batch runner's
machinery (:func:`fivehand.synthesis.batch.runner.run_tasks`: local processes by
default, the Dask cluster at ``scheduler`` when given). Tasks go hand by
hand: a hand's kinematics (:class:`HandTask`), then its synthesis runs, one
per (object, mu, seed), each :func:`.grasp_metrics.design_synthesize` (which
is exactly ``synthesize(job)`` when the sweep switches on no per-grasp
metric). Each result is written atomically as it comes back, and the tables
(``seeds.csv``, ``design.csv``) are rebuilt whenever a hand is complete, so a
kill keeps every finished task and ``resume=True`` runs only the rest. The
figures and ``summary.json`` are written at the end (:mod:`.outputs`).
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import KW_ONLY, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..hand.parameters import HandParameters
from ..synthesis.batch.runner import RunCounts, check_workers, dask_client, run_tasks
from ..synthesis.batch.store import ResultStore
from ..synthesis.job import SynthesisResult
from .grasp_metrics import GraspMetric, design_synthesize
from .kinematic_metrics import KinematicMetrics, kinematic_metrics
from .store import DesignStore
from .sweep import Sweep

if TYPE_CHECKING:
    from ..synthesis.job import SynthesisJob
    from .table import DesignTable


@dataclass(frozen=True)
class HandTask:
    """Measure one hand's kinematics: ``kinematic_metrics(params, grid)``."""

    params: HandParameters
    grid: int


@dataclass
class DesignSummary(RunCounts):
    """What a design run did.

    Attributes:
        out_dir: The results folder.
        hands, runs: Hands and synthesis runs of the sweep.
        skipped: Tasks already finished (resume), not run again.
        done: Tasks finished by this run.
        failed: ``task id -> error`` of the tasks that raised.
        seconds: Wall time [s].
        table: The :class:`.table.DesignTable` of the folder after the run.
    """

    out_dir: Path
    hands: int
    runs: int
    _: KW_ONLY
    table: DesignTable | None = None


def design_task(
    task: HandTask | SynthesisJob, metrics: Sequence[GraspMetric] = (), synthesize_fn: Callable | None = None
) -> KinematicMetrics | SynthesisResult:
    """The work of one task, in a worker: a hand's kinematics or one synthesis run."""
    if isinstance(task, HandTask):
        return kinematic_metrics(task.params, task.grid)
    if synthesize_fn is not None:
        return synthesize_fn(task)
    return design_synthesize(task, metrics)


def run_design(
    sweep: Sweep,
    out_dir: str | os.PathLike,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: bool = True,
    synthesize_fn: Callable | None = None,
    figures: bool = True,
    kinematics: bool = True,
) -> DesignSummary:
    """Run ``sweep`` into ``out_dir`` (layout in :mod:`~fivehand.design.store`) and write its outputs.

    Args:
        sweep: The design sweep to run.
        out_dir: The results folder (created if missing).
        workers: Local processes (default all cores); not with ``scheduler``.
        scheduler: A Dask scheduler address, e.g. ``"tcp://127.0.0.1:8786"``.
        resume: Finish a run of the same sweep in ``out_dir``.
        progress: Draw a progress bar on stderr.
        synthesize_fn: Picklable ``job -> SynthesisResult`` in place of
            :func:`.grasp_metrics.design_synthesize` (tests).
        figures: Also draw the heat maps and the Pareto front.
        kinematics: Measure the hands' kinematics (False: the synthesis runs only;
            ``design.csv`` then stays empty, as the optimiser of a grasp metric needs).

    Raises:
        InvalidParameter: a bad ``workers`` or ``scheduler``.
        OutputError: ``out_dir`` cannot take this sweep (see DesignStore.open).
        MissingDependency, SchedulerError: as :func:`fivehand.synthesis.batch.runner.run_jobs`.
        KeyboardInterrupt: after stopping the workers; finished tasks are kept.
    """
    from .._util.progress import ProgressBar
    from .outputs import write_outputs, write_tables

    t0 = time.perf_counter()
    check_workers(workers, scheduler)
    store = DesignStore.open(out_dir, sweep, resume)
    synth = ResultStore.open(store.synthesis_dir, sweep.jobs, sweep.names, None, resume=True)
    client = dask_client(scheduler) if scheduler is not None else None  # before anything is written
    try:
        done_hands = store.prepare()
        done_runs = synth.prepare()
        by_params = {h.params: h for h in sweep.hands}
        tasks: list = []
        remaining: dict[str, int] = {}
        for hand in sweep.hands:
            jobs = [c[-1] for c in sweep.cells([hand])]
            todo = [j for j in jobs if j.job_id not in done_runs]
            measure = kinematics and hand.hand_id not in done_hands
            if measure:
                tasks.append(HandTask(hand.params, sweep.grid))
            tasks += todo
            remaining[hand.hand_id] = len(todo) + measure
        total = len(sweep.hands) * kinematics + len(sweep.jobs)
        summary = DesignSummary(store.root, len(sweep.hands), len(sweep.jobs), skipped=total - len(tasks))
        bar = ProgressBar("design", "tasks") if progress else None
        if bar is not None:
            bar.update(summary.skipped, total)

        def record(task: HandTask | SynthesisJob, result: Any, error: BaseException | None) -> None:
            hand = by_params[task.params if isinstance(task, HandTask) else task.hand]
            if error is None:
                if isinstance(task, HandTask):
                    ok = isinstance(result, KinematicMetrics) and result.hand == task.params
                else:
                    ok = isinstance(result, SynthesisResult) and result.job.job_id == task.job_id
                if not ok:
                    error = TypeError(f"the task returned {type(result).__name__}, not its result")
            if error is not None:
                key = f"hand {hand.label}" if isinstance(task, HandTask) else f"job {task.job_id}"
                summary.fail(key, error)
            else:
                if isinstance(task, HandTask):
                    store.add(hand, result)
                else:
                    synth.add(result)
                summary.done += 1
            remaining[hand.hand_id] -= 1
            if remaining[hand.hand_id] == 0:
                write_tables(sweep, store, synth)
            if bar is not None:
                bar.update(1, total)

        fn = functools.partial(design_task, metrics=tuple(sweep.grasp_metrics), synthesize_fn=synthesize_fn)
        try:
            run_tasks(fn, tasks, record, workers=workers, client=client, name="design")
        except KeyboardInterrupt:
            synth.prepare()  # Ctrl-C may land between a job file and the tables
            write_tables(sweep, store, synth)
            raise
        finally:
            if bar is not None:
                bar.close()
    finally:
        if client is not None:
            client.close()
    summary.table = write_outputs(sweep, store, synth, figures=figures)
    summary.seconds = time.perf_counter() - t0
    return summary
