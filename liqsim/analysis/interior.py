"""The layer's interior: the sub-layers away from the wall and the surface, and their means.

A packing's wall and surface sub-layers are not the bulk (the wall's half-grains, the loose
top); the packing statistics (liqsim/grains/deposition.py) and the study numbers
(study.py) leave them out the same way.
"""

from __future__ import annotations

import numpy as np

from liqsim.analysis.record import Record

# sub-layers left out of an interior mean: two at the wall, two at the surface (the packing
# statistics' convention, liqsim/grains/deposition.py, which this layer may not import)
WALL_SUBLAYERS = 2
SURFACE_SUBLAYERS = 2


def surface_sublayer(z: np.ndarray, surface: np.ndarray | float) -> np.ndarray:
    """Index of the sub-layer that holds the surface (sub-layers of height dz from z[0] - dz/2)."""
    dz = float(np.median(np.diff(z))) if z.size > 1 else 1.0
    bottom = float(z[0]) - 0.5 * dz
    return np.floor((np.asarray(surface, dtype=float) - bottom) / dz).astype(int)


def interior_mask(
    z: np.ndarray,
    surface: float,
    wall: int = WALL_SUBLAYERS,
    top: int = SURFACE_SUBLAYERS,
) -> np.ndarray:
    """(nz,) mask of the interior sub-layers below a surface at height `surface`.

    Leaves out `wall` sub-layers at the wall and `top` at the surface: the one holding
    the surface and the ones below it, as the packing statistics do.

    Parameters
    ----------
    z : ndarray, shape (nz,)
        Sub-layer centres, evenly spaced from half a sub-layer above the wall.
    surface : float
        Surface height (m).
    wall, top : int
        Sub-layers left out at the wall and at the surface.

    Returns
    -------
    ndarray of bool, shape (nz,)
    """
    k = np.arange(z.size)
    last = int(surface_sublayer(z, surface)) - top
    return (k >= wall) & (k <= last)


def interior_porosity(record: Record, row: int = 0, **kw: int) -> float | None:
    """Mean interior porosity of the sample `row` (φ0 at row 0); None without an interior."""
    mask = interior_mask(record.z, float(record.surface_height[row]), **kw)
    values = record.porosity[row][mask]
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else None


def start_pressure_ratio(record: Record, **kw: int) -> float | None:
    """The largest |P'/σ0| over the interior sub-layers at the first sample (t = 0).

    A layer filled and at rest before the shaking starts at P' ≈ 0; a value near 1 means
    the run began liquefied, a large negative P' that the column was still rebounding (the
    fluid-fill transients of docs/fidelity.md). None without an interior.
    """
    mask = interior_mask(record.z, float(record.surface_height[0]), **kw)
    sigma0 = record.sigma0[mask]
    ratio = record.pressure[0][mask] / np.where(sigma0 > 0, sigma0, np.nan)
    ratio = np.abs(ratio[np.isfinite(ratio)])
    return float(ratio.max()) if ratio.size else None
