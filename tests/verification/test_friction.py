"""Tangential contact: Cundall-Strack spring, and sliding exactly when |F_t| = μ F_n."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import KernelRun

from liqsim.grains.contact import contact_force
from liqsim.grains.state import GrainState

KN, KT, MU = 1.0e6, 2.64e6, 0.5


def test_pointwise_law_sticks_then_caps():
    delta, dt = 1e-6, 1e-6
    fn_expected = KN * delta
    xi = 0.0
    for _ in range(400):
        fn, ft, xi_new = contact_force(delta, 0.0, 1e-3, 1e-3, xi, 1.0, KN, KT, 0.0, 0.0, MU, dt)
        assert fn == pytest.approx(fn_expected)
        if KT * (xi + 1e-3 * dt) <= MU * fn:
            assert ft == pytest.approx(-KT * (xi + 1e-3 * dt))
        else:
            assert abs(ft) == pytest.approx(MU * fn, rel=1e-12)
            assert abs(xi_new) == pytest.approx(MU * fn / KT, rel=1e-12)
        xi = xi_new
    assert abs(ft) == pytest.approx(MU * fn_expected)


def test_no_attraction():
    fn, ft, _ = contact_force(1e-7, -10.0, 0.0, 0.0, 0.0, 1.0, KN, KT, 1e5, 0.0, MU, 1e-6)
    assert fn == 0.0 and ft == 0.0


def test_grain_slides_when_tangential_load_reaches_mu_fn():
    # a grain pressed onto a wall half-grain by a constant normal load N, pulled sideways by a
    # slowly growing force; rotation blocked so that the contact can only stick or slide
    width = 0.1
    st = GrainState.new(np.array([0.05]), np.array([0.00999]), np.array([0.005]),
                        np.array([0.05]), np.array([0.005]), width, 2640.0)  # fmt: skip
    st.inv_inertia[:] = 0.0
    m = st.mass[0]
    dt = 0.05 * math.sqrt(m / KN)
    run = KernelRun(st, dt, KN, kt=KT, gamma=2 * math.sqrt(KN / m), mu=MU, skin=1e-3)
    normal_load = 0.2
    run.ext_fz[0] = -normal_load
    run.step(4000)  # settle under the normal load
    ramp = 1.0  # N/s: the load grows 1e-4 of μN per tangential oscillation period
    onset_force = None
    t0 = run.t
    for _ in range(200_000):
        fx = ramp * (run.t - t0)
        run.ext_fx[0] = fx
        run.step(10)
        k = np.flatnonzero(run.fn > 0)
        assert k.size == 1
        fn, ft = run.fn[k[0]], run.ft[k[0]]
        if abs(ft) >= MU * fn * (1 - 1e-12):
            onset_force = fx
            break
        # sticking: the spring carries the load and the grain creeps only elastically
        assert abs(st.vx[0]) < 1e-4
    assert onset_force is not None
    # sliding starts when the applied tangential load equals μ F_n (F_n = N at rest)
    assert onset_force == pytest.approx(MU * normal_load, rel=2e-3)
    # and then the grain accelerates under the unbalanced force
    run.ext_fx[0] = 1.5 * MU * normal_load
    run.step(2000)
    assert st.vx[0] > 1e-3


def test_tangential_dashpot_adds_to_the_spring_and_shares_the_cap():
    """F_t = −k_t ξ − γ_t m_eff v_t while sticking; sliding at |F_t| = μ F_n with the
    history rescaled so that spring and dashpot together give the cap."""
    delta, dt, m_eff, gamma_t, vt = 1e-6, 1e-6, 1e-3, 2e5, 1e-3
    fn, ft, xi = contact_force(delta, 0.0, vt, vt, 0.0, m_eff, KN, KT, 0.0, gamma_t, MU, dt)
    assert ft == pytest.approx(-KT * vt * dt - gamma_t * m_eff * vt, rel=1e-12)
    assert xi == pytest.approx(vt * dt, rel=1e-12)
    # far beyond the cap: slides, and the spring carries the cap less the dashpot's share
    fn, ft, xi = contact_force(delta, 0.0, vt, vt, 1.0, m_eff, KN, KT, 0.0, gamma_t, MU, dt)
    assert ft == pytest.approx(-MU * fn, rel=1e-12)
    assert -KT * xi - gamma_t * m_eff * vt == pytest.approx(ft, rel=1e-12)
    # no dashpot: the law as before, bit for bit
    plain = contact_force(delta, 0.0, vt, vt, 0.0, m_eff, KN, KT, 0.0, 0.0, MU, dt)
    assert plain[1] == -KT * (vt * dt)
