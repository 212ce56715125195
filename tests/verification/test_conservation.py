"""Energy conservation without damping or friction, and periodic-boundary invariance."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import KernelRun, pair

from liqsim.grains.neighbors import periodic_dx
from liqsim.grains.state import GrainState

KN = 1.0e6
G = 9.81


def total_energy(run: KernelRun) -> float:
    """Kinetic + gravitational + elastic (½ k_n δ² per contact) energy of the mobile grains."""
    s = run.s
    n = s.n_mobile
    m = s.mass[:n]
    inertia = 0.4 * m * s.r[:n] ** 2
    e = np.sum(0.5 * m * (s.vx[:n] ** 2 + s.vz[:n] ** 2) + 0.5 * inertia * s.w[:n] ** 2)
    e += np.sum(m * run.gravity * s.z[:n])
    for i in range(n):
        for j in range(i + 1, s.n_total):
            dx = periodic_dx(s.x[j] - s.x[i], s.width)
            d = math.hypot(dx, s.z[j] - s.z[i])
            delta = s.r[i] + s.r[j] - d
            if delta > 0:
                e += 0.5 * run.kn * delta**2
    return e


def test_energy_drift_below_1e4_over_a_thousand_collisions():
    # A granular gas bouncing on a static wall of half-grains under gravity: elastic and
    # frictionless, so kinetic + gravitational + elastic energy is conserved. Velocity-Verlet
    # does not drift, but each contact onset (a kink in the force) leaves a random O(dt^2)
    # energy error (3e-4 of the impact energy at dt_factor 0.1, 7e-5 at 0.05); the total
    # stays below 1e-4 at dt_factor 0.02 over a thousand collisions.
    rng = np.random.default_rng(3)
    width = 0.1
    wall_r = np.full(10, 0.005)
    wall_x = (np.arange(10) + 0.5) * 0.01
    n = 16
    x = (np.arange(n) % 8 + 0.5) * (width / 8) + rng.uniform(-1e-3, 1e-3, n)
    z = 0.015 + (np.arange(n) // 8) * 0.013
    r = rng.uniform(0.004, 0.006, n)
    st = GrainState.new(x, z, r, wall_x, wall_r, width, 2640.0)
    st.vx[:n] = rng.normal(0, 0.3, n)
    st.vz[:n] = rng.normal(0, 0.3, n)
    t_col = math.sqrt(st.mass[:n].min() / KN)
    run = KernelRun(st, 0.02 * t_col, KN, gravity=G, skin=1e-3)
    e0 = total_energy(run)
    collisions = 0
    in_contact: set = set()
    chunk = 25  # steps; a contact lasts ~ pi t_col = 157 steps
    while collisions < 1000:
        run.step(chunk)
        i_of = np.repeat(np.arange(n), np.diff(st.start))
        now = {(int(i), int(j)) for i, j, f in zip(i_of, st.nbr, run.fn, strict=True) if f > 0}
        collisions += len(now - in_contact)
        in_contact = now
        assert run.t < 10.0, "the gas stopped colliding"
    drift = abs(total_energy(run) - e0) / e0
    print(f"energy drift {drift:.2e} after {collisions} collisions, {run.t:.3f} s")
    assert drift < 1e-4


def _translated_pair_run(x_offset, width=0.1):
    st = pair(0.005, 0.004, 1e-4, 0.2, width=width)
    st.x[:2] = np.mod(st.x[:2] + x_offset, width)
    st.vz[0], st.vz[1] = 0.05, -0.02  # oblique: normal and tangential parts
    st.w[0] = 3.0
    run = KernelRun(st, 2e-6, KN, kt=2.64 * KN, gamma=50.0, mu=0.5, skin=1e-3)
    run.step(4000)
    return st


def test_contact_across_periodic_boundary_equals_one_inside():
    inside = _translated_pair_run(0.0)
    # move the pair so that it straddles x = 0 = width
    across = _translated_pair_run(0.1 - 0.3 - 0.0045)
    for name in ("vx", "vz", "w"):
        np.testing.assert_allclose(getattr(across, name), getattr(inside, name), rtol=1e-9,
                                   atol=1e-12)  # fmt: skip
    sep_in = periodic_dx(inside.x[1] - inside.x[0], 0.1)
    sep_across = periodic_dx(across.x[1] - across.x[0], 0.1)
    assert sep_across == pytest.approx(sep_in, rel=1e-9)
    # they did interact: momentum was exchanged
    assert abs(inside.vx[0] - 0.1) > 1e-3
