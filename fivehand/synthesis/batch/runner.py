"""Run synthesis jobs on local processes or a Dask cluster, writing each result as it finishes.

:func:`run_jobs` checks the results folder (:class:`~fivehand.synthesis.batch.store.ResultStore`)
before any work, skips finished jobs when resuming, then sends the rest to

* local processes: a :class:`concurrent.futures.ProcessPoolExecutor` with
  ``workers`` processes (default ``os.cpu_count()``), one job per task, handed
  out as workers free up; workers ignore SIGINT and, on Linux, die with the
  parent (``PR_SET_PDEATHSIG``), so a Ctrl-C or a kill of the run leaves no
  worker behind. With the default synthesiser and ``fork`` workers, the parent
  first builds each hand of the run (:func:`fivehand.synthesis.synthesize.warm_up`),
  which the workers inherit, rather than each worker building it; or
* a Dask distributed cluster at ``scheduler`` (e.g. ``"tcp://10.0.0.5:8786"``),
  via ``distributed.Client``; its workers need fivehand installed, and are best
  started with one thread each (``dask worker tcp://HOST:8786 --nworkers N
  --nthreads 1``: the synthesiser is CPU-bound Python). Dask is imported only
  then (``pip install fivehand[dask]``).

The same module-level function runs everywhere (``synthesize_fn``, default
:func:`fivehand.synthesis.synthesize.synthesize`), and each result is written
as soon as it comes back, whatever the order. On Ctrl-C the workers are
stopped (running jobs are lost, finished ones kept) and ``KeyboardInterrupt``
propagates. A job that raises is recorded in :attr:`BatchSummary.failed` and
the others go on.
"""

from __future__ import annotations

import os
import signal
import sys
import time
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from ..._util.errors import FivehandError, InvalidParameter, MissingDependency
from ..._util.progress import ProgressBar
from ..job import SynthesisJob, SynthesisResult
from .jobfile import JobList
from .store import ResultStore

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

    import distributed

#: Seconds to wait for a Dask scheduler to answer.
CONNECT_TIMEOUT = 10.0


class SchedulerError(FivehandError):
    """The Dask scheduler cannot be reached."""


@dataclass(kw_only=True)
class RunCounts:
    """The counters of a resumable run of tasks on :func:`run_tasks`, shared by the runs' summaries.

    Attributes:
        skipped: Tasks finished before (resume), not run again.
        done: Tasks finished by this run.
        failed: ``key -> "ErrorType: message"`` of the tasks that raised.
        seconds: Wall time [s].
    """

    skipped: int = 0
    done: int = 0
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    def fail(self, key: str, error: BaseException) -> None:
        """Record that the task ``key`` raised ``error``.

        Args:
            key: The task's key in :attr:`failed`.
            error: What it raised.
        """
        self.failed[key] = f"{type(error).__name__}: {error}"


@dataclass
class BatchSummary(RunCounts):
    """What a batch run did.

    Attributes:
        out_dir: The results folder.
        total: Jobs of the run.
        skipped: Jobs already finished (resume), not run again.
        done: Jobs finished by this run.
        failed: ``job_id -> error`` of the jobs that raised.
        grasps: Grasps in the folder after the run (all finished jobs).
        seconds: Wall time [s].
    """

    out_dir: Path
    total: int
    _: KW_ONLY
    grasps: int = 0


def run_jobs(
    jobs: JobList | Sequence[SynthesisJob],
    out_dir: str | os.PathLike,
    synthesize_fn: Callable[[SynthesisJob], SynthesisResult] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    names: Mapping[str, str] | None = None,
    progress: bool = True,
) -> BatchSummary:
    """Run ``jobs`` and write their results into ``out_dir`` (layout in :mod:`fivehand.synthesis.batch.store`).

    Args:
        jobs: A :class:`JobList` (its object names label the tables) or jobs.
        out_dir: Results folder; created if missing.
        synthesize_fn: Picklable module-level ``job -> SynthesisResult``;
            default :func:`fivehand.synthesis.synthesize.synthesize`.
        workers: Local processes (default ``os.cpu_count()``); not with ``scheduler``.
        scheduler: Address of a Dask scheduler, e.g. ``"tcp://127.0.0.1:8786"``.
        resume: Skip jobs whose result file exists and loads.
        names: ``job_id -> object name`` (taken from ``jobs`` if a JobList).
        progress: Draw a progress bar on stderr.

    Raises:
        InvalidParameter: no jobs, a bad ``workers`` or ``scheduler``.
        OutputError: ``out_dir`` cannot take these jobs (see ResultStore.open).
        FolderInUse: another run is writing ``out_dir`` (an OutputError naming its pid).
        MissingDependency: ``scheduler`` given but dask.distributed is not installed.
        SchedulerError: the scheduler does not answer.
        KeyboardInterrupt: after stopping the workers; finished results are kept.
    """
    t0 = time.perf_counter()
    job_file = None
    if isinstance(jobs, JobList):
        names, job_file = {**jobs.names, **(names or {})}, str(jobs.path)
        jobs = jobs.jobs
    jobs = tuple(jobs)
    if not jobs:
        raise InvalidParameter("jobs", [], "at least one job", hint="the job list is empty")
    for i, job in enumerate(jobs):
        if not isinstance(job, SynthesisJob):
            raise InvalidParameter(f"jobs[{i}]", job, "a fivehand.synthesis.SynthesisJob")
    if len({j.job_id for j in jobs}) != len(jobs):
        raise InvalidParameter("jobs", f"{len(jobs)} jobs", "distinct jobs", hint="some jobs are repeated")
    check_workers(workers, scheduler)
    if synthesize_fn is None:
        from ..synthesize import synthesize

        synthesize_fn = synthesize

    store = ResultStore.open(out_dir, jobs, names, job_file, resume)
    client = _dask_client(scheduler) if scheduler is not None else None  # before anything is written
    try:
        store.lock()  # one run at a time per folder, until this function returns
        finished = store.prepare()
        pending = [j for j in jobs if j.job_id not in finished]
        summary = BatchSummary(store.root, len(jobs), skipped=len(jobs) - len(pending))
        bar = ProgressBar("synthesis", "jobs") if progress else None
        if bar is not None:
            bar.update(summary.skipped, len(jobs))

        def record(job: SynthesisJob, result: object, error: BaseException | None) -> None:
            if error is None and not (isinstance(result, SynthesisResult) and result.job.job_id == job.job_id):
                error = TypeError(f"synthesize returned {type(result).__name__}, not the SynthesisResult of this job")
            if error is not None:
                summary.fail(job.job_id, error)
            else:
                store.add(cast(SynthesisResult, result))  # checked above
                summary.done += 1
            if bar is not None:
                bar.update(1, len(jobs))

        try:
            if pending and client is not None:
                _run_dask(client, synthesize_fn, pending, record)
            elif pending:
                _run_local(synthesize_fn, pending, workers or os.cpu_count() or 1, record)
        except KeyboardInterrupt:
            # Ctrl-C may land between a job file and the tables: rebuild them from disk.
            store.prepare()
            raise
        finally:
            if bar is not None:
                bar.close()
    finally:
        store.unlock()
        if client is not None:
            client.close()
    summary.grasps = sum(len(r.grasps) for r in store.results.values())
    summary.seconds = time.perf_counter() - t0
    return summary


def check_workers(workers: int | None, scheduler: str | None) -> None:
    """Refuse a bad ``workers`` count or ``scheduler`` address, or both at once (InvalidParameter)."""
    if scheduler is not None and workers is not None:
        raise InvalidParameter("workers", workers, "only without a scheduler (the Dask cluster's workers run the jobs)")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InvalidParameter("workers", workers, "an integer >= 1")
    if scheduler is not None and (not isinstance(scheduler, str) or "://" not in scheduler):
        raise InvalidParameter("scheduler", scheduler, "a Dask scheduler address such as tcp://HOST:PORT")


def run_tasks(
    fn: Callable,
    tasks: Sequence,
    record: Record,
    workers: int | None = None,
    client: distributed.Client | None = None,
    name: str = "task",
) -> None:
    """Run ``fn(task)`` for every task on local processes or on a Dask client, recording each result.

    Local processes are ``workers`` (default all cores); the Dask ``client`` comes from
    :func:`dask_client`. It calls ``record(task, result, error)`` in this process as each
    one finishes, in any order. The machinery of :func:`run_jobs` for other work (e.g. a design sweep):
    workers die with this process, and on Ctrl-C they are stopped and ``KeyboardInterrupt`` propagates.
    ``fn`` must be picklable (module level, or a ``functools.partial`` of one); ``name`` prefixes Dask keys.
    """
    if not tasks:
        return
    if client is not None:
        _run_dask(client, fn, tasks, record, key=lambda i, task: f"{name}-{i}")
    else:
        _run_local(fn, tasks, workers or os.cpu_count() or 1, record)


def dask_client(address: str) -> distributed.Client:
    """A ``distributed.Client`` for ``address`` (MissingDependency without dask, SchedulerError when unreachable)."""
    check_workers(None, address)
    return _dask_client(address)


#: ``record(task, result, error)``: the task (a job, or another unit of work), its result or the error.
Record = Callable[[Any, object, "BaseException | None"], None]


def _run_local(fn: Callable, pending: Sequence, workers: int, record: Record) -> None:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from ..synthesize import synthesize, warm_up

    if fn is synthesize and workers > 1 and multiprocessing.get_start_method() == "fork":
        warm_up(pending)  # built once here, inherited by every forked worker instead of built in each
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(pending)), initializer=_worker_init, initargs=(os.getpid(),)
    )
    try:
        futures = {pool.submit(fn, job): job for job in pending}
        for fut in as_completed(futures):
            error = fut.exception()
            record(futures[fut], None if error else fut.result(), error)
    except BaseException:
        _stop_pool(pool)
        raise
    pool.shutdown(wait=True)


def _worker_init(parent_pid: int) -> None:
    """In each local worker: leave Ctrl-C to the parent, and die with it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:  # the parent died before prctl
        os._exit(1)


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and stop the running workers now."""
    for fut in list(getattr(pool, "_pending_work_items", {}).values()):
        fut.future.cancel()
    if hasattr(pool, "terminate_workers"):  # Python >= 3.14
        pool.terminate_workers()
    else:
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def _dask_client(address: str) -> distributed.Client:
    try:
        import distributed
    except ImportError:
        raise MissingDependency("dask.distributed", "dask", "--scheduler (a Dask cluster)") from None
    try:
        return distributed.Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SchedulerError(f"cannot reach the Dask scheduler at {address!r}: {exc}") from None


def _run_dask(
    client: distributed.Client,
    fn: Callable,
    pending: Sequence,
    record: Record,
    key: Callable[[int, Any], str] | None = None,
) -> None:
    import distributed

    token = uuid.uuid4().hex[:8]
    key = key or (lambda i, job: f"synthesize-{job.job_id}")
    futures = {}
    try:
        for i, job in enumerate(pending):
            futures[client.submit(fn, job, key=f"{key(i, job)}-{token}", pure=False)] = job
        for fut in distributed.as_completed(list(futures), loop=client.loop):
            error = fut.exception()
            record(futures[fut], None if error else fut.result(), error)
            fut.release()
    except BaseException:
        client.cancel(list(futures), force=True)
        raise
