"""The progress display of a run: a live bar on a terminal, else a log line now and then."""

from __future__ import annotations

import math
import sys
import time as wallclock


def stderr_line(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def duration_text(seconds: float) -> str:
    """A wall-time span for a log line: seconds below 2 min, minutes below 2 h, else hours."""
    if not math.isfinite(seconds):
        return "?"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.2f} h"


class Progress:
    """Simulated time, wall time, ETA and steps/s: a live bar on a terminal, else log lines.

    With a `label` (a sweep case's id) it always writes log lines, prefixed with the label,
    every `log_every` wall seconds: sweep workers share the sweep's stderr, where several
    live bars would overwrite one another.
    """

    LOG_EVERY = 30.0  # wall seconds between log lines when not on a terminal

    def __init__(
        self,
        total_steps: int,
        dt: float,
        quiet: bool = False,
        label: str | None = None,
        log_every: float | None = None,
    ):
        self.total = max(1, total_steps)
        self.dt = dt
        self.quiet = quiet
        self.label = label
        self.log_every = self.LOG_EVERY if log_every is None else float(log_every)
        self.done = 0
        self._done0 = 0  # steps done before this process (a resumed run)
        self.t0 = wallclock.perf_counter()
        self._last_log = self.t0
        self.bar = None
        if not quiet and label is None and sys.stderr.isatty():
            from rich.progress import (
                BarColumn,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )
            from rich.progress import Progress as RichProgress

            self.bar = RichProgress(
                TextColumn("t = {task.fields[sim]:.3f} s"),
                BarColumn(),
                TextColumn("{task.percentage:>5.1f}%"),
                TimeElapsedColumn(),
                TextColumn("ETA"),
                TimeRemainingColumn(),
                TextColumn("{task.fields[rate]:.3g} steps/s"),
                transient=False,
            )
            self.task = self.bar.add_task("run", total=self.total, sim=0.0, rate=0.0)
            self.bar.start()

    def resume_from(self, done: int) -> None:
        """Continue counting from `done` steps; the rate counts this process's steps only."""
        self.done = self._done0 = done
        if self.bar is not None:
            self.bar.update(self.task, completed=done)

    def update(self, steps: int, t: float, skipped: bool = False) -> None:
        self.done += steps
        now = wallclock.perf_counter()
        elapsed = now - self.t0
        rate = (self.done - self._done0) / elapsed if elapsed > 0 else 0.0
        if self.bar is not None:
            self.bar.update(self.task, completed=self.done, sim=t, rate=rate)
        elif not self.quiet and now - self._last_log >= self.log_every:
            self._last_log = now
            eta = (self.total - self.done) / rate if rate > 0 else math.inf
            prefix = f"{self.label}: " if self.label else ""
            stderr_line(
                f"{prefix}t = {t:.3f} s  {100 * self.done / self.total:5.1f}%  wall "
                f"{duration_text(elapsed)}  ETA {duration_text(eta)}  {rate:.3g} steps/s"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
