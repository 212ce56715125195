"""The scene A reproduction's metrics (liqsim/analysis/study.py) on inputs with known answers,
and its report builder (scripts/reproduce_scene_a.py) on missing and synthetic result files."""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from synthetic import Scenario, make_dataset, sine_event

from liqsim.analysis import analyze_dataset, interior, study
from liqsim.analysis.record import Record

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import reproduce_scene_a as repro  # noqa: E402

DZ, H0, NZ = 0.02, 0.277, 15  # scene A's sub-layers: surface in sub-layer 13


def _all_cases() -> int:
    from liqsim.sweep import load_sweep

    root = Path(__file__).resolve().parents[2]
    sweeps = {**repro.SWEEPS, **repro.REFERENCE_SWEEPS}
    return sum(len(load_sweep(root / rel).cases) for rel in sweeps.values())


ALL_CASES = _all_cases()  # the sweeps' cases (48 + 8 + 5 + 2 + 48, and 2 run by older code)
WALL, INTERIOR, NEAR_SURFACE = 0.60, 0.430, 0.90
FREQ, U_WALL = 12.0, 0.03


def record(settlement, u_sx=None, pressure=None, sigma0=None, mode="hpp", dt=0.01, t_end=3.0):
    """A Record with a given settlement series on scene A's sub-layer grid.

    The porosity field: 0.60 in the two wall sub-layers, 0.90 in the two at the surface
    (sub-layers 12-13), 1.0 above, 0.430 in the interior at the start, falling linearly in
    time by 0.002 per second there.
    """
    time = np.round(np.arange(0.0, t_end + 0.5 * dt, dt), 12)
    nt = time.size
    z = (np.arange(NZ) + 0.5) * DZ
    s = settlement(time)
    surface = H0 - s
    mean0 = 0.44
    porosity = np.ones((nt, NZ))
    porosity[:, :2] = WALL
    porosity[:, 2:12] = INTERIOR - 0.002 * time[:, None]
    porosity[:, 12:14] = NEAR_SURFACE
    omega = 2 * math.pi * FREQ
    wall_u = U_WALL * np.sin(omega * time)
    zeros = np.zeros((nt, NZ))
    return Record(
        time=time,
        z=z,
        u_sx=zeros if u_sx is None else u_sx(time, z, wall_u),
        u_sz=zeros,
        porosity=porosity,
        pressure=zeros if pressure is None else pressure,
        sigma0=np.linspace(1000.0, 0.0, NZ) if sigma0 is None else sigma0,
        wall_x=-U_WALL / omega * np.cos(omega * time),
        wall_u=wall_u,
        surface_height=surface,
        settlement=s,
        mean_porosity=1 - (1 - mean0) * H0 / (H0 - s),
        normal_stress=None,
        u_terminal=5.5e-4,
        layer_height=H0,
        deborah=None,
        phi0_file=None,
        config={"fluid": {"mode": mode}},
    )


def test_interior_leaves_out_two_sublayers_at_wall_and_surface():
    z = (np.arange(NZ) + 0.5) * DZ
    mask = interior.interior_mask(z, H0)  # surface in sub-layer 13: interior 2..11
    assert np.flatnonzero(mask).tolist() == list(range(2, 12))
    rec = record(lambda t: 0.0 * t)
    assert interior.interior_porosity(rec) == pytest.approx(INTERIOR, abs=1e-12)


def test_start_pressure_ratio_is_the_largest_interior_magnitude_at_t0():
    nt = record(lambda t: 0.0 * t).time.size
    sigma0 = np.linspace(1000.0, 0.0, NZ)
    pressure = np.zeros((nt, NZ))
    pressure[0, 5] = 0.3 * sigma0[5]  # interior
    pressure[0, 7] = -0.25 * sigma0[7]  # interior, a rebound: smaller in magnitude
    pressure[0, 0] = 2.0 * sigma0[0]  # wall sub-layer: left out
    pressure[0, 13] = 5.0  # surface sub-layer: left out
    pressure[1:, 6] = sigma0[6]  # later samples: not t = 0
    rec = record(lambda t: 0.0 * t, pressure=pressure, sigma0=sigma0)
    assert interior.start_pressure_ratio(rec) == pytest.approx(0.3, rel=1e-12)
    pressure[0, 7] = -0.45 * sigma0[7]
    rec = record(lambda t: 0.0 * t, pressure=pressure, sigma0=sigma0)
    assert interior.start_pressure_ratio(rec) == pytest.approx(0.45, rel=1e-12)
    assert interior.start_pressure_ratio(record(lambda t: 0.0 * t)) == 0.0


def test_relative_compaction_is_the_mass_balance_of_the_settlement():
    rate = 1.0e-3  # m/s
    rec = record(lambda t: rate * t)
    comp = study.relative_compaction(rec, t_end=3.0, window=0.25)
    t = rec.time[rec.time >= 2.75]
    expected = np.mean((1 - 0.44) * rate * t / (H0 - rate * t))
    assert comp.delta_phi == pytest.approx(expected, rel=1e-12)
    assert comp.relative == pytest.approx(expected / INTERIOR, rel=1e-12)
    # the same number from the layer's mean porosity (solid volume conserved)
    window = rec.time >= 2.75
    assert comp.delta_phi == pytest.approx(
        np.mean(rec.mean_porosity[0] - rec.mean_porosity[window]), rel=1e-9
    )
    # field: the interior fell by 0.002/s; mean over [2.75, 3] is 2.875 s in
    assert comp.delta_phi_field == pytest.approx(0.002 * 2.875, rel=1e-9)
    assert comp.settlement == pytest.approx(rate * 2.875, rel=1e-9)


def test_transmission_ratio_of_the_upper_quarter():
    def u_sx(time, z, wall):
        amp = np.full(z.size, 0.5)
        amp[10:12] = 0.25  # the top quarter (centres 0.21, 0.23) below the surface pair
        amp[12:] = 5.0  # surface sub-layers: must not count
        return wall[:, None] * amp[None, :]

    rec = record(lambda t: 0.0 * t, u_sx=u_sx)
    region = study.upper_layer_region(rec, 2.0, 3.0)
    assert np.flatnonzero(region.any(axis=0)).tolist() == [10, 11]
    assert study.transmission_ratio(rec, t_end=3.0) == pytest.approx(0.25, rel=1e-3)


def test_initial_rate_from_the_onset_to_the_break_and_without_one():
    r1, dip = 4.0e-4, 1.0e-4

    def settlement(t):  # dilation to -dip at 0.3 s, compaction at r1 to 1.8 s, then slower
        s = np.where(t < 0.3, -dip * np.sin(np.pi * t / 0.6), -dip + r1 * (t - 0.3))
        return np.where(t < 1.8, s, -dip + r1 * 1.5 + 0.05 * r1 * (t - 1.8))

    fit = study.initial_rate(record(settlement), 0.0, 3.0)
    assert fit.method == "two-segment fit"
    assert fit.t_from == pytest.approx(0.3, abs=1e-9)
    assert fit.rate == pytest.approx(r1, rel=0.02)
    assert fit.t_e == pytest.approx(1.8, abs=0.02)

    def rebound(t):  # dilation, then 0.4 dip back in 0.2 s, then nothing: no compaction
        s = np.where(t < 0.3, -dip * np.sin(np.pi * t / 0.6), -dip + 2e-4 * (t - 0.3))
        return np.where(t < 0.5, s, -0.6 * dip)

    short = study.initial_rate(record(rebound), 0.0, 3.0)
    # segments last at least 0.5 s: the 0.2 s rebound's slope (2e-4) is averaged over one
    assert 0.0 < short.rate <= 1.05 * 0.4 * dip / 0.5
    linear = study.initial_rate(record(lambda t: r1 * t + 1e-5), 0.0, 3.0)
    assert linear.method == "linear fit" and linear.t_e is None and linear.t_from == 0.0
    assert linear.rate == pytest.approx(r1, rel=1e-9)


def test_transmission_profile_gives_each_sublayer_its_ratio():
    amp = np.linspace(1.0, 0.4, NZ)  # the oscillation fades with height

    def u_sx(time, z, wall):
        return wall[:, None] * amp[None, :]

    rec = record(lambda t: 0.0 * t, u_sx=u_sx)
    prof = study.transmission_profile(rec, t_end=3.0)
    below = (rec.z + 0.5 * DZ) <= H0  # sub-layers 0..12 lie below the surface (0.277 m)
    assert np.allclose(prof[below], amp[below], rtol=1e-3)
    assert np.isnan(prof[~below]).all()
    assert np.isnan(study.transmission_profile(rec, t_end=10.0, window=1.0)).all()


def test_column_rate_ratio_is_the_mean_settlement_rate_over_u_terminal():
    t = np.arange(401) * 0.01
    u_c = 5.5e-4
    # a start-up jump in the first 0.1 s, then 0.8 u_szC
    s = np.where(t < 0.1, 3e-4 * t / 0.1, 3e-4 + 0.8 * u_c * (t - 0.1))
    assert study.column_rate_ratio(t, s, 0.0, 4.0, u_c) == pytest.approx(0.8, rel=1e-9)
    # the window is the shaking's: what happens after t_end does not count
    late = np.where(t > 3.0, s[300] + 5 * u_c * (t - 3.0), s)
    assert study.column_rate_ratio(t, late, 0.0, 3.0, u_c) == pytest.approx(0.8, rel=1e-9)
    assert study.column_rate_ratio(t, late, 0.0, 4.0, u_c, span=None) > 1.0
    # by default the window stops 3 s into the shaking whatever its length
    assert study.column_rate_ratio(t, late, 0.0, 4.0, u_c) == pytest.approx(0.8, rel=1e-9)
    late_start = np.where(t > 3.5, s[350] + 5 * u_c * (t - 3.5), s)
    assert study.column_rate_ratio(t, late_start, 0.5, 4.0, u_c) == pytest.approx(0.8, rel=1e-9)
    # an S-shaped settlement: slow, fast, slow. The mean rate is the settlement over the
    # span's length (a least-squares slope would weigh the fast middle more)
    sig = 1e-3 / (1.0 + np.exp(-(t - 2.0) / 0.2))
    mean = (np.interp(3.5, t, sig) - np.interp(0.6, t, sig)) / 2.9 / u_c
    slope = np.polyfit(t[(t >= 0.6) & (t <= 3.5)], sig[(t >= 0.6) & (t <= 3.5)], 1)[0] / u_c
    got = study.column_rate_ratio(t, sig, 0.5, 3.5, u_c)
    assert got == pytest.approx(mean, rel=1e-9) and abs(got - slope) > 0.05 * slope
    gaps = s.copy()
    gaps[::3] = np.nan
    with_gaps = study.column_rate_ratio(t, gaps, 0.0, 4.0, u_c, span=None)
    assert with_gaps == pytest.approx(0.8, rel=1e-9)
    assert study.column_rate_ratio(t, s, 0.0, 4.0, 0.0) is None
    assert study.column_rate_ratio(t, s, 0.0, 4.0, math.inf) is None
    assert study.column_rate_ratio(t, s, 5.0, 6.0, u_c) is None  # beyond the samples
    assert study.column_rate_ratio(t, s, 0.0, 0.05, u_c) is None  # span shorter than skip


def test_midlayer_pressure_ratio_and_none_in_hpp():
    sigma0 = np.linspace(1000.0, 0.0, NZ)
    time = np.arange(301) * 0.01
    ramp = np.clip(time / 2.0, 0.0, 0.8)[:, None]  # P'/σ0 rises to 0.8 at 1.6 s, then holds
    rec = record(lambda t: 0.0 * t, pressure=ramp * sigma0[None, :], sigma0=sigma0, mode="dpp")
    assert study.midlayer_pressure_ratio(rec, 0.0, 3.0) == pytest.approx(0.8, rel=1e-9)
    assert study.midlayer_pressure_ratio(record(lambda t: 0.0 * t), 0.0, 3.0) is None


def test_drained_relation_slope():
    rng = np.random.default_rng(1)
    time = np.arange(301) * 0.01
    z = (np.arange(NZ) + 0.5) * DZ
    predicted = -1e-4 * (1 + np.sin(time)[:, None] + rng.random((time.size, NZ)))
    rel = study.drained_relation(time, z, np.full(time.size, H0), 0.9 * predicted, predicted,
                                 0.5, 3.0)  # fmt: skip
    assert rel.slope == pytest.approx(0.9, rel=1e-9)
    assert rel.predicted.size == (time >= 0.5).sum() * 12  # sub-layers 1..12 (top < H0)


def test_seed_stats_leaves_out_missing_runs_and_names_what_is_undefined():
    # mean and sample spread of 1, 2, 3: 2 and 1 (ddof 1); None and NaN runs left out
    assert study.seed_stats([1.0, None, 2.0, math.nan, 3.0]) == (2.0, 1.0, 3)
    assert study.seed_stats([4.0]) == (4.0, None, 1)
    assert study.seed_stats([None, math.inf]) == (None, None, 0)
    mean, std, n = study.seed_stats([4.0], missing=math.nan)
    assert mean == 4.0 and math.isnan(std) and n == 1


def test_passage_velocity_from_the_last_crossing_of_the_lower_level():
    t = np.linspace(0.0, 10.0, 1001)
    z = np.full_like(t, np.nan)
    # detected high at the start, dips, then rises at 0.03 m/s from t = 1 (z = 0.04 m)
    z[:50] = 0.08
    z[50:100] = 0.04
    z[100:] = 0.04 + 0.03 * (t[100:] - 1.0)
    h0 = 0.28
    # crosses 0.2 h0 = 0.056 m at t = 1.53 and 0.6 h0 at 5.27 s: 0.03 m/s, not the 0.08 m
    # detected before the dip
    assert study.passage_velocity(t, z, h0) == pytest.approx(0.03, rel=5e-3)
    assert study.passage_velocity(t, z, h0, 0.25, 0.75) == pytest.approx(0.03, rel=5e-3)
    assert study.passage_velocity(t, np.minimum(z, 0.15), h0) is None  # never reaches 0.6 h0
    assert study.passage_velocity(t, np.full_like(t, np.nan), h0) is None


def test_report_with_nothing_run_says_so(tmp_path):
    front = tmp_path / "runs" / "scene_a_reserve"
    front.mkdir(parents=True)
    (front / "summary.csv").write_text("id,status,error\ndpp_g250_s1,failed,disk full\n")
    path = repro.build_report(tmp_path / "runs", tmp_path / "out", "test")
    text = path.read_text()
    assert f"Results present: 0 of {ALL_CASES} cases" in text
    assert "| 0.10 | not run | not run | not run |" in text
    assert "**failed (disk full)** (no maps)" in text
    assert "Verdict on softening 1e-2: incomplete" in text
    assert "Verdict on softening 1e-1: incomplete" in text
    assert not list((tmp_path / "out").glob("*.png"))


def test_report_measures_the_file_it_names(tmp_path):
    runs = tmp_path / "runs"
    (runs / "scene_a_threshold").mkdir(parents=True)
    event = sine_event(3.0, frequency=7.5930)  # Γ = 0.10 at A = 0.431 mm, as the sweep
    ds = make_dataset(Scenario(mode="hpp", rigid=True, t_end=3.0, schedule=(event,)))
    target = runs / "scene_a_threshold" / "hpp_g100_s2.nc"
    ds.to_netcdf(target)
    (runs / "scene_a_threshold" / "hpp_g100_s3.nc").write_bytes(b"")  # a run in progress
    (runs / "scene_a_reserve").mkdir()
    front = make_dataset(Scenario())  # dpp, a front rising from t = 0.5 s over 10 s
    front.to_netcdf(runs / "scene_a_reserve" / "dpp_g250_s1.nc")
    text = repro.build_report(runs, tmp_path / "out", "test").read_text()
    summary = analyze_dataset(front)
    ratio = summary["front_velocity_ratio"]
    assert 0.8 <= ratio <= 1.25  # the synthetic front follows the drained theory
    assert f"| front_velocity / front_velocity_theory | {ratio:.3g} | ≈ 1 (0.8–1.25) | ✓ |" in text
    assert f"| Δφ / Δφ_balance | {summary['delta_phi_balance_ratio']:.3g} |" in text
    assert (tmp_path / "out" / "scene_a_front_maps.png").is_file()
    # the reserve table names the analysis' classification of the same file
    reserve = next(line for line in text.splitlines() if line.startswith("| dpp_g250_s1 | dpp |"))
    assert f"| {summary['classification']} |" in reserve
    metrics, _, _ = repro.measure(target)
    row = next(line for line in text.splitlines() if line.startswith("| threshold | hpp_g100_s2 |"))
    assert f"| {metrics['transmission']:.3f} |" in row
    assert f"| {100 * metrics['relative']:.3g} |" in row
    assert f"Results present: 2 of {ALL_CASES} cases" in text
    rel, tr = 100 * metrics["relative"], metrics["transmission"]
    hpp = f"| 0.10 | {rel:.3g} (1 of 3) | {tr:.3f} (1 of 3) | rigid ✓ |"
    assert hpp in text
    assert "hpp_g100_s3 | unreadable" in text or "hpp_g100_s3 | running" in text
    assert (tmp_path / "out" / "scene_a_threshold.png").is_file()


def test_cases_whose_files_are_gone_keep_their_entries(tmp_path):
    """Result files do not survive every checkout: the kept entries stand in for them."""
    runs = tmp_path / "runs"
    (runs / "scene_a_threshold").mkdir(parents=True)
    event = sine_event(3.0, frequency=7.5930)
    ds = make_dataset(Scenario(mode="hpp", rigid=True, t_end=3.0, schedule=(event,)))
    target = runs / "scene_a_threshold" / "hpp_g100_s2.nc"
    ds.to_netcdf(target)
    (runs / "scene_a_reserve").mkdir()
    make_dataset(Scenario()).to_netcdf(runs / "scene_a_reserve" / "dpp_g250_s1.nc")
    out = tmp_path / "out"
    first = repro.build_report(runs, out, "test").read_text()
    entries = repro.read_kept(out / repro.KEPT_JSON)
    assert set(entries) == {"threshold/hpp_g100_s2", "reserve/dpp_g250_s1"}
    metrics, series, _ = repro.measure(target)
    target.unlink()
    (runs / "scene_a_reserve" / "dpp_g250_s1.nc").unlink()
    text = repro.build_report(runs, out, "test").read_text()
    assert f"Results present: 2 of {ALL_CASES} cases" in text
    assert "**Kept cases** (2;" in text
    row = next(x for x in text.splitlines() if x.startswith("| threshold | hpp_g100_s2 (kept) |"))
    assert f"| {metrics['transmission']:.3f} |" in row
    assert f"| {100 * metrics['relative']:.3g} |" in row
    # the threshold table and figure from the kept numbers and curve, as from the file
    rel, tr = 100 * metrics["relative"], metrics["transmission"]
    assert f"| 0.10 | {rel:.3g} (1 of 3) | {tr:.3f} (1 of 3) | rigid ✓ |" in text
    assert (out / "scene_a_threshold.png").is_file()
    assert (out / "scene_a_compaction.png").is_file()
    # the reserve table keeps the classification; the maps need the file
    reserve = next(x for x in first.splitlines() if x.startswith("| dpp_g250_s1 | dpp |"))
    classification = reserve.split(" | ")[10]
    assert f"| {classification} (kept) |" in text
    assert "The front run `dpp_g250_s1`: its result file is not here" in text
    assert not (out / "scene_a_front_maps.png").exists()
    # a second rebuild without the files writes the same entries back
    again = repro.read_kept(out / repro.KEPT_JSON)
    assert again == entries
    case = next(c for c in repro.collect(runs, again)[0]["threshold"] if c.id == "hpp_g100_s2")
    assert case.kept and case.series["z"].size == series["z"].size
    assert len(case.series["time"]) <= repro.KEPT_POINTS


def test_the_command_runs_the_six_sweeps_with_resume_then_reports(tmp_path, monkeypatch):
    calls, built = [], []

    class Done:
        returncode = 0

    def fake_run(cmd, cwd, check):
        calls.append(cmd[1:])
        return Done()

    monkeypatch.setattr(repro.report_tools.subprocess, "run", fake_run)
    monkeypatch.setattr(repro, "build_report", lambda *a: built.append(a) or tmp_path / "r.md")
    assert repro.main(["--workers", "2", "--out", str(tmp_path)]) == 0
    assert calls == [
        [
            "-m",
            "liqsim",
            "sweep",
            f"configs/sweep_scene_a_{name}.yaml",
            "--resume",
            "--workers",
            "2",
        ]
        for name in ("threshold", "stiffness", "reserve", "springfix", "long", "threshold_kn1")
    ]
    assert built and built[0][2] == "python scripts/reproduce_scene_a.py --workers 2"
    calls.clear()
    assert repro.main(["--report-only", "--out", str(tmp_path)]) == 0
    assert calls == [] and built[1][2] == "python scripts/reproduce_scene_a.py --report-only"


def test_settlement_budget_splits_at_the_front_fit():
    t = np.linspace(0.0, 10.0, 1001)
    # 1 mm/s until t = 2, 3 mm/s until t = 6, then 0.5 mm/s: 2 + 12 + 2 = 16 mm
    rate = np.where(t < 2.0, 1e-3, np.where(t < 6.0, 3e-3, 0.5e-3))
    s = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    b = study.settlement_budget(t, s, 0.0, 2.0, 6.0, 10.0)
    assert (b.before, b.during, b.after) == pytest.approx((2 / 16, 12 / 16, 2 / 16), abs=2e-3)
    assert b.rate_during == pytest.approx(3e-3, rel=2e-3)
    assert study.settlement_budget(t, s, 0.0, 6.0, 2.0, 10.0) is None  # t_f before t_i
    assert study.settlement_budget(t, np.zeros_like(t), 0.0, 2.0, 6.0, 10.0) is None
    gappy = s.copy()
    gappy[300:310] = np.nan  # missing samples are skipped, as the mass balance skips them
    b2 = study.settlement_budget(t, gappy, 0.0, 2.0, 6.0, 10.0)
    assert b2.during == pytest.approx(b.during, abs=1e-3) and np.isfinite(b2.rate_during)


def _case(mode, gamma, column, p_mid=None, relative=None, amplitude=4.31e-4, seed=1):
    c = repro.CaseResult("threshold", f"{mode}_{gamma}_{seed}", Path("x.nc"),
                         {"mode": mode, "gamma": gamma, "amplitude": amplitude,
                          "kappa0": 6.1e-11})  # fmt: skip
    c.status = "ok"
    c.metrics = {"column_ratio": column, "rate_ratio": column, "p_mid": p_mid,
                 "relative": relative, "phi0": 0.434}  # fmt: skip
    return c


def test_what_limits_the_compaction_follows_the_numbers():
    # seeds: within 2 x the combined spread -> the packing; beyond it -> drainage / pressure
    assert repro._limited_by((0.59, 0.13, 3), (0.52, 0.02, 3)) == "packing"
    assert repro._limited_by((1.0, 0.05, 3), (0.6, 0.05, 3)) == "drainage"
    assert repro._limited_by((0.3, 0.05, 3), (0.7, 0.05, 3)) == "pore pressure"
    # single runs: 25% of the larger
    assert repro._limited_by((1.64, None, 1), (0.94, None, 1)) == "drainage"
    assert repro._limited_by((1.0, None, 1), (0.9, None, 1)) == "packing"
    assert repro._limited_by((None, None, 0), (0.9, None, 1)) is None
    # the section's sentences carry the numbers and the verdicts of the cases given
    thr = [_case("hpp", 0.25, v, relative=0.004) for v in (0.5, 0.6, 0.7)]
    thr += [_case("dpp", 0.25, v, p_mid=0.64, relative=0.0038) for v in (0.50, 0.52, 0.54)]
    loose = [_case("hpp", 0.25, 1.64), _case("dpp", 0.25, 0.94, p_mid=0.98)]
    text = "\n".join(repro.column_section(thr, loose))
    assert "dpp 0.52, hpp 0.60 u_szC" in text and "limited by the packing" in text
    assert "hpp 1.64, dpp 0.94" in text and "limited by the drainage" in text
    assert "P'/σ0 reaches 0.98" in text


def test_same_within_spread_calls_a_rate_near_zero_inconclusive():
    # 208 +- 37 against 202 +- 52: both well away from zero, difference inside 2 spreads
    assert "independent ✓" in repro._same_within_spread((208, 36.5, 3), (202, 51.6, 3))
    # 41 +- 76 passes the spread test against 202 +- 52, but would pass against zero too
    text = repro._same_within_spread((41, 76, 3), (202, 51.6, 3))
    assert "≤ 2 × combined" in text and "inconclusive" in text and "✓" not in text
    # beyond 2 combined spreads it differs, whatever the sizes
    assert "differs ✗" in repro._same_within_spread((-1.9, 15.3, 3), (288, 42.7, 3))
    assert "needs ≥ 2 seeds" in repro._same_within_spread((1.0, None, 1), (1.0, 0.1, 3))
    # without the looser packing's runs the section has no rows or lines for them
    thr = [_case("hpp", 0.25, v) for v in (0.46, 0.48, 0.50)]
    thr += [_case("dpp", 0.25, v, p_mid=0.46) for v in (0.18, 0.27, 0.36)]
    text = "\n".join(repro.column_section(thr, []))
    assert "seed 1)" not in text and "looser packing" not in text
    assert "limited by the drainage" in text and "The papers find" not in text


def test_the_looser_packings_gamma_010_line_names_the_pore_pressure():
    loose = [_case("hpp", 0.10, 0.35), _case("dpp", 0.10, 0.76, p_mid=0.89)]
    text = "\n".join(repro.column_section([], loose))
    assert "Γ = 0.10, the looser packing: hpp 0.35, dpp 0.76" in text
    assert "the pore pressure speeds the compaction" in text and "reaches 0.89" in text


def test_the_full_stiffness_table_says_how_far_its_sweep_has_got():
    def kn1(n_done, total=4):
        cases = []
        for k in range(total):
            c = _case("hpp", 0.25, 0.5, relative=0.004, seed=k)
            c.status = "ok" if k < n_done else "not run"
            cases.append(c)
        return cases

    assert "not run yet" in repro.stiff_threshold_lines(kn1(0))[0]
    part = "\n".join(repro.stiff_threshold_lines(kn1(1)))
    assert "1 of 4 cases run" in part and "incomplete" in part and "| 0.25 |" in part
    full = repro.stiff_threshold_lines(kn1(4))[0]
    assert "4 of 4 cases run" in full and "these are the verdicts issue 11 asks for" in full


def test_the_full_stiffness_sweep_is_the_softened_one_at_softening_1():
    from liqsim.sweep import load_sweep

    root = Path(__file__).resolve().parents[2]
    soft = load_sweep(root / repro.SWEEPS["threshold"])
    stiff = load_sweep(root / repro.SWEEPS["threshold_kn1"])
    assert [c.id for c in stiff.cases] == [c.id for c in soft.cases]
    for a, b in zip(soft.cases, stiff.cases, strict=True):
        assert b.overrides == {**a.overrides, "contact.softening": 1.0}
    assert stiff.out_dir.name == "scene_a_threshold_kn1"


def test_the_softening_check_takes_its_full_stiffness_runs_from_the_kn1_sweep():
    from liqsim.sweep import load_sweep

    root = Path(__file__).resolve().parents[2]
    check = load_sweep(root / repro.SWEEPS["stiffness"])
    kn1 = load_sweep(root / repro.SWEEPS["threshold_kn1"])
    # no spec is run twice: the check has no papers'-stiffness case of its own
    assert all(c.overrides.get("contact.softening") != 1.0 for c in check.cases)

    def case(cid, **settings):
        c = repro.CaseResult("threshold_kn1", cid, Path("x.nc"),
                             {"amplitude": 4.31e-4, "kappa0": 6.1e-11, "softening": 1.0,
                              **settings})  # fmt: skip
        c.status = "ok"
        return c

    cases = [case(c.id, **repro.settings_of(c.spec)) for c in kn1.cases]
    picked = repro.check_runs_at_full_stiffness(cases)
    assert sorted(c.id for c in picked) == [
        "dpp_g100_s1", "dpp_g250_s1", "hpp_g100_s1", "hpp_g250_s1",
    ]  # fmt: skip
    rows = "\n".join(repro.softening_section([], picked))
    assert "| hpp | 0.10 | Δ⟨φ⟩/φ0 (%) |" in rows


def test_the_profile_section_tells_slip_from_yielding():
    def run(mode, gamma, profile):
        c = repro.CaseResult("stiffness", f"{mode}_{gamma}", Path("x.nc"),
                             {"mode": mode, "gamma": gamma, "softening": 1.0})  # fmt: skip
        c.status = "ok"
        z = (np.arange(NZ) + 0.5) * DZ
        c.series = {"z": z, "transmission_profile": np.asarray(profile, dtype=float)}
        return c

    yielding = np.r_[np.linspace(0.98, 0.7, 13), np.nan, np.nan]
    text = "\n".join(repro.profile_section([run("hpp", 0.25, yielding)]))
    assert "| hpp_0.25 | hpp | 0.25 | 0.980 |" in text
    assert "does not slip on the wall" in text
    slipping = np.r_[np.linspace(0.6, 0.5, 13), np.nan, np.nan]
    text = "\n".join(repro.profile_section([run("hpp", 0.25, slipping)]))
    assert "slip on the wall" in text and "does not slip" not in text
    assert "not run" in repro.profile_section([])[0]


def test_the_seed_paired_softening_check_compares_mean_differences_with_the_spread():
    def run(sweep, mode, gamma, seed, relative, transmission, packing=None):
        c = repro.CaseResult(sweep, f"{mode}_{gamma}_{seed}", Path("x.nc"),
                             {"mode": mode, "gamma": gamma, "seed": seed, "amplitude": 4.31e-4,
                              "kappa0": 6.1e-11})  # fmt: skip
        c.status = "ok"
        c.metrics = {"relative": relative, "transmission": transmission,
                     "packing_fingerprint": packing or f"{seed:016x}"}  # fmt: skip
        return c

    soft = [run("threshold", "hpp", 0.25, s, r, t)
            for s, r, t in ((1, 0.0027, 0.74), (2, 0.0017, 0.73), (3, 0.0037, 0.75))]  # fmt: skip
    full = [run("threshold_kn1", "hpp", 0.25, s, r, t)
            for s, r, t in ((1, 0.0029, 0.70), (2, 0.0028, 0.70), (3, 0.0030, 0.71))]  # fmt: skip
    text = "\n".join(repro.paired_softening_lines(soft, full))
    # compaction: paired differences -0.02, -0.11, +0.07 % (mean -0.02) inside the 0.1 % spread
    assert "| hpp | 0.25 | Δ⟨φ⟩/φ0 (%) | 3 | 0.29 | 0.27 | -0.02 ± 0.09 | 0.1 | yes |" in text
    # transmission: +0.037 on average against a 0.01 spread
    assert "| hpp | 0.25 | transmission | 3 | 0.703 | 0.740 | +0.037 ± 0.006 | 0.010 | no |" in text
    assert "hpp Γ = 0.25: fails" in text
    # one seed paired is no comparison
    text = "\n".join(repro.paired_softening_lines(soft, full[:1]))
    one = "| hpp | 0.25 | transmission | 1 | 0.700 | 0.740 | +0.040 ± — | 0.010 | needs ≥ 2 seeds |"
    assert one in text
    assert "hpp Γ = 0.25: incomplete" in text
    assert "Not paired" not in text
    # a seed whose full-stiffness run started from another realisation is not paired
    other = [*full[:2], run("threshold_kn1", "hpp", 0.25, 3, 0.0030, 0.71, "f" * 16)]
    text = "\n".join(repro.paired_softening_lines(soft, other))
    assert "| hpp | 0.25 | transmission | 2 | 0.700 | 0.735 | +0.035 ± 0.007 | 0.010 | no |" in text
    assert "Not paired, 1 seed(s)" in text and "hpp Γ = 0.25 seed 3" in text


def test_same_packing_by_fingerprint_else_by_grain_count_and_phi0():
    import report_tools

    a = {"packing_fingerprint": "0123456789abcdef", "n_grains": 2275.0, "phi0": 0.432479}
    assert report_tools.same_packing(a, dict(a))
    # a fingerprint outranks a coincidence of grain count and φ0
    assert not report_tools.same_packing(a, {**a, "packing_fingerprint": "f" * 16})
    old = {"packing_fingerprint": "not recorded", "n_grains": 2275.0, "phi0": 0.432479}
    # scene A seed 1 at softening 1e-1 and 1 from one packing: 4e-6 apart
    assert report_tools.same_packing(old, {**old, "phi0": 0.432475})
    # two realisations of seed 2 (same grain count, 1.9e-4 apart) and of seed 1 (2276 grains)
    seed2 = {"n_grains": 2270.0, "phi0": 0.432432}
    assert not report_tools.same_packing(seed2, {**seed2, "phi0": 0.432622})
    assert not report_tools.same_packing(old, {**old, "n_grains": 2276.0})
    assert report_tools.same_packing(old, {"phi0": 0.432479}) is None


def test_the_spring_fix_check_compares_the_paired_difference_with_the_seed_spread():
    def run(sweep, mode, seed, relative, transmission, revision=None):
        c = repro.CaseResult(sweep, f"{mode}_g250_s{seed}", Path("x.nc"),
                             {"mode": mode, "gamma": 0.25, "seed": seed, "amplitude": 4.31e-4,
                              "kappa0": 6.1e-11})  # fmt: skip
        c.status = "ok"
        c.metrics = {"relative": relative, "transmission": transmission}
        if revision:
            c.metrics["source_revision"] = revision
        return c

    study = [run(repro.PRE_FIX, "hpp", s, r, t)
             for s, r, t in ((1, 0.0028, 0.74), (2, 0.0029, 0.73), (3, 0.0035, 0.74))]  # fmt: skip
    here = [run("springfix_prefix", "hpp", 1, 0.0029, 0.76)]
    fix = [run("springfix", "hpp", 1, 0.0030, 0.816, "abc1234")]
    text = "\n".join(repro.spring_fix_lines(study, here, fix))
    # compaction: the fix +0.01 % (paired) inside the 0.038 % spread, the realisation +0.01 %
    assert "| hpp | Δ⟨φ⟩/φ0 (%) | 0.28 | 0.29 | 0.3 | +0.01 | +0.01 | 0.0379 | yes |" in text
    # transmission: the fix +0.056 beyond the 0.006 spread; the realisation +0.020 too
    assert "| hpp | transmission | 0.740 | 0.760 | 0.816 | +0.056 | +0.020 | 0.006 | no |" in text
    assert "| dpp | transmission | not run | not run | not run |" in text
    assert "paired: incomplete" in text
    assert "moved hpp transmission by at least the spread" in text
    # with dpp too, the hpp transmission fails the check: the pre-fix runs are set aside
    dpp = [dataclasses.replace(c, id=c.id.replace("hpp", "dpp"),
                               settings={**c.settings, "mode": "dpp"})
           for c in study + here + fix]  # fmt: skip
    text = "\n".join(repro.spring_fix_lines(study + dpp[:3], here + dpp[3:4], fix + dpp[4:]))
    assert "paired: fails**; the fix moves a number beyond the seed spread" in text
    # a file's own record wins over the stated one
    assert repro.revision_of(fix[0]) == "abc1234"
    assert repro.revision_of(here[0]) == "5aa5f61 (stated; not in the file)"
    assert repro.revision_of(run("threshold", "hpp", 1, 0.0, 1.0)) == "not recorded"


def test_full_stiffness_runs_kept_without_a_revision_are_set_apart(tmp_path):
    """A kept full-stiffness entry without a recorded revision ran before the spring fix:
    the study's table does not use it, and it moves to PRE_FIX, where rebuilds keep it."""
    runs, out = tmp_path / "runs", tmp_path / "out"
    out.mkdir()
    metrics = {"relative": 0.0028, "transmission": 0.74}
    entry = {"settings": {"mode": "hpp", "gamma": 0.25, "amplitude": 4.31e-4, "seed": 1,
             "kappa0": 6.1e-11, "softening": 1.0}, "metrics": metrics,
             "series": {"time": [0.0, 3.0], "relative": [0.0, 0.0064], "z": [0.01, 0.03],
                        "transmission_profile": [1.0, 0.74]}}  # fmt: skip
    recorded = {**entry, "metrics": {**metrics, "source_revision": "abc1234"}}
    kept = {"threshold_kn1/hpp_g250_s1": entry, "threshold_kn1/dpp_g250_s1": recorded}
    (out / repro.KEPT_JSON).write_text(json.dumps(kept))
    groups, _ = repro.collect(runs, kept)
    kn1 = {c.id: c for c in groups["threshold_kn1"]}
    assert kn1["hpp_g250_s1"].status.startswith("superseded (ran at 5aa5f61")
    assert kn1["dpp_g250_s1"].kept  # its revision is recorded: it is used
    text = repro.build_report(runs, out, "test").read_text()
    assert f"| {repro.PRE_FIX} | hpp_g250_s1 (kept) |" in text
    again = repro.read_kept(out / repro.KEPT_JSON)
    assert again[f"{repro.PRE_FIX}/hpp_g250_s1"]["metrics"]["relative"] == 0.0028
    # moved, not copied: a new file for the case can replace the study's entry freely
    assert "threshold_kn1/hpp_g250_s1" not in again
    text = repro.build_report(runs, out, "test").read_text()
    assert f"| {repro.PRE_FIX} | hpp_g250_s1 (kept) |" in text


def test_a_full_stiffness_file_without_a_revision_is_not_used(tmp_path):
    """A result file written before files recorded `source_revision` (a2a2928) ran before
    the tangential-spring fix: the study's table does not read it, whatever its numbers."""
    runs = tmp_path / "runs" / "scene_a_threshold_kn1"
    runs.mkdir(parents=True)
    event = sine_event(3.0, frequency=12.0057)  # Γ = 0.25 at A = 0.431 mm
    ds = make_dataset(Scenario(mode="hpp", rigid=True, t_end=3.0, schedule=(event,)))
    ds.attrs.pop("source_revision", None)
    ds.to_netcdf(runs / "hpp_g250_s1.nc")
    ds.attrs["source_revision"] = "abc1234"
    ds.to_netcdf(runs / "hpp_g250_s2.nc")
    groups, _ = repro.collect(tmp_path / "runs", {})
    kn1 = {c.id: c for c in groups["threshold_kn1"]}
    assert kn1["hpp_g250_s1"].status.startswith("superseded (the file records no source")
    assert not kn1["hpp_g250_s1"].ok and kn1["hpp_g250_s2"].ok


def test_the_front_section_reads_the_reserve_run_not_the_long_one_of_the_same_name(tmp_path):
    """The reserve and the 10 s sweeps both have a `dpp_g250_s1`: the front maps and the
    drained relation are the reserve run's."""
    runs = tmp_path / "runs"
    for sweep, t_end in (("scene_a_reserve", 10.0), ("scene_a_long", 6.0)):
        (runs / sweep).mkdir(parents=True)
        make_dataset(Scenario(t_end=t_end)).to_netcdf(runs / sweep / "dpp_g250_s1.nc")
    groups, front_ds = repro.collect(runs, {})
    assert float(front_ds["time"][-1]) == pytest.approx(10.0, abs=0.05)
    long_run = next(c for c in groups["long"] if c.id == "dpp_g250_s1")
    assert long_run.ok and long_run.analysis is not None


def test_files_and_kept_entries_are_superseded_by_one_rule():
    """No revision, or the file's 'not recorded': before the fix, whether read from a file
    or from a kept entry; only the full-stiffness study is affected."""
    assert repro.superseded({}, "threshold_kn1")
    assert repro.superseded({"source_revision": repro.NOT_RECORDED}, "threshold_kn1")
    assert not repro.superseded({"source_revision": "abc1234"}, "threshold_kn1")
    assert not repro.superseded({}, "threshold")
