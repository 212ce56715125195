"""Wall motion and seismic power of schedule events, vectorised over sample times."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.config.schema import RestEvent, ShakeEvent
from liqsim.records import load_motion


@dataclass(frozen=True)
class Motion:
    """The wall motion of one schedule event, started at `x_start` (m).

    `record_t`, `record_x` hold a `record` event's table (time from the event start,
    displacement × scale); harmonic events use `amplitude` and `frequency`.
    """

    waveform: str  # "rest", "sine", "one_minus_cos" or "record"
    amplitude: float = 0.0
    frequency: float = 1.0
    x_start: float = 0.0
    record_t: np.ndarray | None = None
    record_x: np.ndarray | None = None

    def __call__(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Displacement X and velocity U at times `s` since the event start.

        The same laws as the DEM wall (`liqsim.grains.wall.wall_motion`):
        sine X = x_start + A sin ωs, one_minus_cos X = x_start + A (1 − cos ωs), record
        X = x_start + table (linear, held at its ends, U = 0 outside it), rest X = x_start.
        """
        s = np.asarray(s, dtype=float)
        omega = 2.0 * math.pi * self.frequency
        a = self.amplitude
        if self.waveform == "sine":
            return self.x_start + a * np.sin(omega * s), a * omega * np.cos(omega * s)
        if self.waveform == "one_minus_cos":
            return self.x_start + a * (1.0 - np.cos(omega * s)), a * omega * np.sin(omega * s)
        if self.waveform == "record":
            t, x = self.record_t, self.record_x
            disp = np.interp(s, t, x)
            slope = np.diff(x) / np.diff(t)
            k = np.clip(np.searchsorted(t, s, side="right") - 1, 0, t.size - 2)
            inside = (s > t[0]) & (s < t[-1])
            return self.x_start + disp, np.where(inside, slope[k], 0.0)
        return np.full(s.shape, self.x_start), np.zeros(s.shape)


def motion_for(
    event: ShakeEvent | RestEvent, x_start: float, where: str
) -> tuple[Motion, float | None]:
    """The wall motion of an event and its natural length (s; None when open-ended)."""
    if isinstance(event, RestEvent):
        return Motion("rest", x_start=x_start), event.rest
    if event.waveform == "record":
        rec = load_motion(
            event.file, event.units, event.start, event.end, event.scale, event.scale_to_pga,
            key=where,
        )  # fmt: skip
        t, x = rec.t, rec.displacement
        length = event.duration if event.duration is not None else float(t[-1])
        return Motion("record", x_start=x_start, record_t=t, record_x=x), length
    motion = Motion(
        event.waveform, amplitude=event.amplitude, frequency=event.frequency, x_start=x_start
    )
    return motion, event.duration


def seismic_power(motion: Motion, grain_density: float) -> dict[str, float]:
    """PGV, PGA, energy density e = ρs PGV²/4 and seismic power Sp = e f (docs/physics.md §4).

    Harmonic events: PGV = Aω, PGA = Aω². Records: PGV and PGA are the peaks of the table's
    velocity and acceleration and f the peak of the velocity spectrum, the rule
    `liqsim.analysis` applies to non-harmonic wall motion.
    """
    if motion.waveform == "rest":
        return {"pgv": 0.0, "pga": 0.0, "frequency": 0.0, "energy_density": 0.0, "sp": 0.0}
    if motion.waveform == "record":
        t = motion.record_t
        step = float(np.median(np.diff(t)))
        grid = np.arange(t[0], t[-1] + 0.5 * step, step)
        u = motion(grid)[1]
        pgv = float(np.max(np.abs(u)))
        pga = float(np.max(np.abs(np.gradient(u, grid)))) if grid.size > 2 else 0.0
        spectrum = np.abs(np.fft.rfft(u - u.mean()))
        freqs = np.fft.rfftfreq(u.size, step)
        f = float(freqs[1:][np.argmax(spectrum[1:])]) if u.size > 2 else 0.0
    else:
        omega = 2.0 * math.pi * motion.frequency
        pgv, pga, f = motion.amplitude * omega, motion.amplitude * omega**2, motion.frequency
    energy = 0.25 * grain_density * pgv**2
    return {"pgv": pgv, "pga": pga, "frequency": f, "energy_density": energy, "sp": energy * f}
