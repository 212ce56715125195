"""`analyze` on synthetic result files built from the drained theory plus noise."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from liqsim.analysis import AnalysisOptions, analyze, analyze_dataset, front_height
from tests.synthetic import Scenario, make_dataset, sine_event, truth

W = AnalysisOptions().time_window


def _scenario(height, rise_time, phi0, delta_phi, t_i, z0, seed, **extra) -> Scenario:
    """A one-event scenario whose front needs about `rise_time` to reach the surface."""
    u_front = (height - z0) / rise_time
    u_terminal = u_front * delta_phi / (1.0 - phi0)
    duration = t_i + 1.15 * rise_time + 0.5
    return Scenario(
        height=height,
        phi0=phi0,
        phi_c=phi0 - delta_phi,
        u_terminal=u_terminal,
        t_i=t_i,
        z0=z0,
        schedule=(sine_event(round(duration, 2)),),
        seed=seed,
        **extra,
    )


@settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    height=st.floats(0.25, 0.6),
    rise_time=st.floats(5.0, 16.0),
    phi0=st.floats(0.40, 0.45),
    delta_phi=st.floats(0.006, 0.02),
    t_i=st.floats(0.2, 1.0),
    z0=st.floats(0.0, 0.03),
    seed=st.integers(0, 2**16),
)
def test_front_velocity_t_e_and_delta_phi_are_recovered(
    height, rise_time, phi0, delta_phi, t_i, z0, seed
):
    sc = _scenario(height, rise_time, phi0, delta_phi, t_i, z0, seed)
    (expected,) = truth(sc)
    s = analyze_dataset(make_dataset(sc))
    assert s["front_status"] == "ok"
    assert s["front_velocity"] == pytest.approx(sc.front_velocity, rel=0.05)
    assert 0 < s["front_velocity_error"] < 0.05 * sc.front_velocity
    assert s["t_e"] == pytest.approx(expected.t_e, rel=0.05)
    assert s["delta_phi"] == pytest.approx(delta_phi, rel=0.20)
    assert s["phi0"] == pytest.approx(phi0, abs=0.002)
    assert s["front_velocity_theory"] == pytest.approx(sc.front_velocity, rel=0.25)
    assert abs(s["t_i"] - expected.t_i) <= 0.5 * W + 0.05
    assert s["t_i"] < s["t_f"] <= expected.t_stop + 0.05
    assert s["classification"] == "liquefied" and s["liquefied"] is True
    assert s["settling_velocity"] == pytest.approx(sc.u_terminal, rel=0.1)
    assert s["settlement"] == pytest.approx(sc.u_terminal * (expected.t_stop - t_i), rel=0.05)


def test_reference_scene_summary_keys_and_values():
    sc = Scenario()
    (expected,) = truth(sc)
    s = analyze_dataset(make_dataset(sc))
    json.dumps(s, allow_nan=False)  # JSON-serialisable, no NaN
    for key in (
        "liquefied", "front_velocity", "front_velocity_theory", "t_i", "t_f", "t_e", "phi0",
        "phi_c", "delta_phi", "settlement", "u_terminal", "settling_velocity",
        "max_pressure_ratio", "deborah", "energy_density", "seismic_power", "pgv", "pga",
        "classification", "front_velocity_error", "events",
    ):  # fmt: skip
        assert key in s
    assert s["front_velocity"] == pytest.approx(sc.front_velocity, rel=0.02)
    assert s["t_e"] == pytest.approx(expected.t_e, rel=0.01)
    assert s["max_pressure_ratio"] == pytest.approx(1.0, abs=0.15)
    assert s["shear_wave_ratio"] < 0.3
    assert s["u_terminal"] == sc.u_terminal
    assert s["deborah"] == pytest.approx(make_dataset(sc).attrs["deborah"])
    omega = 2 * np.pi * 12.04
    assert s["pgv"] == pytest.approx(4.31e-4 * omega)
    assert s["pga"] == pytest.approx(4.31e-4 * omega**2)
    assert s["energy_density"] == pytest.approx(2640 / 4 * (4.31e-4 * omega) ** 2)
    assert s["seismic_power"] == pytest.approx(s["energy_density"] * 12.04)
    prof = s["pressure_profiles"]
    assert len(prof["times"]) == 3 and prof["misfit"] < 0.02


@pytest.mark.parametrize("mode", ["dpp", "hpp"])
def test_rigid_layer_is_not_liquefied_and_has_no_front(mode):
    s = analyze_dataset(make_dataset(Scenario(rigid=True, mode=mode)))
    assert s["liquefied"] is False
    assert s["classification"] == "not"
    assert s["front_velocity"] is None
    assert s["front_velocity_theory"] is None
    assert s["t_e"] is None
    assert s["delta_phi"] is None
    assert s["shear_wave_ratio"] == pytest.approx(1.0, abs=0.1)
    assert abs(s["settlement"]) < 1e-4


@pytest.mark.parametrize("normal_stress", [True, False])
def test_hpp_classification_uses_the_other_indicators(normal_stress):
    s = analyze_dataset(make_dataset(Scenario(mode="hpp", normal_stress=normal_stress)))
    assert s["pressure_available"] is False
    assert s["max_pressure_ratio"] is None
    assert "pressure" not in s["indicators"]
    assert s["indicators"]["contact_stress"] is (True if normal_stress else None)
    assert s["classification"] == "liquefied"


def test_two_events_give_two_fronts_and_until_stops_where_the_engine_would():
    height = 0.5
    base = dict(height=height, u_terminal=5.6e-4, phi0=0.434, phi_c=0.424, seed=7)
    first = sine_event(None, waveform="one_minus_cos", until={"front_height": 0.5})
    # where the engine would stop event 0: the online front reaches H/2
    long = make_dataset(Scenario(schedule=(sine_event(20.0),), **base))
    online = front_height(long.time.values, long.z.values, long.u_sz.values, 5.6e-4)
    stop = float(long.time.values[np.argmax((long.time.values > 0) & (online >= 0.5 * height))])
    sc = Scenario(schedule=(first, {"rest": 1.0}, sine_event(12.0)), until_ends={0: stop}, **base)
    ev1, ev2 = truth(sc)
    a = analyze(make_dataset(sc))
    s = a.summary
    assert s["n_fronts"] == 2 and len(s["events"]) == 2
    e1, e2 = s["events"]
    assert e1["end_rule"] == "until" and e1["end"] == pytest.approx(stop)
    assert e2["start"] == pytest.approx(stop + 1.0)
    for e, tr in ((e1, ev1), (e2, ev2)):
        assert e["front_status"] == "ok"
        assert e["front_velocity"] == pytest.approx(sc.front_velocity, rel=0.05)
        assert e["t_e"] == pytest.approx(tr.t_e, rel=0.05)
        assert e["delta_phi"] == pytest.approx(0.01, rel=0.2)
    # the second front starts where the first stalled
    assert e2["z0"] == pytest.approx(ev1.stall_height, abs=0.015)
    assert e1["stall_height"] == pytest.approx(ev1.stall_height, abs=0.015)
    assert s["primary_event"] == 0 and s["front_velocity"] == e1["front_velocity"]


def test_front_starting_at_the_top_gives_no_velocity():
    sc = Scenario(z0=0.23, schedule=(sine_event(4.0),))
    s = analyze_dataset(make_dataset(sc))
    assert s["front_velocity"] is None
    assert s["front_status"] in ("starts_at_top", "no_front")
    assert s["liquefied"] is False


def test_short_and_very_noisy_records_do_not_crash():
    short = analyze_dataset(make_dataset(Scenario(schedule=(sine_event(0.2),), t_end=0.25)))
    assert short["front_velocity"] is None
    assert short["events"][0]["front_status"] in ("short_record", "no_front", "no_steady_rise")
    noisy = analyze_dataset(make_dataset(Scenario(noise=3.0, seed=5)))
    # three times the noise: still a front, with a larger but honest error bar
    assert noisy["front_velocity"] == pytest.approx(Scenario().front_velocity, rel=0.1)
    assert noisy["front_velocity_error"] > 0
