"""Horizontally averaged sub-layer fields and layer scalars sampled from the grain state."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from liqsim.grains.neighbors import periodic_dx


def layer_mean_porosity(volume, n_mobile, width, d_mean, surface):
    """The layer's mean porosity between the wall line and the surface (the result file's
    ``mean_porosity``): the mobile grains and the wall's upper half-grains in a slab of the
    cell's thickness d_mean (monolayer); 1 when there is no surface."""
    if not surface > 0:
        return 1.0
    solid = volume[:n_mobile].sum() + 0.5 * volume[n_mobile:].sum()
    return 1.0 - solid / (width * d_mean * surface)


@njit(cache=True, inline="always")
def sphere_slab_volume(zc, r, z1, z2):
    """Volume of a sphere (centre height zc, radius r) between the planes z1 < z2.

    V = π [r² (b − a) − ((b − zc)³ − (a − zc)³)/3] with a, b the slab clipped to the sphere.
    """
    a = max(z1, zc - r)
    b = min(z2, zc + r)
    if b <= a:
        return 0.0
    return math.pi * (r * r * (b - a) - ((b - zc) ** 3 - (a - zc) ** 3) / 3.0)


@njit(cache=True)
def sublayer_fields(x, z, vx, vz, r, n_mobile, bin_height, n_bins):
    """Per sub-layer: solid volume, grain count and volume-weighted mean grain velocity.

    Solid volume is the exact sphere-slab intersection, so a grain straddling two
    sub-layers counts in both. Wall half-grains (centres on z = 0) enter the lowest
    sub-layer with their upper half only: the domain starts at the wall line.
    Velocities and counts go by grain centre, mobile grains only.
    """
    n_total = x.shape[0]
    solid = np.zeros(n_bins)
    vol_c = np.zeros(n_bins)
    mom_x = np.zeros(n_bins)
    mom_z = np.zeros(n_bins)
    count = np.zeros(n_bins, dtype=np.int32)
    top = n_bins * bin_height
    for i in range(n_total):
        lo = max(0, int(math.floor((z[i] - r[i]) / bin_height)))
        hi = min(n_bins - 1, int(math.floor((z[i] + r[i]) / bin_height)))
        for b in range(lo, hi + 1):
            solid[b] += sphere_slab_volume(z[i], r[i], b * bin_height, (b + 1) * bin_height)
        if i < n_mobile and 0.0 <= z[i] < top:
            b = int(z[i] / bin_height)
            v = r[i] ** 3
            vol_c[b] += v
            mom_x[b] += v * vx[i]
            mom_z[b] += v * vz[i]
            count[b] += 1
    u_x = np.zeros(n_bins)
    u_z = np.zeros(n_bins)
    for b in range(n_bins):
        if vol_c[b] > 0.0:
            u_x[b] = mom_x[b] / vol_c[b]
            u_z[b] = mom_z[b] / vol_c[b]
    return solid, count, u_x, u_z


@njit(cache=True)
def contact_stress_planes(x, z, r, start, nbr, fn_store, ft_store, n_mobile, width, planes):
    """Horizontal and vertical contact force transmitted across each horizontal plane.

    For every contact whose grain centres lie on either side of a plane, the force the
    upper grain exerts on the lower one is summed: its x part is the shear force, minus
    its z part the compressive normal force (divide by the plane area for stresses).
    """
    n_planes = planes.shape[0]
    shear = np.zeros(n_planes)
    normal = np.zeros(n_planes)
    for i in range(n_mobile):
        for k in range(start[i], start[i + 1]):
            fn = fn_store[k]
            ft = ft_store[k]
            if fn == 0.0 and ft == 0.0:
                continue
            j = nbr[k]
            dx = periodic_dx(x[j] - x[i], width)
            dz = z[j] - z[i]
            d = math.sqrt(dx * dx + dz * dz)
            nx = dx / d
            nz = dz / d
            # force on i (from j): −F_n n + F_t t, t = (−n_z, n_x)
            fix = -fn * nx - ft * nz
            fiz = -fn * nz + ft * nx
            if z[i] < z[j]:
                lo_z, hi_z, sx, sz = z[i], z[j], fix, fiz
            else:
                lo_z, hi_z, sx, sz = z[j], z[i], -fix, -fiz
            for p in range(n_planes):
                if lo_z < planes[p] <= hi_z:
                    shear[p] += sx
                    normal[p] -= sz
    return shear, normal


@njit(cache=True)
def layer_scalars(x, z, vx, vz, w, r, mass, n_mobile, width, d_mean):
    """Kinetic energy (J) and surface height (m) of the mobile grains.

    The surface is where the solid fraction, resolved in slabs of d_mean/4 by exact
    sphere-slab volumes, falls to half its bulk value (the median over the slabs between
    one diameter above the wall and 1.5 diameters below the highest grain top). Unlike a
    highest-grain measure it is smooth in the grain positions and blind to the layer's
    horizontal motion, so settlement is not buried in surface-roughness noise.
    """
    ke = 0.0
    top = 0.0
    for i in range(n_mobile):
        inertia = 0.4 * mass[i] * r[i] * r[i]
        ke += 0.5 * mass[i] * (vx[i] * vx[i] + vz[i] * vz[i]) + 0.5 * inertia * w[i] * w[i]
        top = max(top, z[i] + r[i])
    h = 0.25 * d_mean
    n_slab = int(top / h) + 1
    solid = np.zeros(n_slab)
    for i in range(n_mobile):
        lo = max(0, int((z[i] - r[i]) / h))
        hi = min(n_slab - 1, int((z[i] + r[i]) / h))
        for b in range(lo, hi + 1):
            solid[b] += sphere_slab_volume(z[i], r[i], b * h, (b + 1) * h)
    b0 = int(d_mean / h)
    b1 = int((top - 1.5 * d_mean) / h)
    if b1 <= b0:
        b0, b1 = 0, n_slab
    bulk = np.median(solid[b0:b1])
    if bulk <= 0.0:
        return ke, top
    half = 0.5 * bulk
    for b in range(n_slab - 1, -1, -1):
        if solid[b] >= half:
            # interpolate between slab centres b and b + 1
            s_hi = solid[b + 1] if b + 1 < n_slab else 0.0
            frac = (solid[b] - half) / (solid[b] - s_hi) if solid[b] > s_hi else 0.0
            return ke, (b + 0.5 + frac) * h
    return ke, top
