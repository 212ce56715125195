"""Head-on binary collision against the closed-form linear spring-dashpot solution."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import KernelRun, pair

from liqsim.scales import collision

KN = 1.0e8
GAMMA = 2.16e5
R = 0.005
T_COL = math.sqrt(2640 * 4 / 3 * math.pi * 0.004**3 / KN)  # smallest grain of the scenes


def collide(dt_factor, r1=R, r2=R, gap=1e-5, v=0.1):
    """Return (restitution, contact duration, m_eff) of one simulated collision."""
    st = pair(r1, r2, gap, v)
    m_eff = st.mass[0] * st.mass[1] / (st.mass[0] + st.mass[1])
    run = KernelRun(st, dt_factor * T_COL, KN, gamma=GAMMA)
    # overlap as a function of time, to find first touch and separation by interpolation
    prev_t, prev_ov = 0.0, (r1 + r2) - (st.x[1] - st.x[0])
    t_in = t_out = None
    for _ in range(1_000_000):
        run.step(1)
        ov = (r1 + r2) - (st.x[1] - st.x[0])
        if t_in is None and ov > 0 >= prev_ov:
            t_in = prev_t + (run.t - prev_t) * (-prev_ov) / (ov - prev_ov)
        if t_in is not None and ov <= 0 < prev_ov:
            t_out = prev_t + (run.t - prev_t) * prev_ov / (prev_ov - ov)
            break
        prev_t, prev_ov = run.t, ov
    e = (st.vx[1] - st.vx[0]) / v
    return e, t_out - t_in, m_eff


@pytest.mark.parametrize("r2", [R, 0.8 * R])
def test_restitution_and_duration_within_one_percent(r2):
    # dt = 0.02 t_col resolves a contact with ~160 steps
    e, duration, m_eff = collide(0.02, r2=r2)
    theory = collision(KN, GAMMA, m_eff)
    assert e == pytest.approx(theory["restitution"], rel=0.01)
    assert duration == pytest.approx(theory["duration"], rel=0.01)


def test_mean_restitution_at_production_step_within_one_percent():
    # At dt = 0.1 t_col the error of one collision depends on where contact starts between
    # two steps (the dashpot force jumps at onset); over onset phases the mean is unbiased
    # to well under 1%.
    dt = 0.1 * T_COL
    es = []
    for phase in np.linspace(0.0, 1.0, 12, endpoint=False):
        e, _, m_eff = collide(0.1, gap=1e-5 + phase * dt * 0.1)
        es.append(e)
    theory = collision(KN, GAMMA, m_eff)["restitution"]
    assert np.mean(es) == pytest.approx(theory, rel=0.01)


def test_restitution_error_falls_with_time_step():
    errs = []
    for f in (0.08, 0.04, 0.02, 0.01):
        e, _, m_eff = collide(f)
        errs.append(abs(e / collision(KN, GAMMA, m_eff)["restitution"] - 1))
    # first order at worst (the onset phase varies with dt): dt / 8 must gain >= 4x, and the
    # worst single-collision error bound ~0.3 dt/t_col (3% at dt_factor 0.1) must hold
    assert errs[-1] < errs[0] / 4
    assert errs[-1] < 0.3 * 0.01


def test_elastic_collision_conserves_energy():
    # no damping: restitution 1 to the integrator's accuracy
    st = pair(R, R, 1e-5, 0.1)
    run = KernelRun(st, 0.1 * T_COL, KN)
    run.step(2000)
    assert (st.vx[1] - st.vx[0]) / 0.1 == pytest.approx(1.0, abs=5e-4)


def test_clamped_theory_matches_direct_integration():
    # the closed form itself, against a high-accuracy ODE solve of the clamped law
    from scipy.integrate import solve_ivp

    m_eff = 0.5 * 2640 * 4 / 3 * math.pi * R**3

    def rhs(t, y):
        force = max(KN * y[0] + GAMMA * m_eff * y[1], 0.0) if y[0] > 0 else 0.0
        return [y[1], -force / m_eff]

    def leave(t, y):
        return y[0] if t > 1e-7 else 1.0

    leave.terminal, leave.direction = True, -1
    sol = solve_ivp(rhs, [0, 1e-4], [0.0, 1.0], events=leave, rtol=1e-11, atol=1e-16,
                    max_step=1e-9)  # fmt: skip
    th = collision(KN, GAMMA, m_eff)
    assert sol.t_events[0][0] == pytest.approx(th["duration"], rel=1e-5)
    assert -sol.y_events[0][0][1] == pytest.approx(th["restitution"], rel=1e-5)
    # the unclamped restitution quoted in docs/physics.md for mean grains
    assert th["restitution_unclamped"] == pytest.approx(0.39, abs=0.01)
