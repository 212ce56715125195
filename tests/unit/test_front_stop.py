"""`until: front_height` (liqsim/stops.py FrontStop) on prescribed front heights."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import liqsim.analysis
from liqsim.stops import FrontStop, StopEvent

H = 0.2  # layer height (m); the stop is at 0.4 H = 0.08 m


def _sim() -> SimpleNamespace:
    """What FrontStop reads of a running simulation (the heights come from `front_height`)."""
    return SimpleNamespace(model=SimpleNamespace(t=0.0), last={"u_sz": np.zeros(3)},
                           z=np.zeros(3), attrs={"u_terminal": 1e-3}, layer_height=H)  # fmt: skip


def _feed(monkeypatch, heights: list[float], every: int = 5) -> int | None:
    """Feed samples whose detected front is `heights`; the sample index the event stops at."""
    monkeypatch.setattr(
        liqsim.analysis, "front_height", lambda t, z, u, ut: np.asarray(heights[: len(t)])
    )
    stop = FrontStop(0.4, every=every)
    sim = _sim()
    for i in range(len(heights)):
        sim.model.t = 0.01 * i
        try:
            stop(sim)
        except StopEvent:
            return i
    return None


def test_a_front_that_crosses_and_drops_back_between_checks_stops_the_event(monkeypatch):
    # checks after samples 4, 9, 14; the front is above 0.08 m only at samples 6-7
    heights = [np.nan] * 3 + [0.05, 0.06, 0.07, 0.085, 0.081, 0.079, 0.078, 0.079, 0.078]
    assert _feed(monkeypatch, heights) == 9


def test_the_stop_waits_for_the_threshold(monkeypatch):
    heights = [np.nan, 0.02, 0.04, 0.06, 0.07, 0.075, 0.078, 0.079, 0.0799, 0.0795, 0.079]
    assert _feed(monkeypatch, heights) is None
    heights[-1] = 0.0801  # reaching it is enough
    assert _feed(monkeypatch, heights) is None  # sample 10 is not a check (every 5)
    assert _feed(monkeypatch, [*heights, 0.07, 0.07, 0.07, 0.07]) == 14


@pytest.mark.parametrize("every", [1, 3])
def test_the_message_names_the_first_height_that_reached_it(monkeypatch, every):
    heights = [0.01, 0.09, 0.095, 0.1, 0.1, 0.1]
    monkeypatch.setattr(
        liqsim.analysis, "front_height", lambda t, z, u, ut: np.asarray(heights[: len(t)])
    )
    stop = FrontStop(0.4, every=every)
    sim = _sim()
    with pytest.raises(StopEvent, match="front reached 0.09 m"):
        for _ in heights:
            stop(sim)
