"""Loops of the pressure equation's discrete operators (numba; `liqsim.fluid.pressure` wraps them).

Each computes exactly what its vectorised NumPy form computed, the same operations in the
same order (bit-identical results), without the temporaries and per-call overhead that
dominated a coupled update at soft contacts (docs/performance.md).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from liqsim.fluid.solvers import band_cholesky_solve_permuted


@njit(cache=True)
def _net_inflow(p, tx, tz, q):
    """`net_inflow` as one loop (the operations and their order of the vectorised form:
    fx = T_x (P_{i+1} − P_i), q = fx_i − fx_{i−1} + fz_j − fz_{j−1})."""
    nzn, nx = p.shape
    for j in range(nzn):
        for i in range(nx):
            ir = i + 1 if i + 1 < nx else 0
            il = i - 1 if i > 0 else nx - 1
            il_r = i  # right neighbour of il
            v = tx[j, i] * (p[j, ir] - p[j, i]) - tx[j, il] * (p[j, il_r] - p[j, il])
            if j < nzn - 1:
                v += tz[j, i] * (p[j + 1, i] - p[j, i])
            if j > 0:
                v -= tz[j - 1, i] * (p[j, i] - p[j - 1, i])
            q[j, i] = v


@njit(cache=True)
def _solid_flux_source(ux, uz, row_height, dx, s):
    """`solid_flux_source` as one loop: x faces ½(u_i + u_{i+1}) h_j, z faces ½(u_j + u_{j+1}) dx
    (the operations and their order of the vectorised form)."""
    nzn, nx = ux.shape
    for j in range(nzn):
        h = row_height[j]
        for i in range(nx):
            ir = i + 1 if i + 1 < nx else 0
            il = i - 1 if i > 0 else nx - 1
            v = 0.5 * (ux[j, i] + ux[j, ir]) * h - 0.5 * (ux[j, il] + ux[j, i]) * h
            if j < nzn - 1:
                v += 0.5 * (uz[j, i] + uz[j + 1, i]) * dx
            if j > 0:
                v -= 0.5 * (uz[j - 1, i] + uz[j, i]) * dx
            if j == nzn - 1:
                v += uz[j, i] * dx
            s[j, i] = v


@njit(cache=True)
def _pressure_gradient(p, dx, dz, gx, gz):
    nzn, nx = p.shape
    for j in range(nzn):
        for i in range(nx):
            ir = i + 1 if i + 1 < nx else 0
            il = i - 1 if i > 0 else nx - 1
            gx[j, i] = (p[j, ir] - p[j, il]) / (2.0 * dx)
            if j == 0:
                gz[j, i] = 0.0
            elif j < nzn - 1:
                gz[j, i] = (p[j + 1, i] - p[j - 1, i]) / (2.0 * dz)
            else:
                gz[j, i] = (3.0 * p[j, i] - 4.0 * p[j - 1, i] + p[j - 2, i]) / (2.0 * dz)


@njit(cache=True)
def _backward_euler_step(
    p_old, s, storage, tx, tz, dt, top, factor, perm, p_new, change, outflow
):  # fmt: skip
    """(M/Δt + K) P^{n+1} = M/Δt P^n + b(g) − S with the band factor of the matrix, then the
    step's balance terms, as `PressureSolver.step` and `_record` compute them for θ = 1.
    `perm`: the factor's numbering of the unknowns (`BandedCholesky`)."""
    nzn, nx = p_old.shape
    nzc = nzn - 1
    rhs = np.empty(nzc * nx)
    for j in range(nzc):
        for i in range(nx):
            rhs[j * nx + i] = storage[j, i] / dt * p_old[j, i] - s[j, i]
    for i in range(nx):
        rhs[(nzc - 1) * nx + i] += 1.0 * tz[nzc - 1, i] * top
    x = band_cholesky_solve_permuted(factor, perm, rhs)
    for j in range(nzc):
        for i in range(nx):
            p_new[j, i] = x[j * nx + i]
    for i in range(nx):
        p_new[nzc, i] = top
    for j in range(nzn):
        for i in range(nx):
            change[j, i] = storage[j, i] * (p_new[j, i] - p_old[j, i]) / dt
    # inflow of the top row (θ = 1: the new level's), as `net_inflow` computes it
    j = nzc
    for i in range(nx):
        ir = i + 1 if i + 1 < nx else 0
        il = i - 1 if i > 0 else nx - 1
        v = tx[j, i] * (p_new[j, ir] - p_new[j, i]) - tx[j, il] * (p_new[j, i] - p_new[j, il])
        v -= tz[j - 1, i] * (p_new[j, i] - p_new[j - 1, i])
        outflow[i] = 1.0 * v - s[j, i] - change[j, i]


@njit(cache=True)
def _face_transmissibilities(kappa, viscosity, row_height, dx, dz, tx, tz):
    """`face_transmissibilities` as one loop: T = 2 k k' / (k + k') · length / distance with
    k = κ/η (the operations and their order of the vectorised form)."""
    nzn, nx = kappa.shape
    for j in range(nzn):
        hx = row_height[j] / dx
        for i in range(nx):
            ir = i + 1 if i + 1 < nx else 0
            k = kappa[j, i] / viscosity
            kr = kappa[j, ir] / viscosity
            tx[j, i] = 2.0 * k * kr / (k + kr) * hx
    zx = dx / dz
    for j in range(nzn - 1):
        for i in range(nx):
            k0 = kappa[j, i] / viscosity
            k1 = kappa[j + 1, i] / viscosity
            tz[j, i] = 2.0 * k0 * k1 / (k0 + k1) * zx


@njit(cache=True)
def _matrix_values(diagonal, theta, tx, tz, perm, data):
    """CSR values of diag(diagonal) + θ K in `MatrixPattern`'s order (diagonal, x faces twice,
    z faces twice, then permuted into CSR order), the vectorised form's arithmetic."""
    nzc, nx = tz.shape
    n = nzc * nx
    m = (nzc - 1) * nx
    v = np.empty(3 * n + 2 * m)
    for j in range(nzc):
        for i in range(nx):
            il = i - 1 if i > 0 else nx - 1
            q = j * nx + i
            d = theta * (tx[j, i] + tx[j, il] + tz[j, i])
            if j > 0:
                d += theta * tz[j - 1, i]
            v[q] = diagonal[q] + d
            off = -theta * tx[j, i]
            v[n + q] = off
            v[2 * n + q] = off
            if j < nzc - 1:
                offz = -theta * tz[j, i]
                v[3 * n + q] = offz
                v[3 * n + m + q] = offz
    for k in range(data.shape[0]):
        data[k] = v[perm[k]]
