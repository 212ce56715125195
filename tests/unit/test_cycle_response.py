"""The cycle-by-cycle threshold diagnostic (liqsim.analysis.cycles.cycle_response) on records
whose stress, motion and pore pressure are known sines, so each number has an exact answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from liqsim.analysis import cycles
from liqsim.analysis.record import Record

DZ, NZ, H0 = 0.02, 30, 0.59  # surface in sub-layer 29: interior sub-layers 2-27
FREQ, U_WALL, DT = 5.0, 0.03, 0.01  # 20 samples a period, the result files' cadence


def _record(stress_growth=0.0, amp_growth=0.0, pressure=0.1, ratio0=0.16, shear=True, grains=None):
    """Inside the depth band (z in [0.25, 0.75] H: sub-layers 7-21) τ/σ0 =
    ratio0 (1 + stress_growth k) cos ωt in cycle k and P'/σ0 = `pressure`; outside it ten
    times that ratio and P'/σ0 = 0.9. The top interior sub-layer (27) moves
    (1 + amp_growth k) times the wall, every other one half the wall. A cosine peaks at the
    cycle boundaries, so a window that took the next cycle's first sample would misread a
    growing amplitude; one τ sample is NaN."""
    time = np.round(np.arange(0.0, 1.2 + 0.5 * DT, DT), 12)
    z = (np.arange(NZ) + 0.5) * DZ
    omega = 2 * math.pi * FREQ
    cycle = np.floor(time * FREQ + 1e-9)
    wall_u = U_WALL * np.cos(omega * time)
    sigma0 = 9000.0 * (H0 - z).clip(min=0.0)
    band = (z >= 0.25 * H0) & (z <= 0.75 * H0)
    scale = np.where(band, 1.0, 10.0)
    tau = (ratio0 * (1 + stress_growth * cycle) * np.cos(omega * time))[:, None] * sigma0 * scale
    tau[3, 10] = np.nan
    u_sx = np.outer(0.5 * wall_u, np.ones(NZ))
    u_sx[:, 27] = (1 + amp_growth * cycle) * wall_u
    p_ratio = np.where(band, pressure, 0.9)
    zeros = np.zeros((time.size, NZ))
    return Record(
        time=time,
        z=z,
        u_sx=u_sx,
        u_sz=zeros,
        porosity=np.full((time.size, NZ), 0.434),
        pressure=np.ones((time.size, 1)) * (p_ratio * sigma0),
        sigma0=sigma0,
        wall_x=U_WALL / omega * np.sin(omega * time),
        wall_u=wall_u,
        surface_height=np.full(time.size, H0),
        settlement=np.zeros(time.size),
        mean_porosity=np.full(time.size, 0.434),
        normal_stress=None,
        u_terminal=6e-4,
        layer_height=H0,
        deborah=None,
        phi0_file=None,
        config={"fluid": {"mode": "dpp"}, **({"grains": grains} if grains else {})},
        shear_stress=tau if shear else None,
    )


@pytest.mark.parametrize("phase", [0.0, 0.7, 2.0])
def test_harmonic_amplitude_is_exact_for_a_sampled_sine_at_any_phase(phase):
    t = np.arange(0.0, 1.0 / FREQ + 1e-12, DT)
    y = 3.0 + 0.25 * np.sin(2 * math.pi * FREQ * t + phase)
    assert cycles.harmonic_amplitude(t, y, FREQ) == pytest.approx(0.25, rel=1e-9)
    assert cycles.harmonic_amplitude(t[:3], y[:3], FREQ) is None


def test_a_steady_layer_reads_the_rigid_column_in_every_cycle():
    gamma = 0.10
    r = cycles.cycle_response(_record(ratio0=gamma * 2640 / 1640), FREQ, gamma, n_cycles=4)
    assert r.rigid_ratio == pytest.approx(gamma * 2640 / 1640)
    np.testing.assert_allclose(r.stress_ratio, r.rigid_ratio, rtol=1e-6)
    np.testing.assert_allclose(r.amplification, 1.0, rtol=1e-6)
    np.testing.assert_allclose(r.pressure_ratio, 0.1, rtol=1e-9)


def test_a_softening_layer_reads_its_growth_cycle_by_cycle():
    r = cycles.cycle_response(_record(stress_growth=0.2, amp_growth=0.3), FREQ, 0.1, n_cycles=4)
    np.testing.assert_allclose(r.stress_ratio, 0.16 * (1 + 0.2 * np.arange(4)), rtol=1e-6)
    np.testing.assert_allclose(r.amplification, 1 + 0.3 * np.arange(4), rtol=1e-6)


def test_only_whole_cycles_the_record_covers_and_none_without_shear_stress():
    r = cycles.cycle_response(_record(), FREQ, 0.1, n_cycles=10)
    assert r.stress_ratio.size == 6  # 1.2 s at 5 Hz (the last sample, t = 1.2 s, opens a 7th)
    assert cycles.cycle_response(_record(shear=False), FREQ, 0.1) is None
    assert cycles.cycle_response(_record(), FREQ, 0.1, band=(0.99, 1.0)) is None


def test_the_rigid_ratio_takes_the_densities_of_the_spec():
    r = cycles.cycle_response(_record(grains={"density": 2000.0}), FREQ, 0.1)
    assert r.rigid_ratio == pytest.approx(0.1 * 2000 / 1000)
