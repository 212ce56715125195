"""The scene A report's 10 s section (scripts/scene_a_long.py), on synthetic curves."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import reproduce_scene_a as repro  # noqa: E402
import scene_a_long as long  # noqa: E402

WINDOW = repro.COMPACTION_WINDOW


def _curve(rate, t_end, dt=0.01, saturate=None):
    """Δ⟨φ⟩/φ0 rising at `rate` per second (or to `saturate` with a 0.3 s time constant)."""
    t = np.round(np.arange(0.0, t_end + 0.5 * dt, dt), 12)
    rel = rate * t if saturate is None else saturate * (1 - np.exp(-t / 0.3))
    return {"time": t, "relative": rel}


def _case(mode, gamma, series, sweep="long", softening=0.1, seed=1, amplitude=4.31e-4):
    c = repro.CaseResult(sweep, f"{mode}_g{gamma}_s{seed}", Path("x.nc"),
                         {"mode": mode, "gamma": gamma, "seed": seed, "softening": softening,
                          "amplitude": amplitude, "kappa0": 6.1e-11,
                          "duration": float(series["time"][-1])})  # fmt: skip
    c.status, c.series = "ok", series
    t_end = float(series["time"][-1])
    c.metrics = {"relative": long.value_at(series, t_end, WINDOW),
                 "packing_fingerprint": f"{seed:016x}"}  # fmt: skip
    return c


def test_value_rate_and_crossing_of_a_linear_curve():
    s = _curve(0.0012, 10.0)  # 0.12 %/s
    assert long.value_at(s, 3.0, WINDOW) == pytest.approx(0.0012 * (3.0 - WINDOW / 2), rel=1e-3)
    assert long.late_rate(s, 10.0) == pytest.approx(0.0012, rel=1e-9)
    # 1% reached by the 0.25 s running mean: 0.0012 (t - 0.125) = 0.01
    assert long.crossing_time(s, 0.01, WINDOW) == pytest.approx(0.01 / 0.0012 + 0.125, abs=0.02)
    assert long.crossing_time(_curve(0.0005, 10.0), 0.01, WINDOW) is None
    assert long.value_at({}, 3.0, WINDOW) is None and long.late_rate({}, 3.0) is None


def test_a_saturating_curve_has_no_late_rate():
    s = _curve(0.0, 10.0, saturate=0.0004)
    assert abs(long.late_rate(s, 10.0)) < 1e-8
    assert long.crossing_time(s, 0.01, WINDOW) is None


def test_the_section_gives_the_verdict_over_10_s_and_the_paired_softening_check():
    runs = [_case("hpp", 0.25, _curve(0.00125, 10.0))]
    runs.append(_case("hpp", 0.10, _curve(0, 10.0, saturate=4e-4)))
    # full stiffness, 3 s, three seeds at 0.25 (seed 1 paired) and one at 0.10
    kn1 = [_case("hpp", 0.25, _curve(r, 3.0), "threshold_kn1", 1.0, seed)
           for r, seed in ((0.0011, 1), (0.0012, 2), (0.0010, 3))]  # fmt: skip
    kn1.append(_case("hpp", 0.10, _curve(0, 3.0, saturate=3e-4), "threshold_kn1", 1.0))
    # the large-amplitude case at the same Γ is another case: not in the spread, not paired
    kn1.append(_case("hpp", 0.25, _curve(0.004, 3.0), "threshold_kn1", 1.0, 1, 4.31e-3))
    rows = {r["case"]: r for r in long.long_rows(runs, kn1, repro.RIGID, WINDOW, repro.expected)}
    fast, rigid = rows["hpp_g0.25_s1"], rows["hpp_g0.1_s1"]
    assert fast["measured"] == "compacts" and fast["ok"] is True
    assert rigid["measured"] == "rigid" and rigid["ok"] is True and rigid["crossing"] is None
    assert fast["n_stiff"] == 3 and fast["spread"] == pytest.approx(1e-4 * 2.875, rel=1e-6)
    text = "\n".join(long.long_section(runs, kn1, repro.RIGID, WINDOW, repro.expected))
    assert "compacts ✓ (compacts)" in text and "rigid ✓ (rigid)" in text
    # the 3 s window mean sits at 2.875 s: seed 1 differs by 0.00015/s x 2.875 s = 0.043
    # points, the spread is 0.029: beyond it
    assert "hpp_g0.25_s1: its first 3 s" in text and "beyond the spread" in text
    assert "stiffness from the same packing" in text and "another realisation" not in text
    assert "(+14% of it)" in text and "| 0.10 | 0.1 | 10 |" in text
    assert "not in the run (late rate ≈ 0)" in text
    assert "still compacts at 0.125%/s, while at Γ = 0.10 the compaction has stopped" in text
    text = "\n".join(long.long_section(runs, kn1, repro.RIGID, WINDOW, repro.expected, 0.0115))
    # the Γ = 0.25 run ends at 0.00125 x 9.875 = 1.234%: 107% of a 1.15% reserve
    assert "line is 87% of it" in text and "end at 1.23–1.23% (107%–107% of" in text
    kn1[0] = _case("hpp", 0.25, _curve(0.00124, 3.0), "threshold_kn1", 1.0, 1)
    text = "\n".join(long.long_section(runs, kn1, repro.RIGID, WINDOW, repro.expected))
    assert "hpp_g0.25_s1: its first 3 s" in text and "within the spread" in text
    # a run that stays below 1% at Γ = 0.25 is a ✗
    slow = [_case("hpp", 0.25, _curve(0.0005, 10.0))]
    text = "\n".join(long.long_section(slow, kn1, repro.RIGID, WINDOW, repro.expected))
    assert "rigid ✗ (compacts)" in text
    # 0.005 at 10 s (window mean 0.0049375) rising 0.0005/s: 1% at about 20.1 s
    assert "not in the run (≈ 20.1 at the late rate)" in text
    assert long.extrapolated_crossing(0.004, -1e-5, 10.0, 0.01) is None


def test_the_section_and_figure_say_when_nothing_ran(tmp_path):
    assert "Not run yet" in long.long_section([], [], repro.RIGID, WINDOW, repro.expected)[0]
    assert long.long_figure([], [], repro.RIGID, tmp_path / "f.png") is False
    runs = [_case("dpp", 0.25, _curve(0.0012, 10.0))]
    runs[0].metrics.update(classification="liquefied", front_velocity_ratio=0.95,
                           max_pressure_ratio=0.99)  # fmt: skip
    row = long.long_section(runs, [], repro.RIGID, WINDOW, repro.expected)[2]
    assert row.endswith("| compacts ✓ (compacts) | 0.99 | liquefied | 0.95 |")
    assert long.long_figure(runs, [], repro.RIGID, tmp_path / "f.png") is True
    assert (tmp_path / "f.png").stat().st_size > 1000
