"""The job runner's public names under their former package.

The runner is :mod:`fivehand.synthesis.batch` (job files, the results folder, local or Dask workers).
"""

from ..synthesis.batch import JobFileError, JobList, expand_jobs, load_job_file

__all__ = ["JobFileError", "JobList", "expand_jobs", "load_job_file"]
