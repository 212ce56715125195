"""The progress display of a run: a live bar on a terminal, else a log line now and then."""

from __future__ import annotations

import math
import sys
import time as wallclock


def stderr_line(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


class Progress:
    """Simulated time, wall time, ETA and steps/s: a live bar on a terminal, else log lines."""

    LOG_EVERY = 30.0  # wall seconds between log lines when not on a terminal

    def __init__(self, total_steps: int, dt: float, quiet: bool = False):
        self.total = max(1, total_steps)
        self.dt = dt
        self.quiet = quiet
        self.done = 0
        self._done0 = 0  # steps done before this process (a resumed run)
        self.t0 = wallclock.perf_counter()
        self._last_log = self.t0
        self.bar = None
        if not quiet and sys.stderr.isatty():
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
        elif not self.quiet and now - self._last_log >= self.LOG_EVERY:
            self._last_log = now
            eta = (self.total - self.done) / rate if rate > 0 else math.inf
            stderr_line(
                f"t = {t:.3f} s  {100 * self.done / self.total:5.1f}%  wall {elapsed:.0f} s  "
                f"ETA {eta:.0f} s  {rate:.3g} steps/s"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
