"""The summary object of an analysis: what `analyze` computes, what figures and store read.

The arrows run one way: the computing modules (front, compaction, indicators, theory,
shaking) -> `summary.analyze` fills an `Analysis` -> `figures` and `store` consume it;
`files.analyze_file` ties them together for one result file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from liqsim.analysis.compaction import PorosityJump, SettlementFit
from liqsim.analysis.front import FrontFit
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import Record
from liqsim.analysis.shaking import ScheduleEvent


@dataclass
class EventAnalysis:
    """Everything measured for one shaking event."""

    event: ScheduleEvent
    t_stop: float  # start of the next shaking event, or the end of the record
    fit: FrontFit
    settlement: SettlementFit
    porosity: PorosityJump
    region: np.ndarray
    summary: dict[str, Any]


@dataclass
class Analysis:
    """The result of `analyze`: the arrays behind the figures and the summary dict."""

    record: Record
    options: AnalysisOptions
    schedule: list[ScheduleEvent]
    front_height: np.ndarray  # centred time window (what the fits use)
    front_height_online: np.ndarray  # causal, as the engine's stop condition sees it
    settling: np.ndarray  # smoothed normalised settling velocity (time, z)
    pressure_ratio: np.ndarray  # smoothed P'/sigma0 (time, z), NaN where guarded
    events: list[EventAnalysis] = field(default_factory=list)
    primary: int | None = None
    profiles: dict[str, Any] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)

    def front_fit_curve(self) -> np.ndarray:
        """Fitted front line of every event on the time axis (NaN outside [t_i, t_f])."""
        out = np.full(self.record.time.shape, np.nan)
        for ev in self.events:
            line = ev.fit.line(self.record.time)
            out = np.where(np.isfinite(line), line, out)
        return out
