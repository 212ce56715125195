"""Grain-size distributions: sampling radii and the moments the derived quantities need."""

from __future__ import annotations

import numpy as np
from scipy import stats

from liqsim.config.schema import Diameter


def _frozen(d: Diameter):
    if d.distribution == "truncated_normal":
        if d.std == 0:
            return None
        a, b = (d.min - d.mean) / d.std, (d.max - d.mean) / d.std
        return stats.truncnorm(a, b, loc=d.mean, scale=d.std)
    if d.distribution == "uniform":
        return stats.uniform(loc=d.min, scale=d.max - d.min)
    return None


def sample_diameters(d: Diameter, n: int, rng: np.random.Generator) -> np.ndarray:
    """Draw `n` diameters (m) from the spec's distribution."""
    dist = _frozen(d)
    if dist is None:
        return np.full(n, d.mean)
    return dist.rvs(size=n, random_state=rng)


def diameter_range(d: Diameter) -> tuple[float, float]:
    """Smallest and largest possible diameter (m)."""
    if d.distribution == "constant" or (d.distribution == "truncated_normal" and d.std == 0):
        return d.mean, d.mean
    return d.min, d.max


def diameter_moment(d: Diameter, k: int) -> float:
    """E[D^k] of the distribution (m^k)."""
    dist = _frozen(d)
    if dist is None:
        return d.mean**k
    return float(dist.moment(k))
