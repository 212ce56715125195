"""The bottom wall of glued half-grains and its horizontal motion (docs/physics.md §1)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from liqsim.grains.distribution import sample_diameters
from liqsim.scales import GrainSizes

# waveform codes understood by the kernels
REST = 0
SINE = 1
ONE_MINUS_COS = 2
RECORD = 3
WAVEFORM_CODES = {"sine": SINE, "one_minus_cos": ONE_MINUS_COS, "record": RECORD}


def make_wall(width: float, diameter: GrainSizes, rng: np.random.Generator):
    """Radii and x-positions of the wall half-grains, centres on z = 0.

    Diameters are drawn from the grains' distribution until they span the periodic width;
    positions are then scaled by L/Σd (a factor within a fraction of a grain of 1), so
    adjacent wall grains touch or nearly touch and no mobile grain can fall through.
    """
    diam: list[float] = []
    total = 0.0
    while True:
        d = float(sample_diameters(diameter, 1, rng)[0])
        if total + 0.5 * d > width and len(diam) >= 2:
            break
        diam.append(d)
        total += d
    d_arr = np.asarray(diam)
    scale = width / d_arr.sum()
    left = np.concatenate(([0.0], np.cumsum(d_arr)[:-1]))
    x = (left + 0.5 * d_arr) * scale
    return 0.5 * d_arr, x


@njit(cache=True)
def wall_motion(t, code, amplitude, omega, t_start, x_start, rec_t, rec_x):
    """Wall displacement X(t) and velocity U(t) for the active event.

    sine:          X = x_start + A sin(ω (t − t_start))
    one_minus_cos: X = x_start + A (1 − cos(ω (t − t_start)))
    record:        X = x_start + linear interpolation of the displacement table
    rest:          X = x_start, U = 0
    """
    s = t - t_start
    if code == SINE:
        return x_start + amplitude * math.sin(omega * s), amplitude * omega * math.cos(omega * s)
    if code == ONE_MINUS_COS:
        return (
            x_start + amplitude * (1.0 - math.cos(omega * s)),
            amplitude * omega * math.sin(omega * s),
        )
    if code == RECORD:
        n = rec_t.shape[0]
        if s <= rec_t[0]:
            return x_start + rec_x[0], 0.0
        if s >= rec_t[n - 1]:
            return x_start + rec_x[n - 1], 0.0
        # uniform sampling is guaranteed by the loader
        h = rec_t[1] - rec_t[0]
        k = int((s - rec_t[0]) / h)
        if k >= n - 1:
            k = n - 2
        f = (s - rec_t[k]) / h
        u = (rec_x[k + 1] - rec_x[k]) / h
        return x_start + rec_x[k] + f * (rec_x[k + 1] - rec_x[k]), u
    return x_start, 0.0
