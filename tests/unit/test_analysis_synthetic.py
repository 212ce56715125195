"""`analyze` on synthetic result files built from the drained theory plus noise."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import stats

from liqsim.analysis import AnalysisOptions, analyze, analyze_dataset, front_height
from tests.synthetic import Scenario, make_dataset, sine_event, truth

W = AnalysisOptions().time_window


def dphi_bound(n_layers: int) -> float:
    """How many `delta_phi_error` Δφ may lie from the truth: the two-sided 1e-4 quantile of
    Student's t with n_layers − 1 degrees of freedom (the error is a standard error over
    n_layers sub-layers: 100 for 3, 11.2 for 6, 6.6 for 10, 3.9 for ∞).

    Calibrated on 3000 random draws of `realistic_scenario` (docs/analysis.md §8): the
    t-quantiles at 1e-2 and 1e-3 are exceeded by 1.0 % and 0.20 % of the draws, this one by
    none; |Δφ − truth|/error has median 0.67, 90 % quantile 1.91, 99 % quantile 3.7.
    """
    return float(stats.t.ppf(1.0 - 0.5e-4, n_layers - 1))


def _front_speeds(height, rise_time, phi0, delta_phi, z0) -> tuple[float, float]:
    """u_front that crosses the layer in `rise_time`, and the u_szC mass balance ties to it."""
    u_front = (height - z0) / rise_time
    return u_front, u_front * delta_phi / (1.0 - phi0)


def _one_event(height, phi0, delta_phi, u_terminal, t_i, z0, duration, seed, **extra):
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


def _scenario(height, rise_time, phi0, delta_phi, t_i, z0, seed, **extra) -> Scenario:
    """A one-event scenario whose front needs about `rise_time` to reach the surface."""
    _, u_terminal = _front_speeds(height, rise_time, phi0, delta_phi, z0)
    duration = t_i + 1.15 * rise_time + 0.5
    return _one_event(height, phi0, delta_phi, u_terminal, t_i, z0, duration, seed, **extra)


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
    assert s["delta_phi_status"] == "ok"
    bound = dphi_bound(s["events"][0]["porosity_layers"])
    assert abs(s["delta_phi"] - delta_phi) <= bound * s["delta_phi_error"]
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


# --- a realistic porosity field ------------------------------------------------------------


def realistic_scenario(
    height, rise_time, phi0, delta_phi, t_i, z0, reach, seed, **extra
) -> Scenario:
    """One event whose front has risen `reach` of the way to the surface when it ends
    (reach < 1: the front stalls in the layer), with the real-layer features of `extra`."""
    u_front, u_terminal = _front_speeds(height, rise_time, phi0, delta_phi, z0)
    duration = t_i + reach * (height - z0) / (u_front + u_terminal)
    return _one_event(
        height, phi0, delta_phi, u_terminal, t_i, z0, duration, seed,
        layer_offsets=0.015, noise_time=1.0, **extra,
    )  # fmt: skip


REALISTIC = {
    "height": st.floats(0.2, 0.4),
    "rise_time": st.floats(2.0, 10.0),
    "phi0": st.floats(0.40, 0.45),
    "delta_phi": st.floats(0.003, 0.02),
    "t_i": st.floats(0.2, 1.0),
    "z0": st.floats(0.0, 0.03),
    "reach": st.floats(0.3, 1.2),  # short swept bands and stalled fronts
    "seed": st.integers(0, 2**16),
    "front_width": st.floats(0.0, 0.05),
    "precompaction": st.floats(0.0, 0.5),
    "relax_fraction": st.floats(0.0, 0.5),
    "relax_time": st.floats(0.1, 1.0),
    "delta_phi_scatter": st.floats(0.0, 0.5),
}


def _draw(rng: np.random.Generator) -> dict:
    """The same ranges as REALISTIC, drawn with numpy (for the calibration batch)."""
    bounds = {
        "height": (0.2, 0.4), "rise_time": (2.0, 10.0), "phi0": (0.40, 0.45),
        "delta_phi": (0.003, 0.02), "t_i": (0.2, 1.0), "z0": (0.0, 0.03),
        "reach": (0.3, 1.2), "front_width": (0.0, 0.05), "precompaction": (0.0, 0.5),
        "relax_fraction": (0.0, 0.5), "relax_time": (0.1, 1.0),
        "delta_phi_scatter": (0.0, 0.5),
    }  # fmt: skip
    out = {k: float(rng.uniform(*b)) for k, b in bounds.items()}
    out["seed"] = int(rng.integers(2**16))
    return out


def _check_delta_phi(params: dict) -> dict:
    """Δφ is either within `dphi_bound` errors of the truth or explicitly unmeasurable."""
    sc = realistic_scenario(**params)
    s = analyze_dataset(make_dataset(sc))
    truth_dphi = params["delta_phi"]
    status, d, err = s["delta_phi_status"], s["delta_phi"], s["delta_phi_error"]
    if s["front_status"] != "ok":
        assert status == "no_front" and d is None
        return s
    assert status in ("ok", "unmeasurable")
    if err is None or d is None or err >= d:
        assert status == "unmeasurable"
        assert s["front_velocity_theory"] is None and s["front_velocity_ratio"] is None
    else:
        assert status == "ok"
        bound = dphi_bound(s["events"][0]["porosity_layers"])
        assert abs(d - truth_dphi) <= bound * err, (d, err, truth_dphi)
        assert s["front_velocity_theory"] is not None
    return s


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(**REALISTIC)
def test_realistic_delta_phi_is_within_its_error_or_unmeasurable(**params):
    _check_delta_phi(params)


@pytest.mark.slow
@settings(max_examples=100, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(**REALISTIC)
def test_realistic_delta_phi_explored(**params):
    """The same, with hypothesis free to explore (a new random set of inputs every run)."""
    _check_delta_phi(params)


def test_realistic_delta_phi_error_is_calibrated():
    """Over 300 fixed random draws the reported error describes the actual error: the
    normalised error |Δφ − truth|/error has median below 1 (0.67 for a Gaussian) and its
    90% quantile below 2.5 (1.64 for a Gaussian), the mean relative error is within 5%
    (no bias from the front width, the compaction ahead of and behind the front, or the
    stall), and few draws are unmeasurable. Averages over windows next to the front's
    crossing, the estimator this one replaced, fail it (mean relative error −14%,
    normalised error 90% quantile 3.8, maximum 97)."""
    rng = np.random.default_rng(2026)
    normalised, relative, unmeasurable = [], [], 0
    for _ in range(300):
        params = _draw(rng)
        s = _check_delta_phi(params)
        if s["delta_phi_status"] == "ok":
            normalised.append(abs(s["delta_phi"] - params["delta_phi"]) / s["delta_phi_error"])
            relative.append(s["delta_phi"] / params["delta_phi"] - 1.0)
        elif s["delta_phi_status"] == "unmeasurable":
            unmeasurable += 1
    normalised, relative = np.array(normalised), np.array(relative)
    quantiles = np.quantile(normalised, [0.5, 0.9, 0.99, 1.0]).round(2)
    print(
        f"normalised error quantiles 50/90/99/max {quantiles}; relative error mean "
        f"{relative.mean():+.3f} s.d. {relative.std():.3f}; unmeasurable {unmeasurable}"
    )
    assert normalised.size >= 270
    assert np.median(normalised) < 1.0
    assert np.quantile(normalised, 0.9) < 2.5
    assert abs(relative.mean()) < 0.05
    assert unmeasurable <= 15


def test_delta_phi_below_the_noise_is_unmeasurable():
    """Δφ = 0.0005 under the realistic porosity noise: the error exceeds the value and
    analyze says so instead of giving a theory velocity from it."""
    params = dict(height=0.3, rise_time=4.0, phi0=0.43, delta_phi=0.0005, t_i=0.5, z0=0.0,
                  reach=0.6, seed=3, front_width=0.03, delta_phi_scatter=0.3)  # fmt: skip
    s = _check_delta_phi(params)
    assert s["front_status"] == "ok"
    assert s["delta_phi_status"] == "unmeasurable"


def test_mass_balance_delta_phi_matches_the_front_theory():
    """On the ideal generator (sharp front, settlement from the theory) the mass balance
    (1 − φ0) s / R over [t_i, t_f] gives the true Δφ (rel. 5%: t_i, t_f and the fitted
    velocity are measured) and analyze finds the porosity's Δφ consistent with it; a layer
    whose settlement is twice what its porosity change holds is flagged."""
    sc = Scenario()
    s = analyze_dataset(make_dataset(sc))
    assert s["delta_phi_balance"] == pytest.approx(sc.phi0 - sc.phi_c, rel=0.05)
    assert s["delta_phi_consistent"] is True and s["delta_phi_warning"] is None
    ds = make_dataset(sc)
    ds["settlement"] = 2 * ds["settlement"]
    bad = analyze_dataset(ds)
    assert bad["delta_phi_balance"] == pytest.approx(2 * (sc.phi0 - sc.phi_c), rel=0.05)
    assert bad["delta_phi_balance_ratio"] == pytest.approx(0.5, rel=0.1)
    assert bad["delta_phi_consistent"] is False
    assert "mass balance" in bad["delta_phi_warning"]
