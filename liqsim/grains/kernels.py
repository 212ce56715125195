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

from liqsim.grains.contact import contact_force, rolling_torque
from liqsim.grains.neighbors import build_neighbor_list, near_dx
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


@njit(cache=True, inline="always")
def body_forces(i, zi, r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level, fx, fz, tq):
    """Grain i's forces before its contacts: F_ext − m g + ρ_f g V_imm (docs/physics.md §2)."""
    fx[i] = ext_fx[i]
    fz[i] = ext_fz[i] - mass[i] * gravity
    tq[i] = 0.0
    if rho_f > 0.0:
        fz[i] += rho_f * gravity * immersed_volume(zi, r[i], volume[i], water_level)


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
    if n_chunks == 1:  # no later chunk: no cross pairs
        return bounds, np.empty(0, dtype=np.int64)
    cross = np.empty(nbr.shape[0], dtype=np.int64)
    q = 0
    for c in range(n_chunks):
        for i in range(bounds[c], bounds[c + 1]):
            for k in range(start[i], start[i + 1]):
                if bounds[c + 1] <= nbr[k] < n_mobile:
                    cross[q] = k
                    q += 1
    return bounds, cross[:q].copy()


# error_model="numpy": a float division by zero gives inf/NaN (caught by the overlap check
# of `advance`) instead of a Python exception, which drops a test and branch per division in
# the pair loop: the hpp step is ~4% faster, bit for bit the same (docs/performance.md)
@njit(cache=True, error_model="numpy")
def _chunk_forces(
    lo, hi, x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
    fx, fz, tq, store, init,
):  # fmt: skip
    """Forces of the grains lo..hi−1 and of their pairs; returns the largest overlap / radius.

    m du/dt = m g − V_imm ρ_f g + Σ_j F_ij + F_ext (docs/physics.md §2; F_ext is the seepage force).
    (vx, vz, w) are the velocities the dashpots use, (sx, sz, sw) those whose product with
    Δt is the step's displacement, which the tangential springs accumulate (in `advance`
    the predicted end-of-step and the half-step velocities; the same arrays elsewhere).
    Reactions on grains j ≥ hi are stored per contact in (cfx, cfz, ctq) for the serial
    pass of `compute_forces`. Forces on wall grains are not accumulated (the wall's motion
    is prescribed). The per-contact F_n, F_t (`fn_store`, `ft_store`, read by the output)
    are written only when `store` is true: `advance` asks for them on its last step.
    `init`: start each grain's sums from its body forces (`body_forces`); false where the
    caller has done so (`advance` does it in its drift pass, saving a pass over the grains).
    """
    if init:
        for i in range(lo, hi):
            body_forces(i, z[i], r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
                        fx, fz, tq)  # fmt: skip
    max_overlap = 0.0
    for i in range(lo, hi):
        xi_ = x[i]
        zi = z[i]
        ri = r[i]
        vxi = vx[i]
        vzi = vz[i]
        wri = w[i] * ri
        sxi = sx[i]
        szi = sz[i]
        swri = sw[i] * ri
        imi = inv_m[i]
        # i's sums held in registers; they already hold the reactions of pairs (i', i),
        # i' < i, so the summation order is that of adding into fx[i] directly
        fxi = fx[i]
        fzi = fz[i]
        tqi = tq[i]
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            dx = near_dx(x[j] - xi_, width)
            dz = z[j] - zi
            rj = r[j]
            rs = ri + rj
            d2 = dx * dx + dz * dz
            if d2 >= rs * rs:
                # contact open: history dropped (its stored force and cross-chunk reaction
                # were zeroed by `compute_forces`, which keeps this path one store long)
                xi[k] = 0.0
                continue
            d = math.sqrt(d2)
            nx = dx / d
            nz = dz / d
            delta = rs - d
            # contact-point velocity of i relative to j (i's point at +r_i n, j's at −r_j n)
            wrj = w[j] * rj
            vcx = (vxi + wri * nz) - (vx[j] - wrj * nz)
            vcz = (vzi - wri * nx) - (vz[j] + wrj * nx)
            tx = -nz
            tz = nx
            vn = vcx * nx + vcz * nz
            vt = vcx * tx + vcz * tz
            # the same with the velocities that moved the grains: the slip ξ accumulates
            swrj = sw[j] * rj
            scx = (sxi + swri * nz) - (sx[j] - swrj * nz)
            scz = (szi - swri * nx) - (sz[j] + swrj * nx)
            vs = scx * tx + scz * tz
            m_eff = 1.0 / (imi + inv_m[j])
            fn, ft, xi[k] = contact_force(
                delta, vn, vt, vs, xi[k], m_eff, kn, kt, gamma, gamma_t, mu, dt
            )
            if store:
                fn_store[k] = fn
                ft_store[k] = ft
            # force on i: −F_n n + F_t t; equal and opposite on j
            fix = -fn * nx + ft * tx
            fiz = -fn * nz + ft * tz
            lever = nz * fix - nx * fiz
            fxi += fix
            fzi += fiz
            tqi += ri * lever
            if j < hi:
                fx[j] -= fix
                fz[j] -= fiz
                tq[j] += rj * lever
            elif j < n_mobile:
                cfx[k] = -fix
                cfz[k] = -fiz
                ctq[k] = rj * lever
            # rolling resistance (`contact.rolling_friction`, off by default): a torque M on
            # i and −M on j, in a block of its own so that the law without it pays one
            # predictable branch per contact and sums exactly as before
            if mu_r > 0.0:
                m_r = rolling_torque(w[i] - w[j], fn, ri, rj, imi, inv_m[j], mu_r, dt)
                tqi += m_r
                if j < hi:
                    tq[j] -= m_r
                elif j < n_mobile:
                    ctq[k] -= m_r
            # largest overlap / smaller radius, dividing only for a new maximum
            rmin = ri if ri < rj else rj
            if delta >= max_overlap * rmin * (1.0 - 1e-12):  # margin for rounding
                ov = delta / rmin
                if ov > max_overlap:
                    max_overlap = ov
        fx[i] = fxi
        fz[i] = fzi
        tq[i] = tqi
    return max_overlap


@njit(cache=True, parallel=True)
def _forces_threads(
    bounds, chunk_overlap, x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
    fx, fz, tq, store, init,
):  # fmt: skip
    for c in prange(bounds.shape[0] - 1):
        chunk_overlap[c] = _chunk_forces(
            bounds[c], bounds[c + 1], x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass, volume,
            ext_fx, ext_fz, start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
            fx, fz, tq,
            store, init,
        )  # fmt: skip


@njit(cache=True)
def compute_forces(
    x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass, volume, ext_fx, ext_fz,
    start, nbr, xi, fn_store, ft_store, bounds, cross, cfx, cfz, ctq,
    n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
    fx, fz, tq, threads, store=True, chunk_overlap=None, init=True,
):  # fmt: skip
    """Total force and torque on every mobile grain; returns the largest overlap / radius.

    Chunks run on threads when `threads` is true, else one after the other; either way the
    cross-chunk reactions are added afterwards in a fixed order. `store`: write the
    per-contact F_n, F_t; `chunk_overlap`: scratch of length n_chunks (allocated if None);
    `init`: false when fx, fz, tq already hold the body forces (`_chunk_forces`).
    """
    n_chunks = bounds.shape[0] - 1
    if chunk_overlap is None:
        chunk_overlap = np.zeros(n_chunks)
    # what an open pair leaves: no stored force, no reaction on a later chunk's grain
    if store:
        for k in range(fn_store.shape[0]):
            fn_store[k] = 0.0
            ft_store[k] = 0.0
    for q in range(cross.shape[0]):
        k = cross[q]
        cfx[k] = 0.0
        cfz[k] = 0.0
        ctq[k] = 0.0
    if threads:
        _forces_threads(
            bounds, chunk_overlap, x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass, volume,
            ext_fx, ext_fz, start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
            fx, fz, tq,
            store, init,
        )  # fmt: skip
    else:
        for c in range(n_chunks):
            chunk_overlap[c] = _chunk_forces(
                bounds[c], bounds[c + 1], x, z, vx, vz, w, sx, sz, sw, r, inv_m, mass,
                volume, ext_fx, ext_fz, start, nbr, xi, fn_store, ft_store, cfx, cfz, ctq,
                n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
                fx, fz, tq,
                store, init,
            )  # fmt: skip
    for q in range(cross.shape[0]):
        k = cross[q]
        j = nbr[k]
        fx[j] += cfx[k]
        fz[j] += cfz[k]
        tq[j] += ctq[k]
    return chunk_overlap.max()


@njit(cache=True)
def _chunk_kick_drift(
    lo, hi, dt, kick, x, z, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia,
    vpx, vpz, vpw, track, disp_x, disp_z, x_ref, z_ref, width,
    r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
):  # fmt: skip
    """Grains lo..hi−1: the previous step's second half-kick (if `kick`), then this step's
    half-kick and drift, in one pass; returns their largest squared displacement since the
    last neighbour-list build.

    The two half-kicks are kept as two additions (not one full kick), so the arithmetic is
    exactly that of separate kick and drift passes. vp = v + Δt a is the predicted
    end-of-step velocity the dashpots use; the half-step velocity left in v moves the
    grains and the tangential springs. `track`: accumulate the displacement since
    the last fluid update (dpp only). Once a grain's old forces are read, its force sums
    are started from the body forces at its new position, which would otherwise take the
    force evaluation a pass of its own (7% of the DEM step, docs/performance.md).
    """
    h = 0.5 * dt
    m_d2 = 0.0
    for i in range(lo, hi):
        axi = ax[i]
        azi = az[i]
        awi = aw[i]
        vxi = vx[i]
        vzi = vz[i]
        wi = w[i]
        if kick:
            axi = fx[i] * inv_m[i]
            azi = fz[i] * inv_m[i]
            awi = tq[i] * inv_inertia[i]
            ax[i] = axi
            az[i] = azi
            aw[i] = awi
            vxi += h * axi
            vzi += h * azi
            wi += h * awi
        hx = vxi + h * axi
        hz = vzi + h * azi
        hw = wi + h * awi
        vpx[i] = hx + h * axi
        vpz[i] = hz + h * azi
        vpw[i] = hw + h * awi
        vx[i] = hx
        vz[i] = hz
        w[i] = hw
        sx = dt * hx
        sz = dt * hz
        xn = x[i] + sx
        zn = z[i] + sz
        if track:
            disp_x[i] += sx
            disp_z[i] += sz
        if xn >= width:
            xn -= width
        elif xn < 0.0:
            xn += width
        x[i] = xn
        z[i] = zn
        body_forces(i, zn, r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
                    fx, fz, tq)  # fmt: skip
        ddx = near_dx(xn - x_ref[i], width)
        ddz = zn - z_ref[i]
        d2 = ddx * ddx + ddz * ddz
        if d2 > m_d2:
            m_d2 = d2
    return m_d2


@njit(cache=True, parallel=True)
def _kick_drift_threads(
    bounds, chunk_d2, dt, kick, x, z, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia,
    vpx, vpz, vpw, track, disp_x, disp_z, x_ref, z_ref, width,
    r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
):  # fmt: skip
    for c in prange(bounds.shape[0] - 1):
        chunk_d2[c] = _chunk_kick_drift(
            bounds[c], bounds[c + 1], dt, kick, x, z, vx, vz, w, ax, az, aw, fx, fz, tq,
            inv_m, inv_inertia, vpx, vpz, vpw, track, disp_x, disp_z, x_ref, z_ref, width,
            r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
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
    n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
    fx, fz, tq, n_chunks,
):  # fmt: skip
    """`compute_forces` with its own chunk plan, for a single evaluation outside `advance`."""
    bounds, cross = chunk_plan(start, nbr, n_mobile, n_chunks)
    k = nbr.shape[0]
    return compute_forces(
        x, z, vx, vz, w, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
        start, nbr, xi, fn_store, ft_store, bounds, cross, np.zeros(k), np.zeros(k), np.zeros(k),
        n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
        fx, fz, tq, False, True, None,
    )  # fmt: skip


@njit(cache=True)
def advance(
    n_steps, t, dt,
    x, z, vx, vz, w, ax, az, aw,
    r, inv_m, inv_inertia, mass, volume, ext_fx, ext_fz, wall_x0,
    start, nbr, xi, fn_store, ft_store,
    x_ref, z_ref, wall_ref, disp_x, disp_z,
    n_mobile, width, skin, kn, kt, gamma, gamma_t, mu, mu_r, gravity, rho_f, water_level,
    code, amplitude, omega, t_start, x_start, rec_t, rec_x, n_chunks, overlap_limit, track=True,
):  # fmt: skip
    """Advance the grains `n_steps` velocity-Verlet steps of `dt` from time `t`.

    Half-kick, drift, force, half-kick. The dashpots use the predicted end-of-step
    velocity v_n + Δt a_n rather than the half-step one: over random contact-onset phases
    its mean restitution bias at dt_factor 0.1 is 0.3% against 0.8% (docs/verification.md;
    tests/verification/test_collision.py fails the half-step one). The dashpot force jumps
    at contact onset, so a single collision's error is first order in Δt whatever the
    predictor. The tangential springs' history grows by the half-step (drift) velocities
    times Δt, the contact points' actual relative displacement over the step; with the
    predicted velocity it would carry a numerical dashpot k_t Δt/2. The Verlet list
    is rebuilt inside the loop whenever a pair could have closed the skin (2 max
    displacement > skin, wall displacement counted).

    Two passes over the grains per step: one that finishes the previous step (second
    half-kick) and starts this one (half-kick, drift), then the forces; a last half-kick
    after the loop. The arithmetic is that of separate passes (same results, bit for bit).

    `n_chunks` (the thread count) fixes the force-summation order: same count, same result.
    Layers of fewer than MIN_GRAINS_PER_THREAD grains per thread run on one thread.
    The loop stops early when an overlap exceeds `overlap_limit` (as a fraction of the
    smaller radius) or turns non-finite: the step is beyond the contact law's stable range.
    `track`: accumulate each grain's displacement in (disp_x, disp_z) (the dpp coupling
    reads it; other modes skip the two stores).

    Returns (steps_done, t, start, nbr, xi, fn_store, ft_store, wall_ref, max_overlap,
    n_rebuilds, wall_x, wall_u); arrays are returned because a rebuild replaces them.
    fn_store, ft_store hold the contact forces of the last step taken.
    """
    n_total = x.shape[0]
    n_wall = n_total - n_mobile
    # threads pay only when each chunk holds enough grains to hide the per-step barriers
    threads = n_chunks > 1 and n_mobile >= MIN_GRAINS_PER_THREAD * n_chunks
    if not threads:
        n_chunks = 1
    bounds, cross = chunk_plan(start, nbr, n_mobile, n_chunks)
    # the kick/drift pass costs the same per grain: its chunks split the grains evenly (the
    # force chunks split the contact list, which is longer at depth)
    gbounds = np.empty(n_chunks + 1, dtype=np.int64)
    for c in range(n_chunks + 1):
        gbounds[c] = (n_mobile * c) // n_chunks
    # per-contact reactions on a later chunk's grains (none with one chunk)
    n_c = nbr.shape[0] if n_chunks > 1 else 0
    cfx = np.zeros(n_c)
    cfz = np.zeros(n_c)
    ctq = np.zeros(n_c)
    chunk_d2 = np.zeros(n_chunks)
    chunk_overlap = np.zeros(n_chunks)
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
    kicked = True  # the state's velocities are whole-step ones
    for _step in range(n_steps):
        t_new = t + dt
        wall_x, wall_u = wall_motion(t_new, code, amplitude, omega, t_start, x_start, rec_t, rec_x)
        # second half-kick of the previous step (from the second step on), half-kick, drift
        kick = _step > 0
        if threads:
            _kick_drift_threads(
                gbounds, chunk_d2, dt, kick, x, z, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m,
                inv_inertia, vpx, vpz, vpw, track, disp_x, disp_z, x_ref, z_ref, width,
                r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
            )  # fmt: skip
        else:
            chunk_d2[0] = _chunk_kick_drift(
                0, n_mobile, dt, kick, x, z, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m,
                inv_inertia, vpx, vpz, vpw, track, disp_x, disp_z, x_ref, z_ref, width,
                r, mass, volume, ext_fx, ext_fz, gravity, rho_f, water_level,
            )  # fmt: skip
        kicked = False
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
            n_c = nbr.shape[0] if n_chunks > 1 else 0
            cfx = np.zeros(n_c)
            cfz = np.zeros(n_c)
            ctq = np.zeros(n_c)
            for i in range(n_mobile):
                x_ref[i] = x[i]
                z_ref[i] = z[i]
            wall_ref = wall_x
            n_rebuilds += 1
        ov = compute_forces(
            x, z, vpx, vpz, vpw, vx, vz, w, r, inv_m, mass, volume, ext_fx, ext_fz,
            start, nbr, xi, fn_store, ft_store, bounds, cross, cfx, cfz, ctq,
            n_mobile, width, kn, kt, gamma, gamma_t, mu, mu_r, dt, gravity, rho_f, water_level,
            fx, fz, tq, threads, _step == n_steps - 1, chunk_overlap, False,
        )  # fmt: skip
        if ov > max_overlap:
            max_overlap = ov
        t = t_new
        steps_done = _step + 1
        if not ov <= overlap_limit:  # runaway overlap or a non-finite state: stop here
            max_overlap = ov
            kicked = True  # left half-kicked, as the state was when the step blew up
            # the contact forces of this step, for the report
            break
    if not kicked:  # the last step's second half-kick
        if threads:
            _kick_threads(gbounds, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia)
        else:
            _chunk_kick(0, n_mobile, dt, vx, vz, w, ax, az, aw, fx, fz, tq, inv_m, inv_inertia)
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
