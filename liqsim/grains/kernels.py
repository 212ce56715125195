"""DEM time stepping: forces over the neighbour list and velocity-Verlet, many steps per call.

Plain array functions (docs/architecture.md habit 2): indices [0, n_mobile) are mobile grains,
[n_mobile, n_total) the glued wall half-grains (infinite mass, no rotation, z = 0).
Rotation is about the y axis (out of the x-z plane): a point at offset (ox, oz) from the
centre moves at ω (oz, −ox), and a force F there gives the torque oz F_x − ox F_z.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from liqsim.grains.contact import contact_force
from liqsim.grains.neighbors import build_neighbor_list, periodic_dx
from liqsim.grains.wall import wall_motion

# below this many mobile grains per thread, the per-step thread barriers cost more than the
# parallel work saves (docs/performance.md)
MIN_GRAINS_PER_THREAD = 1000


@njit(cache=True, inline="always")
def immersed_volume(z, r, volume, water_level):
    """Volume of a sphere below the water level: the full volume, a cap, or zero.

    Spherical cap of height h = water_level − (z − r): V = π h² (3r − h) / 3 (docs/physics.md §1).
    """
    h = water_level - (z - r)
    if h <= 0.0:
        return 0.0
    if h >= 2.0 * r:
        return volume
    return math.pi * h * h * (3.0 * r - h) / 3.0


@njit(cache=True)
def chunk_plan(start, nbr, n_mobile, n_chunks):
    """Split mobile grains into contiguous index chunks of about equal contact-list length.

    A chunk adds each pair's reaction directly to grain j when j lies in the same chunk;
    pairs whose j lies in a later chunk ("cross" pairs, few when grains are spatially
    sorted) store the reaction per contact, and a serial pass adds it after the parallel
    loop. That keeps the parallel force loop free of write races and its summation order
    fixed for a given thread count (reproducible results).
    """
    bounds = np.empty(n_chunks + 1, dtype=np.int64)
    total = start[n_mobile]
    i = 0
    for c in range(n_chunks):
        target = (total * c) // n_chunks
        while i < n_mobile and start[i] < target:
            i += 1
        bounds[c] = i
    bounds[n_chunks] = n_mobile
    cross = np.empty(nbr.shape[0], dtype=np.int64)
    q = 0
    for c in range(n_chunks):
        for i in range(bounds[c], bounds[c + 1]):
            for k in range(start[i], start[i + 1]):
                if bounds[c + 1] <= nbr[k] < n_mobile:
                    cross[q] = k
                    q += 1
    return bounds, cross[:q].copy()


@njit(cache=True)
def _chunk_forces(
    lo, hi, x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level, fx, fz, tq,
):  # fmt: skip
    """Forces of the grains lo..hi−1 and of their pairs; returns the largest overlap / radius.

    m du/dt = m g − V_imm ρ_f g + Σ_j F_ij + F_ext (docs/physics.md §2; F_ext is the seepage force).
    Reactions on grains j ≥ hi are stored per contact in (cfx, cfz, ctq) for `_add_cross`.
    Forces on wall grains are not accumulated (the wall's motion is prescribed).
    """
    for i in range(lo, hi):
        fx[i] = ext_fx[i]
        fz[i] = ext_fz[i] - mass[i] * gravity
        tq[i] = 0.0
        if rho_f > 0.0:
            fz[i] += rho_f * gravity * immersed_volume(z[i], r[i], volume[i], water_level)
    max_overlap = 0.0
    for i in range(lo, hi):
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            dx = periodic_dx(x[j] - x[i], width)
            dz = z[j] - z[i]
            rs = r[i] + r[j]
            d2 = dx * dx + dz * dz
            if d2 >= rs * rs:
                xi[k] = 0.0  # contact open: history dropped
                fn_store[k] = 0.0
                ft_store[k] = 0.0
                if j >= hi and j < n_mobile:
                    cfx[k] = 0.0
                    cfz[k] = 0.0
                    ctq[k] = 0.0
                continue
            d = math.sqrt(d2)
            nx = dx / d
            nz = dz / d
            delta = rs - d
            # contact-point velocity of i relative to j (i's point at +r_i n, j's at −r_j n)
            vcx = (vx[i] + w[i] * r[i] * nz) - (vx[j] - w[j] * r[j] * nz)
            vcz = (vz[i] - w[i] * r[i] * nx) - (vz[j] + w[j] * r[j] * nx)
            tx = -nz
            tz = nx
            vn = vcx * nx + vcz * nz
            vt = vcx * tx + vcz * tz
            m_eff = 1.0 / (inv_m[i] + inv_m[j])
            fn, ft, xi[k] = contact_force(delta, vn, vt, xi[k], m_eff, kn, kt, gamma, mu, dt)
            fn_store[k] = fn
            ft_store[k] = ft
            # force on i: −F_n n + F_t t; equal and opposite on j
            fix = -fn * nx + ft * tx
            fiz = -fn * nz + ft * tz
            lever = nz * fix - nx * fiz
            fx[i] += fix
            fz[i] += fiz
            tq[i] += r[i] * lever
            if j < hi:
                fx[j] -= fix
                fz[j] -= fiz
                tq[j] += r[j] * lever
            elif j < n_mobile:
                cfx[k] = -fix
                cfz[k] = -fiz
                ctq[k] = r[j] * lever
            ov = delta / min(r[i], r[j])
            if ov > max_overlap:
                max_overlap = ov
    return max_overlap


@njit(cache=True, parallel=True)
def _forces_threads(
    bounds, chunk_overlap, x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level, fx, fz, tq,
):  # fmt: skip
    for c in prange(bounds.shape[0] - 1):
        chunk_overlap[c] = _chunk_forces(
            bounds[c], bounds[c + 1], x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
            start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level, fx, fz, tq,
        )  # fmt: skip


@njit(cache=True)
def compute_forces(
    x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, bounds, cross, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level,
    fx, fz, tq, threads,
):  # fmt: skip
    """Total force and torque on every mobile grain; returns the largest overlap / radius.

    Chunks run on threads when `threads` is true, else one after the other; either way the
    cross-chunk reactions are added afterwards in a fixed order.
    """
    n_chunks = bounds.shape[0] - 1
    chunk_overlap = np.zeros(n_chunks)
    if threads:
        _forces_threads(
            bounds, chunk_overlap, x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
            start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level, fx, fz, tq,
        )  # fmt: skip
    else:
        for c in range(n_chunks):
            chunk_overlap[c] = _chunk_forces(
                bounds[c], bounds[c + 1], x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx,
                ext_fz, start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
                n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level, fx, fz, tq,
            )  # fmt: skip
    for q in range(cross.shape[0]):
        k = cross[q]
        j = nbr[k]
        fx[j] += cfx[k]
        fz[j] += cfz[k]
        tq[j] += ctq[k]
    return chunk_overlap.max()


@njit(cache=True)
def _chunk_drift(
    lo, hi, dt, x, z, vx, vz, w, ax, az, aw, vpx, vpz, vpw, disp_x, disp_z, x_ref, z_ref, width
):  # fmt: skip
    """Half-kick and drift of grains lo..hi−1; returns their largest squared displacement
    since the last neighbour-list build."""
    m_d2 = 0.0
    for i in range(lo, hi):
        hx = vx[i] + 0.5 * dt * ax[i]
        hz = vz[i] + 0.5 * dt * az[i]
        hw = w[i] + 0.5 * dt * aw[i]
        vpx[i] = hx + 0.5 * dt * ax[i]
        vpz[i] = hz + 0.5 * dt * az[i]
        vpw[i] = hw + 0.5 * dt * aw[i]
        vx[i] = hx
        vz[i] = hz
        w[i] = hw
        x[i] += dt * hx
        z[i] += dt * hz
        disp_x[i] += dt * hx
        disp_z[i] += dt * hz
        if x[i] >= width:
            x[i] -= width
        elif x[i] < 0.0:
            x[i] += width
        ddx = periodic_dx(x[i] - x_ref[i], width)
        ddz = z[i] - z_ref[i]
        d2 = ddx * ddx + ddz * ddz
        if d2 > m_d2:
            m_d2 = d2
    return m_d2


@njit(cache=True, parallel=True)
def _drift_threads(
    bounds, chunk_d2, dt, x, z, vx, vz, w, ax, az, aw, vpx, vpz, vpw, disp_x, disp_z,
    x_ref, z_ref, width,
):  # fmt: skip
    for c in prange(bounds.shape[0] - 1):
        chunk_d2[c] = _chunk_drift(
            bounds[c], bounds[c + 1], dt, x, z, vx, vz, w, ax, az, aw, vpx, vpz, vpw,
            disp_x, disp_z, x_ref, z_ref, width,
        )  # fmt: skip


@njit(cache=True)
def _chunk_kick(lo, hi, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia):
    """Second half-kick of grains lo..hi−1 with the new accelerations."""
    for i in range(lo, hi):
        ax[i] = fx[i] * inv_m[i]
        az[i] = fz[i] * inv_m[i]
        aw[i] = tq[i] * inv_inertia[i]
        vx[i] += 0.5 * dt * ax[i]
        vz[i] += 0.5 * dt * az[i]
        w[i] += 0.5 * dt * aw[i]


@njit(cache=True, parallel=True)
def _kick_threads(bounds, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia):
    for c in prange(bounds.shape[0] - 1):
        _chunk_kick(bounds[c], bounds[c + 1], dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m,
                    inv_inertia)  # fmt: skip


@njit(cache=True)
def forces_once(
    x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store,
    n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level,
    fx, fz, tq, n_chunks,
):  # fmt: skip
    """`compute_forces` with its own chunk plan, for a single evaluation outside `advance`."""
    bounds, cross = chunk_plan(start, nbr, n_mobile, n_chunks)
    k = nbr.shape[0]
    return compute_forces(
        x, z, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
        start, nbr, xi, fn_store, ft_store, bounds, cross, np.zeros(k), np.zeros(k), np.zeros(k),
        n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level,
        fx, fz, tq, False,
    )  # fmt: skip


@njit(cache=True)
def advance(
    n_steps, t, dt,
    x, z, vx, vz, w, ax, az, aw,
    r, inv_m, inv_inertia, mass, volume, ext_fx, ext_fz, wall_x0,
    start, nbr, xi, fn_store, ft_store,
    x_ref, z_ref, wall_ref, disp_x, disp_z,
    n_mobile, width, skin, kn, kt, gamma, mu, gravity, rho_f, water_level,
    code, amplitude, omega, t_start, x_start, rec_t, rec_x, n_chunks, overlap_limit,
):  # fmt: skip
    """Advance the grains `n_steps` velocity-Verlet steps of `dt` from time `t`.

    Half-kick, drift, force, half-kick. Velocity-dependent forces (dashpot, tangential
    slip) use the predicted end-of-step velocity v_n + Δt a_n rather than the half-step
    one: over random contact-onset phases its mean restitution bias at dt_factor 0.1 is
    0.3% against 0.8% (docs/verification.md). The dashpot force jumps at contact onset, so
    a single collision's error is first order in Δt whatever the predictor. The Verlet list
    is rebuilt inside the loop whenever a pair could have closed the skin (2 max
    displacement > skin, wall displacement counted).

    `n_chunks` (the thread count) fixes the force-summation order: same count, same result.
    Layers of fewer than MIN_GRAINS_PER_THREAD grains per thread run on one thread.
    The loop stops early when an overlap exceeds `overlap_limit` (as a fraction of the
    smaller radius) or turns non-finite: the step is beyond the contact law's stable range.

    Returns (steps_done, t, start, nbr, xi, fn_store, ft_store, wall_ref, max_overlap,
    n_rebuilds, wall_x, wall_u); arrays are returned because a rebuild replaces them.
    """
    n_total = x.shape[0]
    n_wall = n_total - n_mobile
    # threads pay only when each chunk holds enough grains to hide the per-step barriers
    threads = n_chunks > 1 and n_mobile >= MIN_GRAINS_PER_THREAD * n_chunks
    if not threads:
        n_chunks = 1
    bounds, cross = chunk_plan(start, nbr, n_mobile, n_chunks)
    cfx = np.zeros(nbr.shape[0])
    cfz = np.zeros(nbr.shape[0])
    ctq = np.zeros(nbr.shape[0])
    chunk_d2 = np.zeros(n_chunks)
    vpx = np.empty(n_total)
    vpz = np.empty(n_total)
    vpw = np.empty(n_total)
    fx = np.empty(n_total)
    fz = np.empty(n_total)
    tq = np.empty(n_total)
    max_overlap = 0.0
    n_rebuilds = 0
    wall_x = 0.0
    wall_u = 0.0
    steps_done = 0
    for _step in range(n_steps):
        t_new = t + dt
        wall_x, wall_u = wall_motion(t_new, code, amplitude, omega, t_start, x_start, rec_t, rec_x)
        # half-kick and drift of mobile grains
        if threads:
            _drift_threads(
                bounds, chunk_d2, dt, x, z, vx, vz, w, ax, az, aw, vpx, vpz, vpw, disp_x, disp_z,
                x_ref, z_ref, width,
            )  # fmt: skip
        else:
            chunk_d2[0] = _chunk_drift(
                0, n_mobile, dt, x, z, vx, vz, w, ax, az, aw, vpx, vpz, vpw, disp_x, disp_z,
                x_ref, z_ref, width,
            )  # fmt: skip
        max_d2 = chunk_d2.max()
        # the wall: prescribed horizontal motion, vertically fixed
        for k in range(n_wall):
            j = n_mobile + k
            xw = wall_x0[k] + wall_x
            xw -= width * math.floor(xw / width)
            x[j] = xw
            vx[j] = wall_u
            vpx[j] = wall_u
            vpz[j] = 0.0
            vpw[j] = 0.0
        dmax = math.sqrt(max_d2)
        dwall = math.fabs(wall_x - wall_ref)
        # a pair can have closed the skin: two mobile grains each moving dmax, or a mobile
        # grain and the wall
        if 2.0 * dmax > skin or dmax + dwall > skin:
            start, nbr, xi = build_neighbor_list(x, z, r, n_mobile, width, skin, start, nbr, xi)
            fn_store = np.zeros(nbr.shape[0])
            ft_store = np.zeros(nbr.shape[0])
            bounds, cross = chunk_plan(start, nbr, n_mobile, n_chunks)
            cfx = np.zeros(nbr.shape[0])
            cfz = np.zeros(nbr.shape[0])
            ctq = np.zeros(nbr.shape[0])
            for i in range(n_mobile):
                x_ref[i] = x[i]
                z_ref[i] = z[i]
            wall_ref = wall_x
            n_rebuilds += 1
        ov = compute_forces(
            x, z, vpx, vpz, vpw, r, inv_m, mass, volume, ext_fx, ext_fz,
            start, nbr, xi, fn_store, ft_store, bounds, cross, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, mu, dt, gravity, rho_f, water_level,
            fx, fz, tq, threads,
        )  # fmt: skip
        if ov > max_overlap:
            max_overlap = ov
        if not ov <= overlap_limit:  # runaway overlap or a non-finite state: stop here
            max_overlap = ov
            t = t_new
            steps_done = _step + 1
            break
        # second half-kick
        if threads:
            _kick_threads(bounds, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia)
        else:
            _chunk_kick(0, n_mobile, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia)
        t = t_new
        steps_done = _step + 1
    return (
        steps_done,
        t,
        start,
        nbr,
        xi,
        fn_store,
        ft_store,
        wall_ref,
        max_overlap,
        n_rebuilds,
        wall_x,
        wall_u,
    )
