"""Stop conditions checked at every sample: `until: front_height` and instability."""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from liqsim.errors import InstabilityError


class SampledRun(Protocol):
    """What a stop condition reads of the running simulation (`liqsim.simulation.Simulation`)."""

    model: Any  # the Model: `t`, `finite()`, `instability_message()`
    last: dict  # the latest sample
    z: np.ndarray  # sub-layer centres (m)
    attrs: dict  # result attributes (`u_terminal`)
    layer_height: float


class StopEvent(Exception):
    """Raised by a stop-condition callback to end the current schedule event."""


class FrontStop:
    """`until: {front_height: f}`: stop the event when the front reaches f·H.

    The front is the one `liqsim analyze` detects (`liqsim.analysis.front_height`, causal
    time smoothing), evaluated on the samples of the current event every `every` samples;
    the event stops at the first check after any sample's front reached f·H.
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

    def __call__(self, sim: SampledRun) -> None:
        from liqsim.analysis import front_height

        self.times.append(sim.model.t)
        self.u_sz.append(sim.last["u_sz"])
        if len(self.times) % self.every:
            return
        h = front_height(
            np.asarray(self.times), sim.z, np.asarray(self.u_sz), sim.attrs["u_terminal"]
        )
        # any sample since the last check: a noisy front can cross and drop back between
        # checks (the smoothing is causal, so earlier heights do not change)
        recent = h[-self.every :]
        reached = np.isfinite(recent) & (recent >= self.fraction * sim.layer_height)
        if reached.any():
            raise StopEvent(f"front reached {recent[reached][0]:.4g} m")


def check_instability(sim: SampledRun) -> None:
    """Stop with a clear message when the grain state turned non-finite.

    Runaway overlaps are caught inside the kernel (`Model.advance`), step by step; this
    sample-level check catches non-finite grains that touch nothing. Both use the model's
    message, which names the time step or coupling cadence and its bound.
    """
    if not sim.model.finite() or not np.isfinite(sim.last["kinetic_energy"]):
        raise InstabilityError(sim.model.instability_message(math.nan))
