"""Kozeny–Carman permeability of the grain packing (docs/physics.md §3)."""

from __future__ import annotations

import numpy as np
from numba import njit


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


@njit(cache=True)
def kozeny_carman_field(porosity: np.ndarray, mean_square_radius: np.ndarray, alpha: float):
    """`kozeny_carman` on a nodal field as one loop (the coupled model calls it at every
    fluid update; the vectorised form's temporaries cost more than the arithmetic).

    Same formula; results may differ from `kozeny_carman`'s in the last bit (NumPy may
    evaluate φ³ with a vectorised pow).
    """
    phi = porosity.ravel()
    r2 = mean_square_radius.ravel()
    out = np.empty(phi.shape[0])
    for i in range(phi.shape[0]):
        p = phi[i]
        if not 0.0 < p < 1.0:
            raise ValueError("kozeny_carman: porosity must lie strictly between 0 and 1")
        q = 1.0 - p
        out[i] = alpha * r2[i] * (p * p * p) / (q * q)
    return out.reshape(porosity.shape)
