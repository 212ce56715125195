"""Checkpoints and signals of a run: capture, restore, file protocol, SIGINT/SIGTERM.

A run can be interrupted (SIGINT/SIGTERM) and resumed from its checkpoint with a
bit-identical result; docs/reliability.md describes the checkpoint and the file protocol.
`CheckpointMixin` holds the simulation's methods for it; `Simulation` (liqsim.simulation)
owns the clock and the loop and calls them at sample boundaries.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import signal
import time as wallclock
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numba
import numpy as np
import scipy
import yaml

from liqsim import __version__
from liqsim.config.loading import spec_to_yaml, with_defaults
from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError
from liqsim.output.checkpoint import (
    checkpoint_path,
    peek_checkpoint,
    read_checkpoint,
    stale_temporaries,
    write_checkpoint,
)
from liqsim.output.netcdf import ResultWriter, part_path, read_result_head, read_samples
from liqsim.provenance import UNKNOWN, resumed_revision, source_revision
from liqsim.signals import handling_stop_signals
from liqsim.stops import FrontStop

# spec keys that may change between an interrupted run and its resumption
RESUME_MAY_DIFFER = ("output.checkpoint_interval",)
# linear solvers with state outside `FluidCoupling.state()` (a lagged preconditioner): a
# resumed dpp run agrees with a straight one to the solver tolerance, not bit for bit
NOT_BIT_EXACT_SOLVERS = ("cg_lagged_lu",)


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


class CheckpointMixin:
    """The checkpoint half of `Simulation`: what a checkpoint holds and how a run resumes.

    It reads and sets the simulation's attributes (model, writer, schedule position,
    progress); it is not used on its own.
    """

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
        for k, (old, new) in enumerate(zip(saved, record_digests(records), strict=True)):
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

    def _restore(self, ckpt: dict, loop_threads: int) -> None:
        """Put the checkpointed state into the freshly set-up simulation.

        `loop_threads` is the thread count the time loop will continue on; when it differs
        from the checkpoint's, the result attributes record the change."""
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
        fingerprint = self.attrs["packing_fingerprint"]  # of the checkpoint's initial state
        self.attrs = json.loads(ckpt["result_attrs"])
        if int(self.attrs.get("threads", loop_threads)) != loop_threads:  # fewer (run())
            before = self.attrs.get("threads_history", str(self.attrs["threads"]))
            self.attrs["threads_history"] = f"{before},{loop_threads}"
            self.attrs["threads"] = loop_threads
        # a checkpoint from before the attribute lacks it
        self.attrs.setdefault("packing_fingerprint", fingerprint)
        # a run resumed under other code says so (files from before the attribute lack it)
        self.attrs["source_revision"] = resumed_revision(
            str(self.attrs.get("source_revision", UNKNOWN)), source_revision()
        )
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

        # off the main thread (e.g. a Dask worker) Python installs no handlers: none here
        with handling_stop_signals(handler):
            yield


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

    walk(with_defaults(yaml.safe_load(a_yaml)), with_defaults(yaml.safe_load(b_yaml)), "")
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


def record_digests(records: list) -> list[str | None]:
    out: list[str | None] = []
    for rec in records:
        if rec is None:
            out.append(None)
            continue
        h = hashlib.sha256()
        for a in (rec.t, rec.displacement):  # liqsim.records.GroundMotion
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        out.append(h.hexdigest())
    return out


def _json_default(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"not JSON serializable: {type(v)}")
