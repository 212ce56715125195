"""The simulation: owns the clock, the shaking schedule, stop conditions, output and progress.

The model knows physics and one advance; everything keyed to time (samples, checks,
progress, stop conditions) lives here as named callbacks (ARCHITECTURE.md habit 1).
"""

from __future__ import annotations

import logging
import math
import sys
import time as wallclock
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
import scipy

from liqsim import __version__
from liqsim.config.derived import GRAVITY, derive
from liqsim.config.loading import spec_to_yaml
from liqsim.config.schema import RestEvent, RunSpec, ShakeEvent
from liqsim.errors import InstabilityError
from liqsim.grains.packing import fill_fluid, load_or_prepare
from liqsim.grains.records import load_record
from liqsim.model import Model
from liqsim.output.netcdf import ResultWriter

log = logging.getLogger(__name__)

# an event with `until` and no `duration` stops after this long at the latest (s)
UNTIL_TIME_LIMIT = 100.0
# overlap / radius beyond which the contact law is no longer meaningful: the run stops
OVERLAP_LIMIT = 0.5
# samples buffered before they are appended to the result file
FLUSH_SAMPLES = 50


@dataclass
class Callback:
    """A function of the simulation run on a schedule: every sample or every `wall` seconds."""

    name: str
    func: Callable[[Simulation], None]
    wall: float | None = None
    _last: float = field(default=0.0, repr=False)


class StopEvent(Exception):
    """Raised by a stop-condition callback to end the current schedule event."""


class Simulation:
    """One run of a spec: packing, model, schedule, result file.

    Parameters
    ----------
    spec : RunSpec
        The resolved run spec.
    out_path : path, optional
        Result file; default ``spec.output.path``.
    quiet : bool
        No progress display and no log lines.
    """

    def __init__(self, spec: RunSpec, out_path: str | Path | None = None, quiet: bool = False):
        self.spec = spec
        self.out_path = Path(out_path or spec.output.path)
        self.quiet = quiet
        self.callbacks: list[Callback] = []
        self.say: Callable[[str], None] = (lambda m: None) if quiet else _stderr

    # --- set-up --------------------------------------------------------------------------
    def setup(self) -> None:
        spec = self.spec
        state, info, self.packing_path = load_or_prepare(spec, self.say)
        self.model = Model(spec, state)
        if self.model.mode != "dry":
            fill_fluid(self.model, spec)
        self.d_mean = spec.grains.diameter.mean
        self.bin_height = spec.output.bin_height * self.d_mean
        self.layer_height = self.model.surface_height()
        self.n_bins = int(math.ceil(self.layer_height / self.bin_height)) + 1
        self.z = (np.arange(self.n_bins) + 0.5) * self.bin_height
        first = self.model.sample(self.bin_height, self.n_bins)
        self.phi0 = float(first["mean_porosity"])
        self.derived = derive(
            spec,
            phi0=self.phi0,
            n_grains=state.n_mobile,
            kappa0=getattr(self.model, "kappa0", None),  # dpp: the grid's effective κ0
            alpha=getattr(self.model, "alpha", None),
        )
        rho_f = 0.0 if self.model.mode == "dry" else spec.fluid.density
        buoyant = (1 - self.phi0) * (spec.grains.density - rho_f) * GRAVITY
        self.sigma0 = np.clip(buoyant * (self.layer_height - self.z), 0.0, None)
        self.attrs = {
            "liqsim_version": __version__,
            "numba_version": numba.__version__,
            "numpy_version": np.__version__,
            "scipy_version": scipy.__version__,
            "config": spec_to_yaml(spec),
            "name": spec.name,
            "mode": self.model.mode,
            "phi0": self.phi0,
            "kappa0": self.derived.kappa0,
            "alpha": self.derived.alpha,
            "deborah": self.derived.deborah
            if self.derived.deborah is None
            else (self.derived.deborah * self.layer_height / spec.layer.height),
            "u_terminal": self.derived.u_terminal,
            "layer_height": self.layer_height,
            "water_level": self.model.water_level,
            "dt": self.model.dt,
            "n_grains": state.n_mobile,
            "damping": self.model.gamma,
            "restitution": self.derived.restitution,
            "packing": str(self.packing_path),
            "wall_seconds": 0.0,
        }
        self.writer = ResultWriter(self.out_path, self.z, self.sigma0, self.attrs)
        self._times: list[float] = []
        self._rows: list[dict] = []
        self.surface0 = self.layer_height
        self._record(first)
        self.add_callback(Callback("instability", check_instability))

    def _event_attrs(self, records) -> None:
        """Per-event schedule and shaking measures as array attributes `event_*`."""
        n = len(self.spec.shaking)
        self.event_start = np.full(n, np.nan)
        self.event_end = np.full(n, np.nan)
        rows = [
            shaking_measures(ev, self.spec.grains.density, rec)
            for ev, rec in zip(self.spec.shaking, records, strict=True)
        ]
        self.event_measures = {f"event_{k}": np.array([r[k] for r in rows]) for k in rows[0]}

    def add_callback(self, cb: Callback) -> None:
        self.callbacks.append(cb)

    # --- sampling ------------------------------------------------------------------------
    def _record(self, sample: dict) -> None:
        sample["settlement"] = self.surface0 - sample["surface_height"]
        self.last = sample
        self._times.append(self.model.t)
        self._rows.append(sample)
        if len(self._rows) >= FLUSH_SAMPLES:
            self.flush()

    def flush(self) -> None:
        self.writer.append(self._times, self._rows)
        self._times, self._rows = [], []

    # --- the loop --------------------------------------------------------------------------
    def run(self) -> Path:
        """Run the whole schedule; returns the result path. `completed = 1` only at the end."""
        spec = self.spec
        # inputs are read before anything is written
        records = [
            load_record(ev.file, ev.scale)
            if isinstance(ev, ShakeEvent) and ev.waveform == "record"
            else None
            for ev in spec.shaking
        ]
        self.setup()
        start = wallclock.perf_counter()
        model = self.model
        n_int = max(1, int(round(spec.output.interval / model.dt)))
        plan = [
            _event_steps(ev, model.dt, rec) for ev, rec in zip(spec.shaking, records, strict=True)
        ]
        self._event_attrs(records)
        total_steps = sum(plan)
        self.progress = Progress(total_steps, model.dt, quiet=self.quiet)
        ok = False
        try:
            for idx, (ev, rec, n_steps) in enumerate(zip(spec.shaking, records, plan, strict=True)):
                model.set_event(ev, rec)
                event_callbacks = list(self.callbacks)
                until = getattr(ev, "until", None)
                if until is not None and until.front_height is not None:
                    event_callbacks.append(Callback("until_front", FrontStop(until.front_height)))
                done = 0
                self.event_start[idx] = model.t
                try:
                    while done < n_steps:
                        k = min(n_int, n_steps - done)
                        model.advance(k)
                        done += k
                        self._record(model.sample(self.bin_height, self.n_bins))
                        self.progress.update(k, model.t)
                        for cb in event_callbacks:
                            if cb.wall is None:
                                cb.func(self)
                            elif wallclock.perf_counter() - cb._last >= cb.wall:
                                cb._last = wallclock.perf_counter()
                                cb.func(self)
                except StopEvent as stop:
                    self.say(f"event {idx} stopped at t = {model.t:.4g} s: {stop}")
                    self.progress.update(n_steps - done, model.t, skipped=True)
                self.event_end[idx] = model.t
            ok = True
        finally:
            self.progress.close()
            self.flush()
            wall = wallclock.perf_counter() - start
            self.writer.close(
                completed=ok,
                attrs={
                    **self.event_measures,
                    "event_start": self.event_start,
                    "event_end": self.event_end,
                    "wall_seconds": wall,
                    "steps": model.steps_done,
                    "neighbor_rebuilds": model.n_rebuilds,
                },
            )
        self.say(f"wrote {self.out_path} ({model.steps_done} steps, {wall:.1f} s wall)")
        return self.out_path


def _event_steps(ev: ShakeEvent | RestEvent, dt: float, record=None) -> int:
    if isinstance(ev, RestEvent):
        return int(round(ev.rest / dt))
    if ev.waveform == "record":
        length = float(record[0][-1])
        duration = min(ev.duration, length) if ev.duration is not None else length
    else:
        duration = ev.duration if ev.duration is not None else UNTIL_TIME_LIMIT
    return int(round(duration / dt))


def shaking_measures(ev: ShakeEvent | RestEvent, density: float, record=None) -> dict:
    """PGV, PGA, energy density e = ρ_s PGV²/4 and seismic power Sp = e f (PHYSICS.md §4)."""
    if isinstance(ev, RestEvent):
        return {"pgv": 0.0, "pga": 0.0, "energy_density": 0.0, "seismic_power": 0.0}
    if ev.waveform == "record":
        t, x = record
        v = np.gradient(x, t)
        pgv = float(np.abs(v).max())
        pga = float(np.abs(np.gradient(v, t)).max())
        return {"pgv": pgv, "pga": pga, "energy_density": density * pgv**2 / 4,
                "seismic_power": math.nan}  # fmt: skip
    omega = 2 * math.pi * ev.frequency
    pgv = ev.amplitude * omega
    e = density * pgv**2 / 4
    return {"pgv": pgv, "pga": ev.amplitude * omega**2, "energy_density": e,
            "seismic_power": e * ev.frequency}  # fmt: skip


class FrontStop:
    """`until: {front_height: f}`: stop the event when the front reaches f·H.

    The front is the one `liqsim analyze` detects (`liqsim.analysis.front_height`, causal
    time smoothing), evaluated on the samples of the current event every `every` samples.
    """

    def __init__(self, fraction: float, every: int = 5):
        self.fraction = fraction
        self.every = every
        self.times: list[float] = []
        self.u_sz: list[np.ndarray] = []

    def __call__(self, sim: Simulation) -> None:
        from liqsim.analysis import front_height

        self.times.append(sim.model.t)
        self.u_sz.append(sim.last["u_sz"])
        if len(self.times) % self.every:
            return
        h = front_height(
            np.asarray(self.times), sim.z, np.asarray(self.u_sz), sim.attrs["u_terminal"]
        )
        if np.isfinite(h[-1]) and h[-1] >= self.fraction * sim.layer_height:
            raise StopEvent(f"front reached {h[-1]:.4g} m")


def check_instability(sim: Simulation) -> None:
    """Stop with a clear message when the DEM left its stable range."""
    model = sim.model
    s = sim.last
    bound = math.sqrt(2.0) * sim.derived.t_col
    if not model.finite() or not np.isfinite(s["kinetic_energy"]):
        raise InstabilityError(
            f"The grain state became non-finite at t = {model.t:.6g} s. The time step "
            f"dt = {model.dt:.3g} s is beyond the stable range of the contact law (undamped "
            f"bound ~ sqrt(2) t_col = {bound:.3g} s; recommended dt_factor 0.1 gives "
            f"{0.1 * sim.derived.t_col:.3g} s). Lower `time.dt` or `time.dt_factor`."
        )
    if s["max_overlap"] > OVERLAP_LIMIT:
        raise InstabilityError(
            f"A contact overlap reached {s['max_overlap']:.2f} of a grain radius at "
            f"t = {model.t:.6g} s (limit {OVERLAP_LIMIT}). The time step dt = {model.dt:.3g} s "
            f"is too large for k_n = {model.kn:.3g} N/m (bound ~ sqrt(2) t_col = {bound:.3g} s), "
            "or the contacts are too soft for the load. Lower `time.dt`/`time.dt_factor` or "
            "raise `contact.kn`."
        )


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


class Progress:
    """Simulated time, wall time, ETA and steps/s: a live bar on a terminal, else log lines."""

    LOG_EVERY = 30.0  # wall seconds between log lines when not on a terminal

    def __init__(self, total_steps: int, dt: float, quiet: bool = False):
        self.total = max(1, total_steps)
        self.dt = dt
        self.quiet = quiet
        self.done = 0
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

    def update(self, steps: int, t: float, skipped: bool = False) -> None:
        self.done += steps
        now = wallclock.perf_counter()
        elapsed = now - self.t0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        if self.bar is not None:
            self.bar.update(self.task, completed=self.done, sim=t, rate=rate)
        elif not self.quiet and now - self._last_log >= self.LOG_EVERY:
            self._last_log = now
            eta = (self.total - self.done) / rate if rate > 0 else math.inf
            _stderr(
                f"t = {t:.3f} s  {100 * self.done / self.total:5.1f}%  wall {elapsed:.0f} s  "
                f"ETA {eta:.0f} s  {rate:.3g} steps/s"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def run(spec: RunSpec, out_path: str | Path | None = None, quiet: bool = False) -> Path:
    """Run `spec` and write its result file; returns the path.

    Parameters
    ----------
    spec : RunSpec
        Resolved run spec (see `liqsim.config.load_spec`).
    out_path : path, optional
        Result file (default ``spec.output.path``).
    quiet : bool
        Suppress progress output.
    """
    return Simulation(spec, out_path, quiet).run()
