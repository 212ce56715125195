"""The shaking schedule of a result file: event times and harmonic shaking measures."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from liqsim.errors import LiqsimError
from liqsim.scales import GRAVITY


@dataclass
class ScheduleEvent:
    """One entry of the `shaking` schedule, with its resolved start and end times (s).

    `end_rule` says how the end was found: `duration`, `until` (the online front height
    reached `until_front` x layer height), `record end` or `wall motion`.
    """

    index: int
    kind: str  # "shake" or "rest"
    waveform: str | None = None
    amplitude: float | None = None
    frequency: float | None = None
    duration: float | None = None
    until_front: float | None = None
    start: float = math.nan
    end: float = math.nan
    end_rule: str = ""

    @property
    def is_shaking(self) -> bool:
        """True for shaking events (not rests)."""
        return self.kind == "shake"

    @property
    def harmonic(self) -> bool:
        """True for sine and 1 - cos waveforms with a known amplitude and frequency."""
        return (
            self.waveform in ("sine", "one_minus_cos")
            and self.amplitude is not None
            and self.frequency is not None
        )


def _number(entry: dict[str, Any], key: str, where: str) -> float | None:
    value = entry.get(key)
    if value is None:
        return None
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise LiqsimError(
            f"Schedule entry {where} has `{key}: {value!r}`; it must be a number."
        ) from None
    if not math.isfinite(out):
        raise LiqsimError(f"Schedule entry {where} has a non-finite `{key}`.")
    return out


def parse_schedule(config: dict[str, Any]) -> list[ScheduleEvent]:
    """Events of the `shaking` list of a resolved run spec.

    Parameters
    ----------
    config : dict
        The spec (from the `config` attribute). Without a `shaking` key the whole record is
        one shaking event of unknown waveform, measured from the wall motion.

    Returns
    -------
    list of ScheduleEvent
        In schedule order, times not yet resolved (see `resolve_timeline`).
    """
    raw = config.get("shaking")
    if raw is None:
        return [ScheduleEvent(index=0, kind="shake", waveform="record")]
    if isinstance(raw, dict):
        raw = [raw]
    if not isinstance(raw, list) or not raw:
        raise LiqsimError(
            "The spec's `shaking` entry (in the result file's `config` attribute) must be a "
            f"non-empty list of events, got {raw!r}."
        )
    events = []
    for k, entry in enumerate(raw):
        where = f"shaking.{k}"
        if not isinstance(entry, dict):
            raise LiqsimError(f"Schedule entry {where} must be a mapping, got {entry!r}.")
        if "rest" in entry:
            rest = _number(entry, "rest", where)
            if rest is None or rest < 0:
                raise LiqsimError(f"Schedule entry {where} has a bad `rest` time {rest!r}.")
            events.append(ScheduleEvent(index=k, kind="rest", duration=rest))
            continue
        until = entry.get("until")
        until_front = None
        if isinstance(until, dict) and until.get("front_height") is not None:
            until_front = _number(until, "front_height", f"{where}.until")
        events.append(
            ScheduleEvent(
                index=k,
                kind="shake",
                waveform=str(entry.get("waveform", "sine")),
                amplitude=_number(entry, "amplitude", where),
                frequency=_number(entry, "frequency", where),
                duration=_number(entry, "duration", where),
                until_front=until_front,
            )
        )
    return events


def resolve_timeline(
    events: list[ScheduleEvent],
    time: np.ndarray,
    online_front: np.ndarray,
    layer_height: float,
    wall_u: np.ndarray,
) -> list[ScheduleEvent]:
    """Fill in each event's start and end; the schedule starts at t = 0.

    An event with `until: {front_height: f}` ends at the first sample after its start where
    the online front height (`front.front_height`, causal) reaches f x layer height - the
    rule the engine applies - or after its `duration`, whichever comes first. An event with
    neither a duration nor a reached `until` ends where the wall stops moving, or at the end
    of the record.

    Parameters
    ----------
    events : list of ScheduleEvent
    time : ndarray, shape (nt,)
    online_front : ndarray, shape (nt,)
        Causal front height (m).
    layer_height : float
        H (m).
    wall_u : ndarray, shape (nt,)
        Wall velocity (m/s).

    Returns
    -------
    list of ScheduleEvent
        The same objects, updated in place.
    """
    t_end = float(time[-1])
    moving = np.abs(wall_u) > 1e-3 * max(float(np.nanmax(np.abs(wall_u))), 1e-300)
    cursor = 0.0
    for ev in events:
        ev.start = cursor
        cap = cursor + ev.duration if ev.duration is not None else math.inf
        if ev.kind == "rest":
            ev.end, ev.end_rule = cap, "duration"
        elif ev.until_front is not None:
            after = (time > cursor) & (time <= cap)
            hit = after & (online_front >= ev.until_front * layer_height)
            if hit.any():
                ev.end, ev.end_rule = float(time[np.argmax(hit)]), "until"
            elif math.isfinite(cap):
                ev.end, ev.end_rule = cap, "duration"
            else:
                ev.end, ev.end_rule = t_end, "record end"
        elif math.isfinite(cap):
            ev.end, ev.end_rule = cap, "duration"
        else:
            later = moving & (time >= cursor)
            if later.any() and time[later][-1] < t_end:
                ev.end, ev.end_rule = float(time[later][-1]), "wall motion"
            else:
                ev.end, ev.end_rule = t_end, "record end"
        cursor = ev.end
    return events


def shaking_measures(
    event: ScheduleEvent, grain_density: float, time: np.ndarray, wall_u: np.ndarray
) -> dict[str, float | str | None]:
    """Shaking measures of one event (docs/physics.md §4).

    For a harmonic input of amplitude A and frequency f (omega = 2 pi f): PGV = A omega,
    PGA = A omega², Gamma = PGA/g, energy density e = rho_s PGV²/4 and seismic power
    Sp = e f. For other waveforms PGV and PGA are the peaks of the recorded wall velocity and
    its time derivative, f is the peak of its spectrum, and e, Sp use the same formulas.

    Parameters
    ----------
    event : ScheduleEvent
    grain_density : float
        rho_s (kg/m3).
    time, wall_u : ndarray, shape (nt,)
        Recorded wall velocity, used for non-harmonic events.

    Returns
    -------
    dict
        `amplitude`, `frequency`, `pgv`, `pga`, `gamma`, `energy_density`,
        `seismic_power` and `measured_from` (`schedule` or `wall motion`).
    """
    if event.harmonic:
        a, f = float(event.amplitude), float(event.frequency)
        omega = 2.0 * math.pi * f
        pgv, pga, source = a * omega, a * omega**2, "schedule"
    else:
        inside = (time >= event.start) & (time <= event.end)
        t, u = time[inside], wall_u[inside]
        if t.size < 3:
            return {
                "amplitude": None,
                "frequency": None,
                "pgv": None,
                "pga": None,
                "gamma": None,
                "energy_density": None,
                "seismic_power": None,
                "measured_from": "wall motion",
            }
        pgv = float(np.nanmax(np.abs(u)))
        pga = float(np.nanmax(np.abs(np.gradient(u, t))))
        step = float(np.median(np.diff(t)))
        spectrum = np.abs(np.fft.rfft(u - u.mean()))
        freqs = np.fft.rfftfreq(u.size, step)
        f = float(freqs[1:][np.argmax(spectrum[1:])]) if u.size > 2 else math.nan
        a = pgv / (2.0 * math.pi * f) if f > 0 else math.nan
        source = "wall motion"
    energy = 0.25 * grain_density * pgv**2
    return {
        "amplitude": a,
        "frequency": f,
        "pgv": pgv,
        "pga": pga,
        "gamma": pga / GRAVITY,
        "energy_density": energy,
        "seismic_power": energy * f,
        "measured_from": source,
    }
