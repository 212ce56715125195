"""The sweep: resume bookkeeping, shared packing, then the dispatch loop over a back end."""

from __future__ import annotations

import signal
from collections.abc import Callable
from pathlib import Path
from typing import Any

from liqsim.progress import duration_text
from liqsim.signals import handling_stop_signals
from liqsim.sweep.backend import Backend
from liqsim.sweep.case import CaseJob, analyse_result, available_cores
from liqsim.sweep.dask_backend import DaskBackend
from liqsim.sweep.local_backend import LocalBackend, plan_workers
from liqsim.sweep.results import config_differences, is_complete, result_state
from liqsim.sweep.shared_packing import is_cached, packing_gate, prepare_shared_packing
from liqsim.sweep.spec import Case, Sweep, SweepResult, load_sweep
from liqsim.sweep.summary import SummaryWriter, read_summary, summary_row


def _warn_dropped_rows(sweep: Sweep, by_id: dict[str, Case], say: Callable[[str], None]) -> None:
    """Warn when the existing `summary.csv` lists cases this spec does not name.

    The summary is rewritten for this spec's cases, so such rows leave it; their result files
    stay where they are (another spec sharing the out_dir, or a case removed from this one).
    """
    dropped = [i for i in read_summary(sweep.summary_path) if i not in by_id]
    if dropped:
        shown = ", ".join(dropped[:5]) + (", ..." if len(dropped) > 5 else "")
        say(
            f"warning: {sweep.summary_path} lists {len(dropped)} case(s) this sweep does not "
            f"name ({shown}); the new summary leaves them out, their result files are kept"
        )


def run_sweep(
    path: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
) -> SweepResult:
    """Run every case of a sweep and write `summary.csv`.

    Parameters
    ----------
    path : str or Path
        The sweep spec (docs/sweeps.md).
    workers : int, optional
        Local worker processes (default 1), capped at the available cores; each runs numba
        with ``cores // workers`` threads. Ignored with `scheduler`.
    scheduler : str, optional
        Address of a Dask distributed scheduler to send the cases to instead.
    resume : bool
        Skip cases whose result file has ``completed = 1``; those files are not touched and
        their rows come from the summary stored in them (or a read-only re-analysis).
        Other cases continue from a checkpoint of their spec where the engine offers one.
    progress : callable, optional
        Receives one line per event (packing, case finished).

    Returns
    -------
    SweepResult

    Raises
    ------
    LiqsimError
        A bad sweep spec, an unreachable scheduler. Failing cases are not raised: they are
        rows with ``status = failed`` and their error.
    """
    say = progress or (lambda msg: None)
    sweep = load_sweep(path)
    sweep.out_dir.mkdir(parents=True, exist_ok=True)
    by_id = {c.id: c for c in sweep.cases}
    outcomes: dict[str, dict[str, Any]] = {}
    result = SweepResult(sweep.summary_path, [])
    for case in sweep.cases:
        if case.error is not None:
            outcomes[case.id] = {"status": "failed", "error": case.error}
            say(f"{case.id}: failed: {case.error}")
    if resume:
        for case in sweep.cases:
            if case.id in outcomes or not is_complete(case.result):
                continue
            state = result_state(case.result) or {}
            assert case.spec is not None
            diff = config_differences(state.get("config"), case.spec)
            if diff:
                shown = ", ".join(diff[:5]) + (", ..." if len(diff) > 5 else "")
                say(
                    f"warning: {case.result.name} was made with a different spec ({shown}); "
                    "kept as it is. Delete it to run the case again."
                )
            outcome = analyse_result(case.result, write=False)
            outcomes[case.id] = outcome
            result.skipped.append(case.id)
            say(f"{case.id}: {case.result.name} is complete, skipped")
    todo = [c for c in sweep.cases if c.id not in outcomes]
    _warn_dropped_rows(sweep, by_id, say)
    ready: set[str] = set()
    rows: list[dict[str, str]] = []
    writer = SummaryWriter(sweep.summary_path, sweep.columns)
    try:
        for case in sweep.cases:
            if case.id in outcomes:
                writer.append(summary_row(sweep, case, outcomes[case.id]))
        if todo:
            failed_early: dict[str, str] = {}
            shared = prepare_shared_packing(todo, say, failed_early)
            ready = {shared} if shared else set()
            for case_id, msg in failed_early.items():
                outcomes[case_id] = {"status": "failed", "error": msg}
                say(f"{case_id}: failed: {msg}")
                writer.append(summary_row(sweep, by_id[case_id], outcomes[case_id]))
            todo = [c for c in todo if c.id not in outcomes]
        if todo:
            _dispatch(sweep, todo, ready, workers, scheduler, say, outcomes, writer, result, resume)
        rows = [summary_row(sweep, c, outcomes[c.id]) for c in sweep.cases if c.id in outcomes]
        writer.finish(rows)
    finally:
        writer.close()
    result.rows = rows
    result.failed = [c.id for c in sweep.cases if outcomes[c.id].get("status") != "ok"]
    return result


def _dispatch(
    sweep: Sweep,
    todo: list[Case],
    ready: set[str],
    workers: int | None,
    scheduler: str | None,
    say: Callable[[str], None],
    outcomes: dict[str, dict[str, Any]],
    writer: SummaryWriter,
    result: SweepResult,
    resume: bool,
) -> None:
    """Run `todo` on a back end; a case whose packing is not cached yet runs alone until it
    has prepared that packing (the others with the same packing then reuse it)."""
    backend = make_backend(workers, scheduler, len(todo), say)
    say(f"running {len(todo)} case(s) on {backend.description}")
    pending = list(todo)
    preparing: set[str] = set()
    running: dict[Any, Case] = {}
    stopped = False
    # SIGINT/SIGTERM raise KeyboardInterrupt here, also when the shell started the sweep in
    # the background with SIGINT ignored (restored afterwards)
    with handling_stop_signals(signal.default_int_handler):
        try:
            _loop(sweep, backend, pending, running, ready, preparing, resume, say, outcomes,
                  writer, result)  # fmt: skip
        except KeyboardInterrupt:
            stopped = True
        finally:
            # cases not started are dropped; running ones finish, or checkpoint and return
            # "interrupted" when their workers got the signal too
            backend.close(list(running))
        if stopped:
            for fut, case in running.items():
                outcome = _outcome(fut, "interrupted")
                outcomes[case.id] = outcome
                writer.append(summary_row(sweep, case, outcome))
                result.ran.append(case.id)
                say(f"{case.id}: {outcome.get('status')}: {outcome.get('error') or ''}")
            say(
                f"sweep stopped: {len(pending)} case(s) not started; --resume continues the "
                "interrupted ones from their checkpoints"
            )
            raise KeyboardInterrupt


def _outcome(fut: Any, lost: str) -> dict[str, Any]:
    """A finished future's outcome dict, or a failed one when its worker returned none."""
    try:
        return fut.result()
    except Exception as exc:  # the worker died (killed, out of memory, cancelled, ...)
        return {"status": "failed", "error": f"{lost}: {exc!r}"}


def _loop(
    sweep: Sweep,
    backend: Backend,
    pending: list[Case],
    running: dict[Any, Case],
    ready: set[str],
    preparing: set[str],
    resume: bool,
    say: Callable[[str], None],
    outcomes: dict[str, dict[str, Any]],
    writer: SummaryWriter,
    result: SweepResult,
) -> None:
    """Submit cases as capacity allows and collect them as they finish, until none is left."""
    total, finished = len(pending), 0
    ok_seconds: list[float] = []
    while pending or running:
        for case in list(pending):
            if len(running) >= backend.capacity:
                break
            assert case.spec is not None
            key = packing_gate(case.spec)
            if key is not None and key not in ready:
                if key in preparing:
                    continue  # another case is preparing this packing
                if is_cached(key):
                    ready.add(key)
                else:
                    preparing.add(key)
            job = CaseJob(
                case.id, case.spec.model_dump(mode="json"), str(case.result), resume=resume
            )
            running[backend.submit(job)] = case
            pending.remove(case)
        for fut in backend.wait(list(running)):
            case = running.pop(fut)
            outcome = _outcome(fut, "worker lost")
            key = packing_gate(case.spec) if case.spec is not None else None
            if key is not None:
                ready.add(key)
                preparing.discard(key)
            outcomes[case.id] = outcome
            writer.append(summary_row(sweep, case, outcome))
            result.ran.append(case.id)
            finished += 1
            msg = outcome.get("error") or ""
            wall = outcome.get("case_seconds")
            took = f" in {duration_text(wall)}" if isinstance(wall, float) else ""
            if isinstance(wall, float) and outcome.get("status") == "ok":
                ok_seconds.append(wall)
            say(
                f"[{finished}/{total}] {case.id}: {outcome.get('status')}{took}"
                + (f": {msg}" if msg else "")
                + eta_text(ok_seconds, total - finished, backend.capacity)
            )


def eta_text(ok_seconds: list[float], remaining: int, capacity: int) -> str:
    """'; N left, ~T at this sitting's mean' for a progress line ('' when nothing is left or
    no case has finished ok yet): the mean wall time of this sitting's finished cases times
    the rounds of `capacity` cases that the remaining ones need."""
    if remaining <= 0 or not ok_seconds:
        return ""
    mean = sum(ok_seconds) / len(ok_seconds)
    rounds = -(-remaining // max(1, capacity))
    return (
        f"; {remaining} left, ~{duration_text(mean * rounds)} at this sitting's "
        f"{duration_text(mean)} a case"
    )


def make_backend(
    workers: int | None, scheduler: str | None, n_cases: int, say: Callable[[str], None]
) -> Backend:
    """The Dask back end for a scheduler address, else local processes.

    Parameters
    ----------
    workers : int or None
        Local processes wanted (capped at the cores and the cases).
    scheduler : str or None
        A dask.distributed scheduler address (tcp://host:8786, a LocalCluster's, ...).
    n_cases : int
        Cases to run.
    say : callable
        Progress lines.
    """
    from liqsim.preparation import cache_dir

    cache_root = str(cache_dir().parent)
    if scheduler:
        return DaskBackend(scheduler, cache_root)
    n, threads = plan_workers(workers, n_cases)
    if workers and workers > n:
        say(f"using {n} worker(s): {available_cores()} core(s), {n_cases} case(s) to run")
    return LocalBackend(n, threads, cache_root)
