"""One case of a sweep, as a worker process runs it: thread cap, run, analyse.

Everything here is picklable plain data or a module-level function, so that any back end
(local processes, a Dask cluster) can ship it.
"""

from __future__ import annotations

import os
import sys
import time as wallclock
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError
from liqsim.sweep.results import result_state, stored_summary

# --- one case (runs in a worker process) ------------------------------------------------------


@dataclass
class CaseJob:
    """What a worker needs to run one case (picklable: plain data only)."""

    id: str
    spec_data: dict[str, Any]
    result: str
    threads: int | None = None
    threads_by_worker: dict[str, int] | None = None
    cache_root: str | None = None
    resume: bool = False


def available_cores() -> int:
    """Cores this process may run on (CPU affinity where the OS reports it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def limit_threads(threads: int) -> int:
    """Cap numba's threads for work started from the calling thread; returns the cap.

    Before numba is imported the cap goes into ``NUMBA_NUM_THREADS`` (the pool size);
    afterwards `numba.set_num_threads`, which is per calling thread, masks the pool.

    Parameters
    ----------
    threads : int
        Wanted number of threads (at least 1).

    Returns
    -------
    int
        The number of threads numba will use.
    """
    threads = max(1, int(threads))
    if "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = str(threads)
    import numba

    threads = min(threads, numba.config.NUMBA_NUM_THREADS)
    numba.set_num_threads(threads)
    return threads


def _worker_threads(job: CaseJob) -> int:
    if job.threads is not None:
        return job.threads
    if job.threads_by_worker:
        try:
            from distributed import get_worker

            return job.threads_by_worker.get(get_worker().address, 1)
        except (ImportError, ValueError):
            pass
    return 1


def run_case(job: CaseJob) -> dict[str, Any]:
    """Run one case and analyse its result; never raises for a failing case.

    Parameters
    ----------
    job : CaseJob

    Returns
    -------
    dict
        ``status`` (``ok``/``failed``), ``error``, ``wall_seconds`` (the result file's
        time-loop wall time), ``case_seconds`` (the whole case here), ``threads`` and
        ``summary`` (the analysis summary, or None).
    """
    t0 = wallclock.perf_counter()
    out: dict[str, Any] = {"id": job.id, "status": "failed", "error": "", "summary": None}
    threads = None
    try:
        threads = limit_threads(_worker_threads(job))
        if job.cache_root and Path(job.cache_root).is_dir():
            os.environ["LIQSIM_CACHE"] = job.cache_root
        spec = RunSpec.model_validate(job.spec_data)
        if spec.model == "front":
            from liqsim.front import run_front

            path = run_front(spec, job.result)
        else:
            path = _run_dem(spec, Path(job.result), job.resume, job.id)
    except LiqsimError as exc:
        out["error"] = str(exc)
    except KeyboardInterrupt:  # SIGINT/SIGTERM reached the worker: the run checkpointed
        out["error"] = "interrupted"
    except Exception as exc:  # a crash in one case must not stop the sweep
        out["error"] = f"{type(exc).__name__}: {exc}"
    else:
        out.update(analyse_result(path, write=True))
    if out.get("threads") is None:
        out["threads"] = threads
    out["case_seconds"] = wallclock.perf_counter() - t0
    return out


def _run_dem(spec: RunSpec, result: Path, resume: bool, label: str | None = None) -> Path:
    """A DEM case; with `resume`, continue from a checkpoint of this spec if there is one.
    Progress lines, prefixed with `label`, go to the sweep's stderr every few minutes."""
    from liqsim import simulation

    finder = getattr(simulation, "resumable_checkpoint", None)
    again = resume and finder is not None and finder(spec, result) is not None
    # a checkpoint from a layout with more threads per case resumes on this worker's share
    # (limit_threads) instead of oversubscribing the cores
    return simulation.run(
        spec, result, quiet=True, resume=again, progress_label=label, threads_may_change=True
    )


def analyse_result(path: Path, write: bool) -> dict[str, Any]:
    """Summary of a finished result: `analyze_file` (stores it) or read-only (resume)."""
    from liqsim.analysis import analyze_dataset, analyze_file
    from liqsim.analysis.record import open_result

    try:
        if write:
            summary = analyze_file(path)
        else:
            summary = stored_summary(path)
            if summary is None:
                summary = analyze_dataset(open_result(path))
    except LiqsimError as exc:
        out = {"status": "failed", "error": f"analysis failed: {exc}", "summary": None}
    except Exception as exc:
        out = {
            "status": "failed",
            "error": f"analysis failed: {type(exc).__name__}: {exc}",
            "summary": None,
        }
    else:
        out = {"status": "ok", "error": "", "summary": summary}
    state = result_state(path) or {}
    out["wall_seconds"] = state.get("wall_seconds")
    out["threads"] = state.get("threads")
    return out
