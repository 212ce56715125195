"""Rolling resistance (`contact.rolling_friction`): a torque of μ_r R* F_n against the relative
rotation, which stops a spinning grain at the analytic rate and then holds it without chatter."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import KernelRun

from liqsim.grains.contact import ROLLING_STOP_FRACTION, rolling_torque
from liqsim.grains.state import GrainState

KN, MU_R = 1.0e6, 0.1


def test_torque_opposes_relative_rotation_and_is_capped():
    ri, rj, fn, dt = 0.005, 0.004, 0.3, 1e-6
    inv_mi, inv_mj = 1 / 1.4e-3, 1 / 0.7e-3
    r_eff = ri * rj / (ri + rj)
    for w_rel in (50.0, -50.0):  # fast: the cap μ_r R* F_n, against the rotation
        m = rolling_torque(w_rel, fn, ri, rj, inv_mi, inv_mj, MU_R, dt)
        assert m == pytest.approx(-math.copysign(MU_R * r_eff * fn, w_rel), rel=1e-12)
    # slow: never more than a fraction c of what stops the pair's relative rotation in a step
    inv_i = 2.5 * (inv_mi / ri**2 + inv_mj / rj**2)
    w_rel = 1e-6
    m = rolling_torque(w_rel, fn, ri, rj, inv_mi, inv_mj, MU_R, dt)
    assert m == pytest.approx(-ROLLING_STOP_FRACTION * w_rel / (inv_i * dt), rel=1e-12)
    assert rolling_torque(0.0, fn, ri, rj, inv_mi, inv_mj, MU_R, dt) == 0.0
    assert rolling_torque(50.0, 0.0, ri, rj, inv_mi, inv_mj, MU_R, dt) == 0.0  # open contact
    # at Δt = 0 (a force evaluation at fixed time) the cap applies, finite
    assert rolling_torque(1e-6, fn, ri, rj, inv_mi, inv_mj, MU_R, 0.0) == pytest.approx(
        -MU_R * r_eff * fn
    )


@pytest.mark.parametrize("mu_r", [0.05, 0.2])
def test_spinning_grain_on_a_wall_grain_stops_at_the_analytic_rate(mu_r):
    # a grain resting on a wall half-grain directly below it, pressed by a constant load N,
    # without friction (no tangential force): only the rolling torque acts on its spin,
    # I dω/dt = −μ_r R* N with R* = r r_w/(r + r_w), so ω falls linearly and then stays 0
    width, r, r_w = 0.1, 0.005, 0.004
    st = GrainState.new(np.array([0.05]), np.array([r + r_w - 1e-6]), np.array([r]),
                        np.array([0.05]), np.array([r_w]), width, 2640.0)  # fmt: skip
    m = st.mass[0]
    inertia = 0.4 * m * r * r
    dt = 0.05 * math.sqrt(m / KN)
    run = KernelRun(st, dt, KN, gamma=2 * math.sqrt(KN / m), mu=0.0, mu_r=mu_r, skin=1e-3)
    load = 0.2
    run.ext_fz[0] = -load
    run.step(4000)  # settle the normal overlap under the load (no spin yet)
    w0 = 20.0
    st.w[0] = w0
    decel = mu_r * (r * r_w / (r + r_w)) * load / inertia
    t_stop = w0 / decel
    n_half = int(0.5 * t_stop / dt)
    run.step(n_half)
    assert st.w[0] == pytest.approx(w0 - decel * n_half * dt, rel=1e-3)
    run.step(2 * n_half)  # well past the stop
    # stopped, not chattering about 0: the cap at slow rotation keeps |ω| at round-off
    assert abs(st.w[0]) < 1e-9 * w0
    # the grain did not move off its support
    assert st.x[0] == pytest.approx(0.05, abs=1e-9)


def test_off_leaves_a_spin_alone():
    # μ_r = 0 (the default, the papers' law): without friction nothing acts on the spin of a
    # grain resting on a wall grain, so it keeps its ω exactly; the same grain with μ_r > 0
    # loses spin (the block is switched by μ_r, not always on or always off)
    width, r, r_w = 0.1, 0.005, 0.004
    spins = {}
    for mu_r in (0.0, 0.05):
        st = GrainState.new(np.array([0.05]), np.array([r + r_w - 1e-6]), np.array([r]),
                            np.array([0.05]), np.array([r_w]), width, 2640.0)  # fmt: skip
        m = st.mass[0]
        run = KernelRun(st, 0.05 * math.sqrt(m / KN), KN, gamma=2 * math.sqrt(KN / m), mu=0.0,
                        mu_r=mu_r, skin=1e-3)  # fmt: skip
        run.ext_fz[0] = -0.2
        st.w[0] = 5.0
        run.step(3000)
        spins[mu_r] = st.w[0]
    assert spins[0.0] == 5.0
    assert spins[0.05] < 5.0 * (1 - 1e-3)
