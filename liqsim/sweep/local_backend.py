"""Local back end: cases on a pool of spawned processes on this machine."""

from __future__ import annotations

import os

from liqsim.sweep.backend import Backend
from liqsim.sweep.case import CaseJob, available_cores, limit_threads, run_case


def _init_worker(threads: int, cache_root: str | None) -> None:
    """ProcessPoolExecutor initializer: thread cap before numba loads, shared packing cache."""
    limit_threads(threads)
    if cache_root:
        os.environ["LIQSIM_CACHE"] = cache_root


def plan_workers(workers: int | None, n_cases: int, cores: int | None = None) -> tuple[int, int]:
    """(processes, numba threads per process) with processes x threads <= cores.

    Parameters
    ----------
    workers : int or None
        Requested processes (None: 1).
    n_cases : int
        Cases to run (no more processes than cases).
    cores : int, optional
        Available cores (default `available_cores()`).

    Returns
    -------
    tuple of int
    """
    cores = cores or available_cores()
    n = max(1, min(workers or 1, cores, max(1, n_cases)))
    return n, max(1, cores // n)


class LocalBackend(Backend):
    """Cases on local processes (spawn), each capped at `threads` numba threads."""

    def __init__(self, workers: int, threads: int, cache_root: str):
        self.capacity = workers
        self.threads = threads
        self.cache_root = cache_root
        self.pool = self._new_pool()
        self.description = f"{workers} local worker(s) x {threads} thread(s)"

    def _new_pool(self):
        from concurrent.futures import ProcessPoolExecutor
        from multiprocessing import get_context

        return ProcessPoolExecutor(
            max_workers=self.capacity,
            mp_context=get_context("spawn"),
            initializer=_init_worker,
            initargs=(self.threads, self.cache_root),
        )

    def submit(self, job: CaseJob):
        """Queue one case; its numba threads are this back end's share of the cores."""
        from concurrent.futures.process import BrokenProcessPool

        job.threads = self.threads
        try:
            return self.pool.submit(run_case, job)
        except BrokenProcessPool:  # a worker died; its cases are failed rows, carry on
            self.pool.shutdown(wait=False, cancel_futures=True)
            self.pool = self._new_pool()
            return self.pool.submit(run_case, job)

    def wait(self, futures: list) -> set:
        from concurrent.futures import FIRST_COMPLETED, wait

        done, _ = wait(futures, return_when=FIRST_COMPLETED)
        return done

    def close(self, running: list) -> None:
        """Stop: cases not started are cancelled, running ones finish (or checkpoint)."""
        self.pool.shutdown(wait=True, cancel_futures=True)
