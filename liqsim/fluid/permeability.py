"""Kozeny–Carman permeability of the grain packing (docs/physics.md §3)."""

from __future__ import annotations

import numpy as np


def kozeny_carman(
    porosity: np.ndarray | float, mean_square_radius: np.ndarray | float, alpha: float
) -> np.ndarray:
    """Permeability κ = α r̄² φ³ / (1 − φ)² (Kozeny–Carman with an adjustable prefactor).

    Parameters
    ----------
    porosity : array_like
        Porosity φ, strictly between 0 and 1 (clamp it first; see `liqsim.fluid.transfer`).
    mean_square_radius : array_like
        Volume-weighted mean squared grain radius r̄² (m²).
    alpha : float
        Prefactor α (1/45 for spheres; the papers lower it to get soil-like permeabilities).

    Returns
    -------
    numpy.ndarray
        Permeability κ (m²), broadcast shape of the inputs.
    """
    phi = np.asarray(porosity, dtype=np.float64)
    if np.any(phi <= 0.0) or np.any(phi >= 1.0):
        raise ValueError("kozeny_carman: porosity must lie strictly between 0 and 1")
    return alpha * np.asarray(mean_square_radius, dtype=np.float64) * phi**3 / (1.0 - phi) ** 2
