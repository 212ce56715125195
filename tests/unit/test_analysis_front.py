"""Front detection: smoothing, the bottom-up scan, the online function, the t_i/t_f rule."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.analysis import AnalysisOptions, fit_front, front_height, front_trajectory, scan_front
from liqsim.analysis.smoothing import depth_mean, time_mean
from liqsim.errors import LiqsimError
from tests.synthetic import Scenario, make_dataset

OPT = AnalysisOptions()


def test_time_mean_causal_uses_only_the_past_and_centred_is_symmetric():
    time = np.arange(100) * 0.01
    step = (time >= 0.5).astype(float)[:, None]
    causal = time_mean(step, time, 0.1, causal=True)[:, 0]
    centred = time_mean(step, time, 0.1, causal=False)[:, 0]
    assert np.all(causal[time < 0.5] == 0.0)
    assert causal[np.searchsorted(time, 0.6)] == 1.0
    # the centred mean of a step crosses 1/2 at the step
    assert centred[50] == pytest.approx(6 / 11)
    assert centred[49] == pytest.approx(5 / 11)


def test_depth_mean_locates_a_step_without_bias_near_the_wall():
    z = 0.01 + 0.02 * np.arange(20)
    for front in (0.0, 0.013, 0.05, 0.101):
        # sub-layer averages of "settling above the front"
        lo, hi = z - 0.01, z + 0.01
        frac = np.clip((hi - np.maximum(lo, front)) / 0.02, 0, 1)[None, :]
        smooth = depth_mean(frac, z, 0.10)
        found = scan_front(smooth, z, 0.5)[0]
        if front >= z[0]:
            assert found == pytest.approx(front, abs=1e-9)
        else:  # below the lowest centre the scan reports that centre
            assert found == pytest.approx(z[0])


def test_scan_front_interpolates_and_reports_nan_without_settling():
    z = np.array([0.0, 1.0, 2.0, 3.0])
    field = np.array([[0.0, 0.25, 0.75, 1.0], [0.0, 0.1, 0.2, 0.3], [0.9, 1.0, 1.0, 1.0]])
    out = scan_front(field, z, 0.5)
    assert out[0] == pytest.approx(1.5)
    assert np.isnan(out[1])
    assert out[2] == 0.0


def test_online_front_on_partial_records_equals_the_full_record_prefix():
    ds = make_dataset(
        Scenario(
            schedule=(
                {"waveform": "sine", "amplitude": 4.31e-4, "frequency": 12.04, "duration": 4.0},
            )
        )
    )
    t, z, u = ds.time.values, ds.z.values, ds.u_sz.values
    u_t = ds.attrs["u_terminal"]
    full = front_height(t, z, u, u_t)
    for n in (1, 7, 120, 333, t.size - 1):
        part = front_height(t[:n], z, u[:n], u_t)
        np.testing.assert_array_equal(part, full[:n])
    # the causal front lags the centred one by about half a time window
    centred = front_trajectory(t, z, u, u_t)
    both = np.isfinite(full) & np.isfinite(centred) & (t > 1.5) & (t < 3.5)
    lag = np.median(centred[both] - full[both]) / Scenario().front_velocity
    assert lag == pytest.approx(0.5 * OPT.time_window, abs=0.03)


def test_front_height_rejects_bad_input():
    with pytest.raises(LiqsimError, match="u_terminal"):
        front_height([0.0, 0.1], [0.01], np.zeros((2, 1)), 0.0)
    with pytest.raises(ValueError, match="shape"):
        front_height([0.0, 0.1], [0.01, 0.03], np.zeros((3, 2)), 1e-3)


def _ramp(time, t_i, t_stop, z0, v):
    return np.where(time < t_i, np.nan, z0 + v * (np.clip(time, t_i, t_stop) - t_i))


def test_fit_excludes_a_stall_and_gives_the_slope():
    rng = np.random.default_rng(1)
    time = np.arange(0, 10, 0.01)
    height = _ramp(time, 1.0, 6.0, 0.02, 0.03) + 0.001 * rng.standard_normal(time.size)
    fit = fit_front(time, height, 0.02, OPT)
    assert fit.status == "ok"
    assert fit.velocity == pytest.approx(0.03, rel=0.02)
    assert fit.t_i == pytest.approx(1.0, abs=0.1)
    assert fit.t_f == pytest.approx(6.0, abs=0.3)
    assert 0 < fit.velocity_error < 0.003


def test_fit_ignores_a_wild_detection_at_the_start():
    time = np.arange(0, 6, 0.01)
    height = _ramp(time, 1.0, 6.0, 0.0, 0.03)
    height[100:104] = 0.2  # spurious detections high in the layer
    fit = fit_front(time, height, 0.02, OPT)
    assert fit.status == "ok"
    assert fit.t_i >= 1.04
    assert fit.velocity == pytest.approx(0.03, rel=0.01)


@pytest.mark.parametrize(
    ("height", "status"),
    [
        (np.full(600, np.nan), "no_front"),
        (np.full(600, 0.1), "no_steady_rise"),
        (0.27 + np.zeros(600), "starts_at_top"),
    ],
)
def test_fit_reports_why_there_is_no_front(height, status):
    time = np.arange(600) * 0.01
    surface = np.full(600, 0.28)
    fit = fit_front(time, height, 0.02, OPT, surface=surface)
    assert fit.status == status
    assert fit.velocity is None


def test_fit_on_a_record_shorter_than_a_window():
    time = np.arange(10) * 0.01
    fit = fit_front(time, 0.01 + 0.03 * time, 0.02, OPT)
    assert fit.status == "short_record"


def test_options_validate_and_reject_unknown_keys():
    assert AnalysisOptions.from_dict({"time_window": 0.3}).time_window == 0.3
    with pytest.raises(LiqsimError, match="time_windw"):
        AnalysisOptions.from_dict({"time_windw": 0.3})
    with pytest.raises(LiqsimError, match="threshold"):
        AnalysisOptions(threshold=1.5)
    with pytest.raises(LiqsimError, match="depth_window"):
        AnalysisOptions(depth_window=-0.1)


def _noise_study():
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
    import front_fit_noise_study

    return front_fit_noise_study


@pytest.mark.parametrize("level", [0.5, 1.0, 1.5])
def test_a_noisy_steady_front_is_fitted_over_its_whole_rise_without_bias(level):
    # a tolerance clipped below twice the noise (the rule before: 0.5 sub-layers) kept only
    # a short lucky window here, +26 % fast at one sub-layer of noise (docs/analysis.md §9)
    study = _noise_study()
    for seed in (1, 2, 3):
        t, h = study.trajectory("steady", level, seed)
        fit = fit_front(t, h, study.DZ, OPT)
        assert fit.status == "ok"
        assert fit.noise == pytest.approx(level * study.DZ, rel=0.05)
        # 3 sigma of the velocity's seed spread at 1.5 sub-layers is about 6 %
        assert fit.velocity == pytest.approx(study.VELOCITY, rel=0.06)
        assert fit.velocity == pytest.approx(study.VELOCITY, abs=4 * fit.velocity_error)
        assert fit.t_i < study.T_START + 1.0 and fit.t_f > 19.0


def test_a_noisy_front_that_stalls_is_fitted_up_to_about_the_stall():
    study = _noise_study()
    t, h = study.trajectory("stall", 1.0, 4)
    fit = fit_front(t, h, study.DZ, OPT)
    assert fit.status == "ok"
    # the stall is only resolved to the noise: ~2 s at 2 cm noise, 50 mm/s
    assert study.T_STALL - 1.0 < fit.t_f < study.T_STALL + 2.5
    assert fit.velocity == pytest.approx(study.VELOCITY, rel=0.08)


def test_a_front_too_noisy_for_the_tolerance_cap_is_not_measured():
    study = _noise_study()
    t, h = study.trajectory("steady", 2.0, 1)
    fit = fit_front(t, h, study.DZ, OPT)
    # 3 x 2 sub-layers of noise exceeds fit_tolerance = 5: refused, not fitted short
    assert fit.status == "no_steady_rise" and fit.velocity is None
    assert fit.noise == pytest.approx(2.0 * study.DZ, rel=0.05)
    loose = fit_front(t, h, study.DZ, AnalysisOptions(fit_tolerance=7.0))
    assert loose.status == "ok"
    assert loose.velocity == pytest.approx(study.VELOCITY, rel=0.08)


def test_the_noise_study_prints_one_row_per_shape_and_rejects_bad_levels(capsys):
    study = _noise_study()
    assert study.main(["--seeds", "1", "--levels", "1"]) == 0
    rows = capsys.readouterr().out.splitlines()[2:]
    assert [r.split(" | ")[0] for r in rows] == ["| steady", "| stall", "| kink"]
    with pytest.raises(SystemExit):
        study.main(["--levels", "0,1"])
    with pytest.raises(ValueError, match="shape"):
        study.trajectory("wobble", 1.0, 1)


def test_the_old_rule_emulation_gives_the_old_clipped_tolerance():
    from liqsim.analysis.front_fit import _tolerance

    study = _noise_study()
    dz = study.DZ
    for noise in (0.0, 0.001, 0.004, 0.01, 0.05):
        old = float(np.clip(3.0 * noise, 0.1 * dz, study.OLD_CAP * dz))
        assert _tolerance(noise, dz, study.old_rule_options(noise, dz)) == pytest.approx(old)
    # the default rule: 3 sigma, unclipped, floored at 0.1 sub-layers, refused above the limit
    assert _tolerance(0.01, dz, OPT) == pytest.approx(0.03)
    assert _tolerance(0.0, dz, OPT) == pytest.approx(0.1 * dz)
    assert _tolerance(0.04, dz, OPT) is None
    with pytest.raises(LiqsimError, match="fit_tolerance"):
        AnalysisOptions(fit_tolerance=0.05)


def test_analyze_reports_each_events_front_noise():
    from liqsim.analysis import analyze

    ds = make_dataset(Scenario(noise=0.5, seed=2))
    event = analyze(ds).events[0]
    assert event.fit.found
    assert event.summary["front_noise"] == event.fit.noise
    assert 0 < event.fit.noise < 0.5 * Scenario().dz
