"""The simulation: owns the clock, the shaking schedule, stop conditions, output and progress.

The model knows physics and one advance; everything keyed to time (samples, checks,
progress, stop conditions, checkpoints) lives here as named callbacks (docs/architecture.md
habit 1). A run can be interrupted (SIGINT/SIGTERM) and resumed from its checkpoint with
a bit-identical result; docs/reliability.md describes the checkpoint and the file protocol.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import signal
import sys
import threading
import time as wallclock
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numba
import numpy as np
import scipy
import yaml

from liqsim import __version__
from liqsim.config.derived import GRAVITY, derive
from liqsim.config.loading import spec_to_yaml
from liqsim.config.schema import RestEvent, RunSpec, ShakeEvent
from liqsim.errors import InstabilityError, LiqsimError
from liqsim.grains.packing import fill_fluid, load_or_prepare
from liqsim.grains.records import load_record
from liqsim.grains.state import GrainState
from liqsim.model import Model
from liqsim.output.checkpoint import (
    checkpoint_path,
    peek_checkpoint,
    read_checkpoint,
    stale_temporaries,
    write_checkpoint,
)
from liqsim.output.netcdf import ResultWriter, part_path, read_result_head, read_samples

log = logging.getLogger(__name__)

# an event with `until` and no `duration` stops after this long at the latest (s)
UNTIL_TIME_LIMIT = 100.0
# samples buffered before they are appended to the result file's working copy
FLUSH_SAMPLES = 50
# spec keys that may change between an interrupted run and its resumption
RESUME_MAY_DIFFER = ("output.checkpoint_interval",)
# linear solvers with state outside `FluidCoupling.state()` (a lagged preconditioner): a
# resumed dpp run agrees with a straight one to the solver tolerance, not bit for bit
NOT_BIT_EXACT_SOLVERS = ("cg_lagged_lu",)


@dataclass
class Callback:
    """A function of the simulation run on a schedule: every sample or every `wall` seconds."""

    name: str
    func: Callable[[Simulation], None]
    wall: float | None = None
    _last: float = field(default=0.0, repr=False)


class StopEvent(Exception):
    """Raised by a stop-condition callback to end the current schedule event."""


class Interrupted(KeyboardInterrupt):
    """The run stopped on SIGINT or SIGTERM after writing a checkpoint; it can be resumed.

    Attributes
    ----------
    signum : int
        The signal received.
    time : float
        Simulated time of the checkpoint (s).
    checkpoint, result : Path
        The checkpoint and the partial result file (``completed = 0``).
    """

    def __init__(self, signum: int, time: float, checkpoint: Path, result: Path):
        self.signum = signum
        self.time = time
        self.checkpoint = checkpoint
        self.result = result
        self.summary = (
            f"{signal.Signals(signum).name} at t = {time:.6g} s: wrote checkpoint "
            f"`{checkpoint}` and partial result `{result}` (completed = 0)."
        )
        super().__init__(
            f"{self.summary} Continue the run with `liqsim run SPEC --resume` (same spec, "
            "same --set overrides and -o)."
        )


class Simulation:
    """One run of a spec: packing, model, schedule, result file, checkpoints.

    Parameters
    ----------
    spec : RunSpec
        The resolved run spec.
    out_path : path, optional
        Result file; default ``spec.output.path``. Its checkpoint is ``<stem>.ckpt.h5``.
    quiet : bool
        No progress display and no log lines.
    resume : bool
        Continue from the checkpoint beside the result file instead of starting over.
    """

    def __init__(
        self,
        spec: RunSpec,
        out_path: str | Path | None = None,
        quiet: bool = False,
        resume: bool = False,
    ):
        self.spec = spec
        self.out_path = Path(out_path or spec.output.path)
        self.checkpoint_path = checkpoint_path(self.out_path)
        self.quiet = quiet
        self.resume = resume
        self.callbacks: list[Callback] = []
        self.say: Callable[[str], None] = (lambda m: None) if quiet else _stderr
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
            state, _, self.packing_path = load_or_prepare(spec, self.say)
        else:
            state, self.packing_path = initial, packing_path
        # the packing as it was before the model moved it: a resume rebuilds from it
        self.initial_state = {
            k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in state.to_dict().items()
        }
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
    def checkpoint(self) -> None:
        """Publish the samples so far (``completed = 0``), then write the checkpoint.

        Called at a sample boundary only (between kernel calls, after the sample's
        callbacks). The result file is published first: if the process dies between the
        two renames, the result holds more samples than the checkpoint counts, and a
        resume keeps the counted ones.
        """
        self._in_checkpoint = True
        try:
            self.flush()
            self.writer.publish(self._progress_attrs())
            write_checkpoint(self.checkpoint_path, self._checkpoint_tree(), self._ckpt_attrs())
            self.n_checkpoints += 1
            self._checkpointed_at = self.n_samples
        finally:
            self._in_checkpoint = False
        if self._hard_stop:
            raise KeyboardInterrupt

    def _wall_seconds(self) -> float:
        return self._wall_before + (wallclock.perf_counter() - self._wall_start)

    def _progress_attrs(self) -> dict:
        return {
            "wall_seconds": self._wall_seconds(),
            "steps": self.model.steps_done,
            "neighbor_rebuilds": self.model.n_rebuilds,
        }

    def _ckpt_attrs(self) -> dict:
        return {
            "spec": spec_to_yaml(self.spec),
            "liqsim_version": __version__,
            "numba_version": numba.__version__,
            "numpy_version": np.__version__,
            "scipy_version": scipy.__version__,
            "threads": numba.get_num_threads(),
            "samples_written": self.writer.n,
            "last_time": float(self.model.t),
            "wall_seconds": self._wall_seconds(),
            "progress_done": self.progress.done,
            "event_index": self.event_index,
            "event_done": self.event_done,
            "event_started": self.event_started,
            "packing_path": str(self.packing_path),
            "result_attrs": json.dumps(self.attrs, default=_json_default),
            "record_digests": json.dumps(self.record_digests),
        }

    def _checkpoint_tree(self) -> dict:
        return {
            "model": self.model.checkpoint_state(),
            "initial": self.initial_state,
            "schedule": {
                "event_start": self.event_start.copy(),
                "event_end": self.event_end.copy(),
                "front_stop": None if self.front_stop is None else self.front_stop.state(),
            },
            "setup": {
                "z": self.z.copy(),
                "sigma0": self.sigma0.copy(),
                "layer_height": self.layer_height,
                "phi0": self.phi0,
            },
        }

    def _read_resumable(self, records) -> dict:
        """The checkpoint, after checking that it belongs to this spec and its inputs."""
        path = self.checkpoint_path
        ckpt = read_checkpoint(path)
        diff = spec_differences(ckpt["spec"], spec_to_yaml(self.spec))
        if diff:
            shown = ", ".join(f"`{k}`" for k in diff[:8]) + (" ..." if len(diff) > 8 else "")
            raise LiqsimError(
                f"Cannot resume from `{path}`: it belongs to a different spec (differs in "
                f"{shown}). Resume with the spec and --set overrides it was started with, or "
                "start over without --resume."
            )
        saved = json.loads(ckpt["record_digests"])
        for k, (old, new) in enumerate(zip(saved, _record_digests(records), strict=True)):
            if old != new:
                raise LiqsimError(
                    f"Cannot resume from `{path}`: the motion record of `shaking.{k}.file` "
                    f"({self.spec.shaking[k].file}) changed since the run started."
                )
        n = int(ckpt["samples_written"])
        head = read_result_head(self.out_path) if self.out_path.is_file() else None
        if head is None or head["n"] < n or head["completed"]:
            have = "is missing" if head is None else f"holds {head['n']} samples"
            raise LiqsimError(
                f"Cannot resume from `{path}`: the result file `{self.out_path}` {have}, but "
                f"the checkpoint needs its first {n} samples. Start over without --resume."
            )
        return ckpt

    def _restore(self, ckpt: dict) -> None:
        """Put the checkpointed state into the freshly set-up simulation."""
        setup = ckpt["setup"]
        same = (
            np.array_equal(setup["z"], self.z)
            and setup["layer_height"] == self.layer_height
            and setup["phi0"] == self.phi0
        )
        if not same:
            raise LiqsimError(
                f"Cannot resume from `{self.checkpoint_path}`: the set-up rebuilt from it "
                f"differs from the original (layer height {self.layer_height!r} vs "
                f"{setup['layer_height']!r}); was it written by another liqsim version "
                f"({ckpt['liqsim_version']}) or thread count ({ckpt['threads']})?"
            )
        self.model.restore_state(ckpt["model"])
        sched = ckpt["schedule"]
        self.event_start = np.array(sched["event_start"])
        self.event_end = np.array(sched["event_end"])
        self.event_index = int(ckpt["event_index"])
        self.event_done = int(ckpt["event_done"])
        self.event_started = bool(ckpt["event_started"])
        self.front_stop = None
        if sched["front_stop"] is not None:
            self.front_stop = FrontStop.from_state(sched["front_stop"])
        self.attrs = json.loads(ckpt["result_attrs"])
        self._wall_before = float(ckpt["wall_seconds"])
        self.progress.resume_from(int(ckpt["progress_done"]))
        # the result's working copy: the checkpointed samples, taken from the published file
        n = int(ckpt["samples_written"])
        times, block = read_samples(self.out_path, n)
        if n and times[-1] != ckpt["last_time"]:
            raise LiqsimError(
                f"Cannot resume from `{self.checkpoint_path}`: the result file "
                f"`{self.out_path}` does not belong to it (sample {n} is at t = {times[-1]!r} "
                f"s, the checkpoint at {ckpt['last_time']!r} s). Start over without --resume."
            )
        self.writer = ResultWriter(self.out_path, setup["z"], setup["sigma0"], self.attrs)
        self.writer.append_block(times, block)
        self._times, self._rows = [], []
        self.n_samples = self._checkpointed_at = n
        self.say(
            f"resuming {self.out_path} from {self.checkpoint_path}: t = {self.model.t:.6g} s, "
            f"event {self.event_index}, {n} samples"
        )
        fluid = self.spec.fluid
        if self.model.fluid is not None and fluid.linear_solver in NOT_BIT_EXACT_SOLVERS:
            self.say(
                f"note: fluid.linear_solver = {fluid.linear_solver} keeps a lagged "
                "preconditioner that checkpoints do not hold; the resumed run agrees with an "
                "uninterrupted one to the solver tolerance, not bit for bit"
            )

    def _start_fresh(self) -> None:
        """A new run replaces any earlier result and checkpoint at this path."""
        for p in (self.out_path, self.checkpoint_path, part_path(self.out_path)):
            p.unlink(missing_ok=True)
        self._remove_temporaries()

    def _remove_temporaries(self) -> None:
        """Temporary files of killed runs (they never replaced anything)."""
        for p in (self.out_path, self.checkpoint_path):
            for tmp in stale_temporaries(p):
                tmp.unlink(missing_ok=True)

    @contextlib.contextmanager
    def _signal_handlers(self) -> Iterator[None]:
        """SIGINT/SIGTERM: checkpoint at the next sample boundary and stop; twice: stop now."""
        if threading.current_thread() is not threading.main_thread():
            yield  # handlers can only be installed from the main thread (e.g. not in workers)
            return

        def handler(signum: int, frame: Any) -> None:
            if self._signal is None:
                self._signal = signum
                self.say(
                    f"{signal.Signals(signum).name}: writing a checkpoint at the next sample "
                    "(send it again to stop at once, losing the work since the last checkpoint)"
                )
            elif self._in_checkpoint:
                self._hard_stop = True  # let the checkpoint being written finish first
            else:
                raise KeyboardInterrupt

        signals = (signal.SIGINT, signal.SIGTERM)
        previous = {s: signal.getsignal(s) for s in signals}
        for s in signals:
            signal.signal(s, handler)
        try:
            yield
        finally:
            for s, h in previous.items():
                signal.signal(s, h)

    # --- the loop --------------------------------------------------------------------------
    def run(self) -> Path:
        """Run (or resume) the whole schedule; returns the result path.

        `completed = 1` only at the very end; the checkpoint is removed then.
        """
        spec = self.spec
        # inputs are read before anything is written
        records = [
            load_record(ev.file, ev.scale, key=f"shaking.{k}.file")
            if isinstance(ev, ShakeEvent) and ev.waveform == "record"
            else None
            for k, ev in enumerate(spec.shaking)
        ]
        self.record_digests = _record_digests(records)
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
            if threads != numba.get_num_threads():
                if threads > numba.config.NUMBA_NUM_THREADS:
                    raise LiqsimError(
                        f"Cannot resume from `{self.checkpoint_path}` bit for bit: it ran on "
                        f"{threads} threads, this process allows {numba.config.NUMBA_NUM_THREADS}"
                        f" (set NUMBA_NUM_THREADS={threads})."
                    )
                numba.set_num_threads(threads)  # same thread count, same summation order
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
        self.progress = Progress(sum(plan), model.dt, quiet=self.quiet)
        self._wall_start = wallclock.perf_counter()
        self._wall_before = 0.0
        if ckpt is not None:
            self._restore(ckpt)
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
                model.set_event(ev, rec)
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
                        if self._checkpointed_at != self.n_samples:
                            self.checkpoint()
                        raise Interrupted(
                            self._signal, model.t, self.checkpoint_path, self.out_path
                        )
            except StopEvent as stop:
                self.say(f"event {idx} stopped at t = {model.t:.4g} s: {stop}")
                self.progress.update(n_steps - self.event_done, model.t, skipped=True)
            self.event_end[idx] = model.t
            self.event_index += 1
            self.event_started, self.event_done, self.front_stop = False, 0, None


def spec_differences(a_yaml: str, b_yaml: str, ignore: tuple[str, ...] = RESUME_MAY_DIFFER):
    """Dotted keys whose values differ between two resolved specs (YAML), minus `ignore`."""
    out: list[str] = []

    def walk(a: Any, b: Any, key: str) -> None:
        if key in ignore:
            return
        if isinstance(a, dict) and isinstance(b, dict):
            for k in list(a) + [k for k in b if k not in a]:
                walk(a.get(k), b.get(k), f"{key}.{k}" if key else str(k))
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for i, (x, y) in enumerate(zip(a, b, strict=True)):
                walk(x, y, f"{key}.{i}")
        elif a != b and not (_is_nan(a) and _is_nan(b)):
            out.append(key or "(spec)")

    walk(yaml.safe_load(a_yaml), yaml.safe_load(b_yaml), "")
    return out


def _is_nan(v: Any) -> bool:
    return isinstance(v, float) and math.isnan(v)


def result_is_complete(spec: RunSpec, out_path: str | Path) -> bool:
    """Whether `out_path` is a finished result (`completed = 1`) of this spec."""
    p = Path(out_path)
    if not p.is_file():
        return False
    try:
        head = read_result_head(p)
    except LiqsimError:
        return False
    return bool(head["completed"]) and not spec_differences(head["config"], spec_to_yaml(spec))


def resumable_checkpoint(spec: RunSpec, out_path: str | Path) -> Path | None:
    """The checkpoint beside `out_path` if it belongs to this spec (so `--resume` would use it)."""
    p = checkpoint_path(out_path)
    attrs = peek_checkpoint(p) if p.is_file() else None
    if attrs is None or "spec" not in attrs:
        return None
    return None if spec_differences(str(attrs["spec"]), spec_to_yaml(spec)) else p


def _record_digests(records: list) -> list[str | None]:
    out: list[str | None] = []
    for rec in records:
        if rec is None:
            out.append(None)
            continue
        h = hashlib.sha256()
        for a in rec:
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        out.append(h.hexdigest())
    return out


def _json_default(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"not JSON serializable: {type(v)}")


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
    """PGV, PGA, energy density e = ρ_s PGV²/4 and seismic power Sp = e f (docs/physics.md §4)."""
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

    def state(self) -> dict:
        """The history seen so far, for checkpoints."""
        n_bins = self.u_sz[0].shape[0] if self.u_sz else 0
        return {
            "fraction": self.fraction,
            "every": self.every,
            "times": np.asarray(self.times, dtype=float),
            "u_sz": np.asarray(self.u_sz, dtype=float).reshape(len(self.times), n_bins),
        }

    @classmethod
    def from_state(cls, d: dict) -> FrontStop:
        out = cls(float(d["fraction"]), int(d["every"]))
        out.times = [float(t) for t in d["times"]]
        out.u_sz = [np.array(row) for row in d["u_sz"]]
        return out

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
    """Stop with a clear message when the grain state turned non-finite.

    Runaway overlaps are caught inside the kernel (`Model.advance`), step by step; this
    sample-level check catches non-finite grains that touch nothing. Both use the model's
    message, which names the time step or coupling cadence and its bound.
    """
    if not sim.model.finite() or not np.isfinite(sim.last["kinetic_energy"]):
        raise InstabilityError(sim.model.instability_message(math.nan))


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
            _stderr(
                f"t = {t:.3f} s  {100 * self.done / self.total:5.1f}%  wall {elapsed:.0f} s  "
                f"ETA {eta:.0f} s  {rate:.3g} steps/s"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def run(
    spec: RunSpec,
    out_path: str | Path | None = None,
    quiet: bool = False,
    resume: bool = False,
) -> Path:
    """Run `spec` and write its result file; returns the path.

    Parameters
    ----------
    spec : RunSpec
        Resolved run spec (see `liqsim.config.load_spec`).
    out_path : path, optional
        Result file (default ``spec.output.path``).
    quiet : bool
        Suppress progress output.
    resume : bool
        Continue from the checkpoint beside the result file (``<stem>.ckpt.h5``).

    Raises
    ------
    Interrupted
        On SIGINT/SIGTERM, after writing a checkpoint (a KeyboardInterrupt).
    LiqsimError
        For bad input, an unstable run, or a checkpoint that does not fit the spec.
    """
    return Simulation(spec, out_path, quiet, resume=resume).run()
