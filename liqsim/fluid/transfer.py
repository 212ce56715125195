"""Grain ↔ grid transfer kernels with bilinear weights (docs/physics.md §2 seepage term, §3).

Kernels are plain array functions (``@njit(cache=True)``, float64). Grain arrays have length
``n_total``: indices ``[0, n_mobile)`` are mobile grains, ``[n_mobile, n_total)`` the glued
half-grains of the bottom wall, whose centres lie on the wall line z = 0. Nodal arrays are
flat, row-major over ``(nz_nodes, nx)`` (index ``j * nx + i``), exactly as `FluidGrid`
lays them out.

The same bilinear weight ``w_i(node) = (1 − |x_i − x_node|/dx)(1 − |z_i − z_node|/dz)``
(x periodic) is used grain → grid and grid → grain, so the momentum exchange is consistent.

How the wall's half-grains enter the lowest grid row (docs/physics.md §1):

- **Porosity.** A half-grain's centre lies on the wall line, so its bilinear weight puts it
  entirely in row 0 (split between the two nearest nodes in x). It counts the volume of
  its upper half-sphere, 2/3 π R³, the part inside the fluid domain, and row 0's control
  volume is the half-cell [0, dz/2] (`FluidGrid.control_volume`). A lattice whose wall row
  is a row of half-grains thus has the same porosity in row 0 as in the interior
  (tests/unit/test_fluid_transfer.py). Mobile grains with centres in [0, dz] also count in
  row 0, with weight 1 − z/dz. Porosity uses each node's own solid volume.
- **Solid velocity.** The half-grains are part of the solid in row 0 and move rigidly with
  the wall, (u_wall, 0). A node of row 0 takes the velocity
  ``u_s,n = f̄ (u_wall, 0) + (1 − f̄) ū_mobile,n``: ū_mobile,n the volume-weighted mean of
  the mobile grains at the node (the wall's velocity where it holds none), f̄ the wall's
  share of the solid, averaged along row 0. With the node's own share f_n in place of f̄
  (the plain volume-weighted mean over all grains, used before), a slip u_wall − ū_mobile
  between the wall and the grains above became ∂u_sx/∂x = (u_wall − ū_mobile) ∂f_n/∂x, a
  compaction source of alternating sign in rows 0–1 set by where the discrete half-grains
  happen to sit relative to the nodes: it grows with the slip, i.e. with the shaking
  velocity, not with compaction, although a rigid wall under a layer translating
  uniformly moves no fluid. With f̄ the wall's velocity field is uniform along the row
  (rigid: divergence free) and a uniformly translating layer gives no source whatever the
  wall does. The same f̄ weights both components: the wall's zero vertical velocity keeps
  the no-penetration weighting in u_sz, and the horizontal and vertical parts of the
  mobile grains' motion, each about twice their sum in the divergence, keep
  cancelling as in the interior. (Leaving the wall out of u_sx alone breaks that and
  raises the bottom-row pressure noise by 20–45%; docs/coupling.md has the measurement,
  scripts/wall_row_source.py.) Nodes holding no solid take (u_wall, 0), so adding one
  horizontal velocity to every grain and the wall leaves the compaction source unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from liqsim.fluid.grid import FluidGrid

# porosity clamps (docs/physics.md §3 "guard empty and full cells"); see docs/fluid.md
POROSITY_MAX = 0.99
POROSITY_MIN = 0.05
# a node whose solid volume is below this fraction of its control volume has no grains
# for the purpose of r̄² and u_s (they fall back to the default / zero)
EMPTY_SOLID_FRACTION = 1.0e-12


@njit(cache=True)
def _cell(x, z, inv_dx, inv_dz, nx, nz_cells):
    """Lower-left node (i0, j0) and fractional offsets (fx, fz) of a point.

    x wraps periodically; z is clamped to [0, nz_cells·dz]. Branch-light on purpose (it runs
    once per grain per call): the wrap is done in cell units, t = x/dx mod nx.
    """
    t = x * inv_dx
    t -= nx * np.floor(t * (1.0 / nx))  # in [0, nx]; == nx only by rounding (x ≡ 0)
    i0 = int(t)
    fx = t - i0
    i0 = 0 if i0 >= nx else i0
    s = min(max(z * inv_dz, 0.0), float(nz_cells))
    j0 = min(int(s), nz_cells - 1)
    fz = s - j0
    return i0, j0, fx, fz


@njit(cache=True)
def grains_to_grid(
    x: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    ux: np.ndarray,
    uz: np.ndarray,
    n_mobile: int,
    water_level: float,
    dx: float,
    dz: float,
    nx: int,
    nz_cells: int,
    solid: np.ndarray,
    mom_x: np.ndarray,
    mom_z: np.ndarray,
    r2_sum: np.ndarray,
    solid_mobile: np.ndarray,
) -> None:
    """Scatter grain volume, volume × velocity and volume × R² to the nodes (docs/physics.md §3).

    Accumulates, for every node n (flat arrays of length ``(nz_cells + 1) * nx``, zeroed here):
    ``solid[n] = Σ w V``, ``mom_x[n] = Σ_mobile w V u_x``, ``mom_z[n] = Σ w V u_z``,
    ``r2_sum[n] = Σ w V R²`` and ``solid_mobile[n] = Σ_mobile w V``. Mobile grains count
    their sphere volume ``V = 4/3 π R³``. A wall half-grain (index ≥ n_mobile) counts only
    the upper half of its sphere, ``V = 2/3 π R³``: the lower half lies below the wall line,
    outside the fluid domain. Its centre is on z = 0, so all of that half-volume goes to the
    bottom row, whose control volume is correspondingly the half-cell [0, dz/2] (see
    `FluidGrid.control_volume`). Wall grains enter ``solid``, ``mom_z`` and ``r2_sum`` but
    not ``mom_x`` and ``solid_mobile``: `nodal_fields` adds the wall's rigid motion with
    the row-mean wall share (module docstring). Grains whose centre is above the water
    level are outside the fluid and are skipped.

    Parameters
    ----------
    x, z, r, ux, uz : numpy.ndarray
        Grain centres (m; x any real, wrapped), radii (m), velocities (m/s); length n_total.
    n_mobile : int
        Grains ``[0, n_mobile)`` are mobile, the rest wall half-grains.
    water_level, dx, dz : float
        Grid geometry (m), as in `FluidGrid`.
    nx, nz_cells : int
        Grid size, as in `FluidGrid`.
    solid, mom_x, mom_z, r2_sum, solid_mobile : numpy.ndarray
        Outputs, flat nodal arrays (m³, m⁴ s⁻¹, m⁴ s⁻¹, m⁵, m³).
    """
    solid[:] = 0.0
    mom_x[:] = 0.0
    mom_z[:] = 0.0
    r2_sum[:] = 0.0
    solid_mobile[:] = 0.0
    inv_dx = 1.0 / dx
    inv_dz = 1.0 / dz
    n_total = x.shape[0]
    for k in range(n_total):
        zk = z[k]
        if zk > water_level:
            continue
        rk = r[k]
        # whole sphere for a mobile grain, upper half-sphere for a wall grain
        vol = (4.0 / 3.0 * math.pi if k < n_mobile else 2.0 / 3.0 * math.pi) * (rk * rk * rk)
        i0, j0, fx, fz = _cell(x[k], zk, inv_dx, inv_dz, nx, nz_cells)
        i1 = 0 if i0 + 1 == nx else i0 + 1
        n00 = j0 * nx + i0
        n01 = j0 * nx + i1
        n10 = (j0 + 1) * nx + i0
        n11 = (j0 + 1) * nx + i1
        w00 = (1.0 - fx) * (1.0 - fz) * vol
        w01 = fx * (1.0 - fz) * vol
        w10 = (1.0 - fx) * fz * vol
        w11 = fx * fz * vol
        solid[n00] += w00
        solid[n01] += w01
        solid[n10] += w10
        solid[n11] += w11
        if k < n_mobile:  # the wall's rigid motion is added in nodal_fields
            mom_x[n00] += w00 * ux[k]
            mom_x[n01] += w01 * ux[k]
            mom_x[n10] += w10 * ux[k]
            mom_x[n11] += w11 * ux[k]
            solid_mobile[n00] += w00
            solid_mobile[n01] += w01
            solid_mobile[n10] += w10
            solid_mobile[n11] += w11
        mom_z[n00] += w00 * uz[k]
        mom_z[n01] += w01 * uz[k]
        mom_z[n10] += w10 * uz[k]
        mom_z[n11] += w11 * uz[k]
        r2 = rk * rk
        r2_sum[n00] += w00 * r2
        r2_sum[n01] += w01 * r2
        r2_sum[n10] += w10 * r2
        r2_sum[n11] += w11 * r2


@njit(cache=True)
def nodal_fields(
    solid: np.ndarray,
    mom_x: np.ndarray,
    mom_z: np.ndarray,
    r2_sum: np.ndarray,
    solid_mobile: np.ndarray,
    control_volume: np.ndarray,
    r2_default: float,
    wall_ux: float,
    nx: int,
    phi_min: float,
    phi_max: float,
    empty_fraction: float,
    porosity: np.ndarray,
    ux: np.ndarray,
    uz: np.ndarray,
    r2: np.ndarray,
) -> None:
    """Nodal porosity, solid velocity and r̄² from the scattered sums (docs/physics.md §3).

    ``φ = 1 − Σ w V / V_cv`` clamped to ``[phi_min, phi_max]``; ``r̄² = Σ w V R² / Σ w V``
    where the node holds solid, else ``r2_default``. Solid velocity: above row 0 (no wall
    grains) ``u_s = Σ w V u / Σ w V``; in row 0 (the first ``nx`` nodes)
    ``u_s = f̄ (wall_ux, 0) + (1 − f̄) ū_mobile`` with ``ū_mobile = Σ_mobile w V u /
    Σ_mobile w V`` and f̄ the mean over the row's nodes holding solid of the wall share
    ``(solid − solid_mobile)/solid`` (module docstring). Where a node holds no mobile solid
    ū_mobile is the wall's velocity (wall_ux, 0); an empty node gets (wall_ux, 0) (its
    velocity barely matters: its clamped porosity gives it a permeability ~10⁴ times that
    of the packing; taking the wall's keeps the source invariant under a uniform
    horizontal velocity).

    Parameters
    ----------
    solid, mom_x, mom_z, r2_sum, solid_mobile : numpy.ndarray
        Flat nodal sums from `grains_to_grid`.
    control_volume : numpy.ndarray
        Flat nodal control volumes (m³), `FluidGrid.control_volume`.
    r2_default : float
        r̄² (m²) for nodes without solid.
    wall_ux : float
        Horizontal velocity of the wall (m/s).
    nx : int
        Nodes per row; nodes ``[0, nx)`` are row 0, the only row holding wall grains.
    phi_min, phi_max : float
        Porosity clamps.
    empty_fraction : float
        A node with ``solid ≤ empty_fraction × control_volume`` counts as empty, and one
        with ``solid_mobile`` below that as holding no mobile solid.
    porosity, ux, uz, r2 : numpy.ndarray
        Outputs, flat nodal arrays.
    """
    share_sum = 0.0
    share_count = 0
    for n in range(nx):
        if solid[n] > empty_fraction * control_volume[n]:
            share_sum += (solid[n] - solid_mobile[n]) / solid[n]
            share_count += 1
    wall_share = share_sum / share_count if share_count > 0 else 0.0
    for n in range(solid.shape[0]):
        phi = 1.0 - solid[n] / control_volume[n]
        if phi > phi_max:
            phi = phi_max
        elif phi < phi_min:
            phi = phi_min
        porosity[n] = phi
        floor = empty_fraction * control_volume[n]
        if solid[n] > floor:
            r2[n] = r2_sum[n] / solid[n]
        else:
            r2[n] = r2_default
        if n < nx:  # row 0: the wall with the row-mean share, the mobile grains with the rest
            if solid_mobile[n] > floor:
                mx = mom_x[n] / solid_mobile[n]
                mz = mom_z[n] / solid_mobile[n]
            else:
                mx = wall_ux
                mz = 0.0
            ux[n] = wall_share * wall_ux + (1.0 - wall_share) * mx
            uz[n] = (1.0 - wall_share) * mz
        elif solid[n] > floor:
            ux[n] = mom_x[n] / solid[n]
            uz[n] = mom_z[n] / solid[n]
        else:
            ux[n] = wall_ux
            uz[n] = 0.0


@njit(cache=True)
def grid_fields(
    x: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    move_x: np.ndarray,
    move_z: np.ndarray,
    interval: float,
    n_mobile: int,
    water_level: float,
    dx: float,
    dz: float,
    nx: int,
    nz_cells: int,
    control_volume: np.ndarray,
    r2_default: float,
    phi_min: float,
    phi_max: float,
    empty_fraction: float,
    sums: np.ndarray,
    nodal: np.ndarray,
) -> bool:
    """`grains_to_grid` then `nodal_fields` in one call, as a coupled update needs them.

    The grain velocity is ``move / interval``: pass each grain's displacement over the
    coupling interval, or its velocity with ``interval = 1`` (exact). ``r2_default ≤ 0``
    takes the volume-weighted mean R² of all grains in the water as the r̄² of empty
    nodes; the wall's velocity is that of the first wall grain. ``sums`` (5, n_nodes)
    receives the scattered sums, ``nodal`` (4, n_nodes) porosity, u_x, u_z and r̄². One
    call instead of two kernels and the NumPy steps between them (docs/performance.md).

    Returns
    -------
    bool
        False if no grain lies below the water level (nothing is written to ``nodal``).
    """
    n_total = x.shape[0]
    ux = np.empty(n_total)
    uz = np.empty(n_total)
    for k in range(n_total):
        ux[k] = move_x[k] / interval
        uz[k] = move_z[k] / interval
    grains_to_grid(x, z, r, ux, uz, n_mobile, water_level, dx, dz, nx, nz_cells,
                   sums[0], sums[1], sums[2], sums[3], sums[4])  # fmt: skip
    fallback = r2_default
    if not r2_default > 0.0:
        total = 0.0
        weighted = 0.0
        for n in range(sums.shape[1]):
            total += sums[0, n]
            weighted += sums[3, n]
        if total <= 0.0:
            return False
        fallback = weighted / total
    wall_ux = ux[n_mobile] if n_total > n_mobile else 0.0
    nodal_fields(sums[0], sums[1], sums[2], sums[3], sums[4], control_volume, fallback,
                 wall_ux, nx, phi_min, phi_max, empty_fraction,
                 nodal[0], nodal[1], nodal[2], nodal[3])  # fmt: skip
    return True


@njit(cache=True)
def seepage_force(
    x: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    n_mobile: int,
    water_level: float,
    dx: float,
    dz: float,
    nx: int,
    nz_cells: int,
    grad_x: np.ndarray,
    grad_z: np.ndarray,
    porosity: np.ndarray,
    fx_out: np.ndarray,
    fz_out: np.ndarray,
) -> None:
    """Seepage force F = −V ∇P' / (1 − φ) on each mobile grain (docs/physics.md §2, last term).

    ``∇P'`` and ``φ`` are interpolated bilinearly from the nodal fields ``grad_x``,
    ``grad_z`` and ``porosity`` (flat, row-major) to the grain centre, with the weights of
    `grains_to_grid`. Entries ``[n_mobile, len(fx_out))`` (wall grains) and grains whose
    centre is above the water level get zero. The outputs are overwritten, not added to.

    Parameters
    ----------
    x, z, r : numpy.ndarray
        Grain centres and radii (m).
    n_mobile : int
        Number of mobile grains (the first n_mobile entries).
    water_level, dx, dz : float
        Grid geometry (m).
    nx, nz_cells : int
        Grid size.
    grad_x, grad_z, porosity : numpy.ndarray
        Flat nodal ∂P'/∂x, ∂P'/∂z (Pa/m) and clamped porosity.
    fx_out, fz_out : numpy.ndarray
        Outputs (N), length ≥ n_mobile.
    """
    inv_dx = 1.0 / dx
    inv_dz = 1.0 / dz
    fx_out[n_mobile:] = 0.0
    fz_out[n_mobile:] = 0.0
    for k in range(n_mobile):
        zk = z[k]
        i0, j0, fx, fz = _cell(x[k], zk, inv_dx, inv_dz, nx, nz_cells)
        i1 = 0 if i0 + 1 == nx else i0 + 1
        n00 = j0 * nx + i0
        n01 = j0 * nx + i1
        n10 = (j0 + 1) * nx + i0
        n11 = (j0 + 1) * nx + i1
        w00 = (1.0 - fx) * (1.0 - fz)
        w01 = fx * (1.0 - fz)
        w10 = (1.0 - fx) * fz
        w11 = fx * fz
        gx = w00 * grad_x[n00] + w01 * grad_x[n01] + w10 * grad_x[n10] + w11 * grad_x[n11]
        gz = w00 * grad_z[n00] + w01 * grad_z[n01] + w10 * grad_z[n10] + w11 * grad_z[n11]
        phi = w00 * porosity[n00] + w01 * porosity[n01] + w10 * porosity[n10] + w11 * porosity[n11]
        rk = r[k]
        factor = -((4.0 / 3.0 * math.pi) * (rk * rk * rk)) / (1.0 - phi)
        factor = 0.0 if zk > water_level else factor  # dry grain: no seepage force
        fx_out[k] = factor * gx
        fz_out[k] = factor * gz


def interpolate_nodal(
    grid: FluidGrid, field: np.ndarray, x: np.ndarray, z: np.ndarray
) -> np.ndarray:
    """Bilinear interpolation of a nodal field to points (x, z), the kernels' weights.

    A NumPy helper for tests and diagnostics.

    Parameters
    ----------
    grid : FluidGrid
    field : numpy.ndarray
        Nodal values, shape ``grid.shape`` (or flat).
    x, z : numpy.ndarray
        Points (m); x is wrapped periodically, z clamped to [0, water_level].

    Returns
    -------
    numpy.ndarray
        Interpolated values at the points.
    """
    nx, nzc = grid.nx, grid.nz_cells
    f = np.asarray(field, dtype=np.float64).reshape(-1)
    t = np.asarray(x, dtype=np.float64) / grid.dx
    t = t - nx * np.floor(t / nx)
    i0 = t.astype(np.int64)
    fx = t - i0
    i0[i0 >= nx] = 0
    i1 = (i0 + 1) % nx
    s = np.clip(np.asarray(z, dtype=np.float64) / grid.dz, 0.0, nzc)
    j0 = np.minimum(s.astype(np.int64), nzc - 1)
    fz = s - j0
    return (
        (1 - fx) * (1 - fz) * f[j0 * nx + i0]
        + fx * (1 - fz) * f[j0 * nx + i1]
        + (1 - fx) * fz * f[(j0 + 1) * nx + i0]
        + fx * fz * f[(j0 + 1) * nx + i1]
    )
