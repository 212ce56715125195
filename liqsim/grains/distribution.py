"""Grain-size sampling: draw diameters from a `GrainSizes` distribution (plain numbers)."""

from __future__ import annotations

import numpy as np

from liqsim.scales import GrainSizes, size_distribution


def sample_diameters(d: GrainSizes, n: int, rng: np.random.Generator) -> np.ndarray:
    """Draw `n` diameters (m) from the distribution."""
    dist = size_distribution(d)
    if dist is None:
        return np.full(n, d.mean)
    return dist.rvs(size=n, random_state=rng)
