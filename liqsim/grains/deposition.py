"""What a prepared packing is: interior porosity per sub-layer, coordination, Γ seen.

The preparation protocol (docs/packing.md) sediments the grains with the contact friction
set to `layer.preparation.deposition_friction` and the contacts softened by
`layer.preparation.deposition_softening`, then restores the run's contact law, relaxes at
full stiffness and shakes as the papers do. The functions here take plain arrays and
numbers, so that they can be checked on their own and used by any orchestration.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from liqsim.grains.diagnostics import sublayer_fields

# Version of the preparation protocol. It is part of the packing cache key, so packings
# made by an older protocol are never reused. 1: sedimentation with the run's friction
# (interior φ0 ≈ 0.451 on scene A); 2: sedimentation at `deposition_friction`, softened.
PROTOCOL_VERSION = 2
# sub-layers left out of the interior: two at the wall, two at the surface (the one
# holding the surface and the one below it)
WALL_SUBLAYERS = 2
SURFACE_SUBLAYERS = 2


def interior_porosity(
    x: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    n_mobile: int,
    width: float,
    d_mean: float,
    surface_height: float,
    bin_height: float,
) -> np.ndarray:
    """Porosity of each interior sub-layer, bottom to top.

    Sub-layers are `bin_height` thick from the wall line z = 0; the porosity is the 3D one of
    the monolayer, φ = 1 − V_solid/(width · d_mean · bin_height), with exact sphere-slab
    volumes (as in the result file). The interior leaves out `WALL_SUBLAYERS` at the wall and
    `SURFACE_SUBLAYERS` at the surface: the sub-layer holding `surface_height` and the one
    below it.

    Returns
    -------
    numpy.ndarray
        Interior porosities (empty when the layer is too thin to have an interior).
    """
    top = int(math.floor(surface_height / bin_height))  # the sub-layer holding the surface
    n_bins = top + 1
    zeros = np.zeros(x.shape[0])
    solid, _, _, _ = sublayer_fields(x, z, zeros, zeros, r, n_mobile, bin_height, n_bins)
    porosity = 1.0 - solid / (width * d_mean * bin_height)
    return porosity[WALL_SUBLAYERS : max(WALL_SUBLAYERS, top + 1 - SURFACE_SUBLAYERS)]


@njit(cache=True)
def contacts_per_grain(start, nbr, fn_store, n_mobile):
    """Number of load-bearing contacts (F_n > 0) of each mobile grain, wall contacts included.

    `start`/`nbr` is the half neighbour list (pairs i < j; j may be a wall grain) and
    `fn_store` the normal force of each pair at the last force evaluation.
    """
    count = np.zeros(n_mobile, dtype=np.int64)
    for i in range(n_mobile):
        for k in range(start[i], start[i + 1]):
            if fn_store[k] > 0.0:
                count[i] += 1
                j = nbr[k]
                if j < n_mobile:
                    count[j] += 1
    return count


def packing_statistics(phi: np.ndarray, contacts: np.ndarray, gamma_max: float) -> dict:
    """The numbers `liqsim prepare` reports and the packing file keeps (docs/packing.md).

    Parameters
    ----------
    phi : numpy.ndarray
        Interior sub-layer porosities (`interior_porosity`, sub-layers 2 d̄ thick).
    contacts : numpy.ndarray
        Load-bearing contacts of each mobile grain (`contacts_per_grain`).
    gamma_max : float
        The largest Γ = Aω²/g the wall applied during preparation.

    Returns
    -------
    dict
        ``phi0_sublayers`` (list, interior, bottom to top), ``phi0_interior_min``,
        ``phi0_interior_mean``, ``phi0_interior_max``, ``coordination`` (mean load-bearing
        contacts per mobile grain), ``rattler_fraction`` (mobile grains with fewer than two
        contacts), ``prep_gamma_max`` and ``protocol_version``; NaN where there is nothing
        to average.
    """
    nan = float("nan")
    return {
        "phi0_sublayers": [float(v) for v in phi],
        "phi0_interior_min": float(phi.min()) if phi.size else nan,
        "phi0_interior_mean": float(phi.mean()) if phi.size else nan,
        "phi0_interior_max": float(phi.max()) if phi.size else nan,
        "coordination": float(contacts.mean()) if contacts.size else nan,
        "rattler_fraction": float(np.mean(contacts < 2)) if contacts.size else nan,
        "prep_gamma_max": float(gamma_max),
        "protocol_version": PROTOCOL_VERSION,
    }
