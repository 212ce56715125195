"""Dask back end: cases on any dask.distributed cluster (LocalCluster, SSH, dask-jobqueue)."""

from __future__ import annotations

import uuid

from liqsim.errors import LiqsimError
from liqsim.sweep.backend import Backend
from liqsim.sweep.case import CaseJob, available_cores, run_case


class DaskBackend(Backend):
    """Cases on a Dask distributed cluster; numba threads = worker cores / task slots."""

    def __init__(self, address: str, cache_root: str):
        try:
            from distributed import Client
        except ImportError:
            raise LiqsimError(
                "`--scheduler` needs Dask distributed; install it with "
                "`pip install 'liqsim[cluster]'`."
            ) from None
        try:
            self.client = Client(address, timeout="30s")
        except Exception as exc:
            raise LiqsimError(
                f"Invalid value for `--scheduler`: could not connect to {address!r} "
                f"({type(exc).__name__}: {exc}). Give a Dask scheduler address such as "
                "tcp://host:8786."
            ) from None
        self.cache_root = cache_root
        self.threads_by_worker = self._threads_by_worker()
        self.capacity = max(1, sum(self.client.nthreads().values()))
        self.description = f"Dask scheduler {address} ({self.capacity} task slot(s))"

    def _threads_by_worker(self) -> dict[str, int]:
        """numba threads per task on each worker: the host's cores over its task slots."""
        workers = self.client.scheduler_info().get("workers", {})
        cores = self.client.run(available_cores)
        slots: dict[str, int] = {}
        for info in workers.values():
            host = info.get("host", "")
            slots[host] = slots.get(host, 0) + int(info.get("nthreads", 1))
        out = {}
        for addr, info in workers.items():
            n = int(cores.get(addr, 1))
            out[addr] = max(1, n // max(1, slots.get(info.get("host", ""), 1)))
        return out

    def submit(self, job: CaseJob):
        """Queue one case; the worker picks its thread count from `threads_by_worker`."""
        job.threads_by_worker = self.threads_by_worker
        job.cache_root = self.cache_root
        key = f"liqsim-case-{job.id}-{uuid.uuid4().hex[:8]}"
        return self.client.submit(run_case, job, key=key, pure=False)

    def wait(self, futures: list) -> set:
        from distributed import wait

        return set(wait(futures, return_when="FIRST_COMPLETED").done)

    def close(self, running: list) -> None:
        """Stop: cases still queued or running on the cluster are cancelled."""
        if running:
            self.client.cancel(running)
        self.client.close()
