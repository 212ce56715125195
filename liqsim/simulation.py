"""The simulation: owns the clock, the shaking schedule and the loop over it.

The model knows physics and one advance; everything keyed to time (samples, checks,
progress, stop conditions, checkpoints) runs here as named callbacks (docs/architecture.md).
Checkpoints and signal handling are in `liqsim.checkpointing`, stop conditions in
`liqsim.stops`, the progress display in `liqsim.progress`.
"""

from __future__ import annotations

import logging
import math
import time as wallclock
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
import scipy

from liqsim import __version__
from liqsim.checkpointing import (
    NOT_BIT_EXACT_SOLVERS,
    RESUME_MAY_DIFFER,
    CheckpointMixin,
    Interrupted,
    record_digests,
    result_is_complete,
    resumable_checkpoint,
    spec_differences,
)
from liqsim.config.derived import derive
from liqsim.config.loading import record_motions, spec_to_yaml
from liqsim.config.schema import RestEvent, RunSpec, ShakeEvent
from liqsim.errors import LiqsimError
from liqsim.grains.state import GrainState
from liqsim.model import Model
from liqsim.output.checkpoint import checkpoint_path
from liqsim.output.netcdf import ResultWriter
from liqsim.output.packing_io import NOT_RECORDED, packing_revision
from liqsim.preparation import fill_fluid, load_or_prepare
from liqsim.progress import Progress, stderr_line
from liqsim.provenance import source_revision
from liqsim.scales import GRAVITY
from liqsim.stops import FrontStop, StopEvent, check_instability

__all__ = [
    "NOT_BIT_EXACT_SOLVERS",
    "RESUME_MAY_DIFFER",
    "Callback",
    "FrontStop",
    "Interrupted",
    "Simulation",
    "StopEvent",
    "result_is_complete",
    "resumable_checkpoint",
    "run",
    "shaking_measures",
    "spec_differences",
]

log = logging.getLogger(__name__)

# an event with `until` and no `duration` stops after this long at the latest (s)
UNTIL_TIME_LIMIT = 100.0
# samples buffered before they are appended to the result file's working copy
FLUSH_SAMPLES = 50
# wall seconds between a sweep case's progress lines (`progress_label`)
SWEEP_LOG_EVERY = 300.0


@dataclass
class Callback:
    """A function of the simulation run on a schedule: every sample or every `wall` seconds."""

    name: str
    func: Callable[[Simulation], None]
    wall: float | None = None
    _last: float = field(default=0.0, repr=False)


class Simulation(CheckpointMixin):
    """One run of a spec: packing, model, schedule, result file, checkpoints.

    Parameters
    ----------
    spec : RunSpec
        The resolved run spec.
    out_path : path, optional
        Result file; default ``spec.output.path``. Its checkpoint is ``<stem>.ckpt.h5``.
    quiet : bool
        No progress display and no log lines (except a `progress_label`'s progress lines).
    resume : bool
        Continue from the checkpoint beside the result file instead of starting over.
    progress_label : str, optional
        Log progress lines prefixed with this label every `SWEEP_LOG_EVERY` wall seconds,
        even when `quiet` (a sweep case: its id).
    """

    def __init__(
        self,
        spec: RunSpec,
        out_path: str | Path | None = None,
        quiet: bool = False,
        resume: bool = False,
        progress_label: str | None = None,
        threads_may_change: bool = False,
    ):
        self.spec = spec
        self.out_path = Path(out_path or spec.output.path)
        self.checkpoint_path = checkpoint_path(self.out_path)
        self.quiet = quiet
        self.resume = resume
        self.progress_label = progress_label
        # resume on this call's threads when the checkpoint ran on more (not bit for bit)
        self.threads_may_change = threads_may_change
        self._loop_threads: int | None = None  # set by run() for such a resume
        self.callbacks: list[Callback] = []
        self.say: Callable[[str], None] = (lambda m: None) if quiet else stderr_line
        self.n_checkpoints = 0
        self._signal: int | None = None
        self._hard_stop = False
        self._in_checkpoint = False

    # --- set-up --------------------------------------------------------------------------
    def setup(self, initial: GrainState | None = None, packing_path: str = "") -> None:
        """Build the model and the derived numbers from the packing.

        Parameters
        ----------
        initial : GrainState, optional
            The packing to start from (a resume: the one stored in the checkpoint), with
            its origin `packing_path`; default: `layer.packing` or the packing cache.
        """
        spec = self.spec
        if initial is None:
            state, info, self.packing_path = load_or_prepare(spec, self.say)
            packing_rev = packing_revision(self.packing_path)
        else:  # a resume: the checkpoint's result attributes replace these
            state, self.packing_path, info = initial, packing_path, {}
            packing_rev = NOT_RECORDED
        # the packing as it was before the model moved it: a resume rebuilds from it
        self.initial_state = {
            k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in state.to_dict().items()
        }
        fingerprint = state.fingerprint()  # before the model (and the fill) move the grains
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
            "source_revision": source_revision(),
            "numba_version": numba.__version__,
            "numpy_version": np.__version__,
            "scipy_version": scipy.__version__,
            "config": spec_to_yaml(spec),
            "name": spec.name,
            # the fidelity preset; the knobs it resolved to are in `config`
            "fidelity": spec.fidelity,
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
            # the code that prepared that packing (a cached one may predate this run's code)
            "packing_source_revision": packing_rev,
            # which packing, bit for bit (a seed's packing differs between hosts and codes)
            "packing_fingerprint": fingerprint,
            # NaN for a packing file made before the preparation recorded it
            "prep_gamma_max": float(info.get("prep_gamma_max", math.nan)),
            "threads": numba.get_num_threads(),
            "wall_seconds": 0.0,
        }
        self._times: list[float] = []
        self._rows: list[dict] = []
        self.n_samples = 0  # recorded so far, buffered ones included
        self.surface0 = self.layer_height
        self._first = first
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
        self.n_samples += 1
        if len(self._rows) >= FLUSH_SAMPLES:
            self.flush()

    def flush(self) -> None:
        self.writer.append(self._times, self._rows)
        self._times, self._rows = [], []

    # --- checkpoints ---------------------------------------------------------------------
    # --- the loop --------------------------------------------------------------------------
    def run(self) -> Path:
        """Run (or resume) the whole schedule; returns the result path.

        `completed = 1` only at the very end; the checkpoint is removed then.
        """
        spec = self.spec
        # inputs are read before anything is written
        records = record_motions(spec)
        self.record_digests = record_digests(records)
        ckpt = None
        threads_before = numba.get_num_threads()
        if self.resume:
            if result_is_complete(spec, self.out_path):
                # a finished run killed before it removed its checkpoint leaves one behind
                self.checkpoint_path.unlink(missing_ok=True)
                self.say(f"{self.out_path} is already complete; nothing to resume")
                return self.out_path
            ckpt = self._read_resumable(records)
            threads = int(ckpt["threads"])
            # never more threads in the time loop than the caller allows (a sweep worker's
            # share of the cores): more would oversubscribe the machine and stall at every
            # barrier. The set-up is rebuilt on the checkpoint's count all the same (its
            # relaxation sums by thread count, and _restore checks it bit for bit).
            allowed = threads_before
            if threads > allowed and not self.threads_may_change:
                raise LiqsimError(
                    f"Cannot resume from `{self.checkpoint_path}` bit for bit: it ran on "
                    f"{threads} threads, this process allows {allowed} "
                    f"(set NUMBA_NUM_THREADS={threads})."
                )
            if threads > numba.config.NUMBA_NUM_THREADS:
                raise LiqsimError(
                    f"Cannot resume from `{self.checkpoint_path}`: it ran on {threads} "
                    f"threads, and its set-up can only be rebuilt on as many; this process "
                    f"has {numba.config.NUMBA_NUM_THREADS} (set NUMBA_NUM_THREADS={threads}, "
                    "or run the sweep with fewer workers)."
                )
            numba.set_num_threads(threads)
            if threads > allowed:
                self._loop_threads = allowed
                note = (
                    f"resuming on {allowed} thread(s), not the checkpoint's {threads}: the "
                    "summation order changes, so the run is not bit for bit an unbroken one"
                )
                # a sweep case runs quiet but labelled: its log lines reach the sweep's stderr
                if self.progress_label is not None:
                    stderr_line(f"{self.progress_label}: {note}")
                else:
                    self.say(note)
        try:
            return self._run(records, ckpt)
        finally:
            numba.set_num_threads(threads_before)

    def _run(self, records: list, ckpt: dict | None) -> Path:
        spec = self.spec
        if ckpt is None:
            self.setup()
        else:
            self.setup(GrainState.from_dict(ckpt["initial"]), ckpt["packing_path"])
        if ckpt is None:
            self._start_fresh()
        else:
            self._remove_temporaries()
        model = self.model
        n_int = max(1, int(round(spec.output.interval / model.dt)))
        plan = [
            _event_steps(ev, model.dt, rec) for ev, rec in zip(spec.shaking, records, strict=True)
        ]
        self._event_attrs(records)
        labelled = self.progress_label is not None
        self.progress = Progress(
            sum(plan),
            model.dt,
            quiet=self.quiet and not labelled,
            label=self.progress_label,
            log_every=SWEEP_LOG_EVERY if labelled else None,
        )
        self._wall_start = wallclock.perf_counter()
        self._wall_before = 0.0
        if ckpt is not None:
            loop_threads = self._loop_threads or numba.get_num_threads()
            self._restore(ckpt, loop_threads)
            # the set-up was rebuilt on the checkpoint's count; the loop runs on the allowed
            numba.set_num_threads(loop_threads)
        else:
            self.writer = ResultWriter(self.out_path, self.z, self.sigma0, self.attrs)
            self._record(self._first)
            self.event_index, self.event_done, self.event_started = 0, 0, False
            self.front_stop = None
        del self._first
        self.checkpointer = Callback(
            "checkpoint", Simulation.checkpoint, wall=spec.output.checkpoint_interval
        )
        for cb in [*self.callbacks, self.checkpointer]:
            cb._last = wallclock.perf_counter()
        ok = False
        try:
            with self._signal_handlers():
                if ckpt is None:
                    self.checkpoint()  # the result file and a checkpoint exist from t = 0
                self._loop(records, plan, n_int)
            ok = True
        except Interrupted:
            self.writer.discard()  # identical to the file just published
            raise
        except LiqsimError:
            # a deterministic failure (instability, bad input met late): publish the samples
            # up to it for diagnosis; resuming would only fail again
            self.flush()
            self.writer.close(completed=False, attrs=self._final_attrs())
            self.checkpoint_path.unlink(missing_ok=True)
            raise
        except BaseException:
            # a hard stop or a bug: keep the last checkpoint and its published result
            self.writer.discard()
            raise
        finally:
            self.progress.close()
        self.flush()
        self.writer.close(completed=ok, attrs=self._final_attrs())
        self.checkpoint_path.unlink(missing_ok=True)
        wall = self._wall_seconds()
        self.say(f"wrote {self.out_path} ({model.steps_done} steps, {wall:.1f} s wall)")
        return self.out_path

    def _final_attrs(self) -> dict:
        return {
            **self.event_measures,
            "event_start": self.event_start,
            "event_end": self.event_end,
            **self._progress_attrs(),
        }

    def _loop(self, records: list, plan: list[int], n_int: int) -> None:
        """The schedule from the current position (event index, steps done in it)."""
        spec, model = self.spec, self.model
        while self.event_index < len(spec.shaking):
            idx = self.event_index
            ev, rec, n_steps = spec.shaking[idx], records[idx], plan[idx]
            if not self.event_started:
                model.set_event(ev, None if rec is None else (rec.t, rec.displacement))
                self.event_start[idx] = model.t
                until = getattr(ev, "until", None)
                if until is not None and until.front_height is not None:
                    self.front_stop = FrontStop(until.front_height)
                self.event_started, self.event_done = True, 0
            callbacks = list(self.callbacks)
            if self.front_stop is not None:
                callbacks.append(Callback("until_front", self.front_stop))
            callbacks.append(self.checkpointer)
            try:
                while self.event_done < n_steps:
                    k = min(n_int, n_steps - self.event_done)
                    model.advance(k)
                    self.event_done += k
                    self._record(model.sample(self.bin_height, self.n_bins))
                    self.progress.update(k, model.t)
                    for cb in callbacks:
                        if cb.wall is None:
                            cb.func(self)
                        elif wallclock.perf_counter() - cb._last >= cb.wall:
                            cb._last = wallclock.perf_counter()
                            cb.func(self)
                    if self._signal is not None:
                        self._stop_for_signal()
            except StopEvent as stop:
                self.say(f"event {idx} stopped at t = {model.t:.4g} s: {stop}")
                self.progress.update(n_steps - self.event_done, model.t, skipped=True)
            self.event_end[idx] = model.t
            self.event_index += 1
            self.event_started, self.event_done, self.front_stop = False, 0, None
            # a stop requested in the sample whose callbacks ended the event (StopEvent skips
            # the check above): checkpoint at this event boundary, not one sample later; the
            # event bookkeeping changed since any checkpoint of this sample, so write it anew
            if self._signal is not None:
                self._stop_for_signal(always=True)

    def _stop_for_signal(self, always: bool = False) -> None:
        """Checkpoint (unless this sample's checkpoint is written) and raise `Interrupted`."""
        if always or self._checkpointed_at != self.n_samples:
            self.checkpoint()
        raise Interrupted(self._signal, self.model.t, self.checkpoint_path, self.out_path)


def _event_steps(ev: ShakeEvent | RestEvent, dt: float, record=None) -> int:
    if isinstance(ev, RestEvent):
        return int(round(ev.rest / dt))
    if ev.waveform == "record":
        length = float(record.t[-1])
        duration = min(ev.duration, length) if ev.duration is not None else length
    else:
        duration = ev.duration if ev.duration is not None else UNTIL_TIME_LIMIT
    return int(round(duration / dt))


def shaking_measures(ev: ShakeEvent | RestEvent, density: float, record=None) -> dict:
    """PGV, PGA, energy density e = ρ_s PGV²/4 and seismic power Sp = e f (docs/physics.md §4)."""
    if isinstance(ev, RestEvent):
        return {"pgv": 0.0, "pga": 0.0, "energy_density": 0.0, "seismic_power": 0.0}
    if ev.waveform == "record":
        pgv, pga = record.pgv, record.pga  # liqsim.records.GroundMotion
        return {"pgv": pgv, "pga": pga, "energy_density": density * pgv**2 / 4,
                "seismic_power": math.nan}  # fmt: skip
    omega = 2 * math.pi * ev.frequency
    pgv = ev.amplitude * omega
    e = density * pgv**2 / 4
    return {"pgv": pgv, "pga": ev.amplitude * omega**2, "energy_density": e,
            "seismic_power": e * ev.frequency}  # fmt: skip


def run(
    spec: RunSpec,
    out_path: str | Path | None = None,
    quiet: bool = False,
    resume: bool = False,
    progress_label: str | None = None,
    threads_may_change: bool = False,
) -> Path:
    """Run `spec` and write its result file; returns the path.

    Parameters
    ----------
    spec : RunSpec
        Resolved run spec (see `liqsim.config.load_spec`).
    out_path : path, optional
        Result file (default ``spec.output.path``).
    quiet : bool
        Suppress progress output (a `progress_label` keeps its progress lines).
    resume : bool
        Continue from the checkpoint beside the result file (``<stem>.ckpt.h5``).
    progress_label : str, optional
        Log progress lines with this prefix every `SWEEP_LOG_EVERY` s, even when `quiet`.
    threads_may_change : bool
        With `resume`, a checkpoint written on more threads than this call may use
        (``numba.get_num_threads()``) resumes on this call's threads instead of raising: the
        run is then not bit for bit an unbroken one, and the result file's
        ``threads_history`` says so. A checkpoint on fewer threads resumes on its own count.

    Raises
    ------
    Interrupted
        On SIGINT/SIGTERM, after writing a checkpoint (a KeyboardInterrupt).
    LiqsimError
        For bad input, an unstable run, or a checkpoint that does not fit the spec.
    """
    return Simulation(
        spec,
        out_path,
        quiet,
        resume=resume,
        progress_label=progress_label,
        threads_may_change=threads_may_change,
    ).run()
