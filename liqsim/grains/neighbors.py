"""Contact search: a cell list feeding a Verlet neighbour list with skin, O(N) per rebuild.

The list is a half list in CSR form over mobile grains i: neighbours j > i (mobile, or wall
grains, whose indices follow the mobile ones) closer than r_i + r_j + skin. Each entry
carries the tangential spring history ξ of that pair, handed over at every rebuild.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def periodic_dx(dx, width):
    """Minimum-image horizontal separation in a box periodic in x with period `width`."""
    return dx - width * math.floor(dx / width + 0.5)


@njit(cache=True, inline="always")
def near_dx(dx, width):
    """`periodic_dx` for two points both in [0, width): |dx| < width, so one branch does.

    Equal to `periodic_dx` (no floor, no division) except, at most, for a separation within
    rounding of exactly width/2, far beyond any contact or skin distance.
    """
    if dx > 0.5 * width:
        return dx - width
    if dx < -0.5 * width:
        return dx + width
    return dx


@njit(cache=True)
def _cells(x, z, n_total, width, cell, zmin, ncx, ncz):
    cell_of = np.empty(n_total, dtype=np.int64)
    count = np.zeros(ncx * ncz + 1, dtype=np.int64)
    for i in range(n_total):
        cx = int(x[i] / width * ncx)
        if cx >= ncx:
            cx = ncx - 1
        elif cx < 0:
            cx = 0
        cz = int((z[i] - zmin) / cell)
        if cz >= ncz:
            cz = ncz - 1
        elif cz < 0:
            cz = 0
        c = cz * ncx + cx
        cell_of[i] = c
        count[c + 1] += 1
    for c in range(ncx * ncz):
        count[c + 1] += count[c]
    items = np.empty(n_total, dtype=np.int64)
    fill = count[:-1].copy()
    for i in range(n_total):
        c = cell_of[i]
        items[fill[c]] = i
        fill[c] += 1
    return cell_of, count, items


@njit(cache=True)
def build_neighbor_list(x, z, r, n_mobile, width, skin, old_start, old_nbr, old_xi):
    """Verlet list (CSR) of pairs within r_i + r_j + skin, with ξ carried over from the old list.

    Returns (start, nbr, xi). Cost O(N): each grain scans the 3x3 surrounding cells of a
    cell list whose cells are at least 2 r_max + skin wide.
    """
    n_total = x.shape[0]
    rmax = 0.0
    zmin = z[0]
    zmax = z[0]
    for i in range(n_total):
        rmax = max(rmax, r[i])
        zmin = min(zmin, z[i])
        zmax = max(zmax, z[i])
    cell = 2.0 * rmax + skin
    ncx = max(1, int(width / cell))
    ncz = max(1, int((zmax - zmin) / cell) + 1)
    cell_of, cstart, items = _cells(x, z, n_total, width, cell, zmin, ncx, ncz)
    # x-offsets of neighbouring cells without repeats when the box holds fewer than 3 cells
    if ncx >= 3:
        offs = np.array([-1, 0, 1])
    elif ncx == 2:
        offs = np.array([0, 1])
    else:
        offs = np.array([0])
    counts = np.zeros(n_mobile + 1, dtype=np.int64)
    for sweep in range(2):
        if sweep == 1:
            for i in range(n_mobile):
                counts[i + 1] += counts[i]
            nbr = np.empty(counts[n_mobile], dtype=np.int64)
            xi = np.zeros(counts[n_mobile])
            fill = counts[:-1].copy()
        for i in range(n_mobile):
            c = cell_of[i]
            cx0 = c % ncx
            cz0 = c // ncx
            for dcz in range(-1, 2):
                cz = cz0 + dcz
                if cz < 0 or cz >= ncz:
                    continue
                for o in offs:
                    cx = (cx0 + o) % ncx
                    cc = cz * ncx + cx
                    for p in range(cstart[cc], cstart[cc + 1]):
                        j = items[p]
                        if j <= i:
                            continue
                        dx = periodic_dx(x[j] - x[i], width)
                        dz = z[j] - z[i]
                        reach = r[i] + r[j] + skin
                        if dx * dx + dz * dz < reach * reach:
                            if sweep == 0:
                                counts[i + 1] += 1
                            else:
                                k = fill[i]
                                nbr[k] = j
                                # hand over the tangential history of a persisting pair
                                for q in range(old_start[i], old_start[i + 1]):
                                    if old_nbr[q] == j:
                                        xi[k] = old_xi[q]
                                        break
                                fill[i] += 1
    return counts, nbr, xi


def empty_list(n_mobile: int):
    """A neighbour list with no pairs (before the first build)."""
    return np.zeros(n_mobile + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0)
