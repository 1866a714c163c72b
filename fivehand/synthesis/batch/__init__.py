"""Batch grasp synthesis: job files, a results folder and a runner (local processes or Dask).

- :mod:`.jobfile` - read, validate and expand a job file into ``SynthesisJob`` records;
- :mod:`.store` - the results folder (one JSON per job and per grasp, ``results.csv``);
- :mod:`.runner` - run the jobs on local processes or a Dask cluster, resumably;
- :mod:`.simulate` - the MuJoCo hold test of every grasp of a results folder, on the same runner
  (``fivehand simulate DIR``).
"""

from .jobfile import JobFileError, JobList, expand_jobs, load_job_file

__all__ = ["JobFileError", "JobList", "expand_jobs", "load_job_file"]
