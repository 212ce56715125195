"""`model: front` runs of a 5 m layer of real sand against docs/physics.md §4 in closed form.

The front model is exact kinematics, so most checks hold to rounding; the issue's 3 %
settlement tolerance is asserted and the measured error printed (`pytest -s`).
"""

from __future__ import annotations

import csv
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from liqsim.config import build_spec, load_spec
from liqsim.errors import LiqsimError
from liqsim.front import run_front
from liqsim.output.contract import contract_problems

REPO = Path(__file__).resolve().parents[2]

H, PHI0, DPHI, KAPPA0, D = 5.0, 0.40, 0.004, 5.0e-11, 2.0e-4
PHI_C = PHI0 - DPHI
ETA, RHO_S, RHO_F, G = 1.0e-3, 2640.0, 1000.0, 9.81
U_TERMINAL = KAPPA0 / ETA * (1 - PHI0) * (RHO_S - RHO_F) * G  # 4.83e-4 m/s
U_FRONT = (1 - PHI0) / DPHI * U_TERMINAL  # 0.0724 m/s
FULL_SETTLEMENT = H * DPHI / (1 - PHI_C)  # 33.1 mm
WALL_LIMIT = 10.0  # s: "finish in seconds"


def ev(ds: xr.Dataset, name: str):
    """Per-event attribute `event_<name>` (NetCDF stores one-element arrays as scalars)."""
    value = ds.attrs[f"event_{name}"]
    return value if isinstance(value, str) else np.atleast_1d(value)


def shake(duration=30.0, amplitude=1.0e-3, frequency=5.0, **extra):
    event = {"waveform": "sine", "amplitude": amplitude, "frequency": frequency}
    if duration is not None:
        event["duration"] = duration
    event.update(extra)
    return event


def field_spec(shaking, front=None, fluid=None, interval=0.25):
    data = {
        "name": "front-test",
        "model": "front",
        "grains": {"diameter": {"distribution": "constant", "mean": D}, "density": RHO_S},
        "layer": {"height": H},
        "fluid": {"permeability": KAPPA0, **(fluid or {})},
        "front": {"phi0": PHI0, "delta_phi": DPHI, **(front or {})},
        "shaking": shaking,
        "output": {"interval": interval},
    }
    return build_spec(data)


def run(spec, tmp_path, name="out.nc"):
    start = time.perf_counter()
    path = run_front(spec, tmp_path / name)
    wall = time.perf_counter() - start
    ds = xr.open_dataset(path).load()
    ds.close()
    return ds, wall, path


def write_summary(path, law=lambda sp: 0.003 * sp**0.3):
    sp = np.geomspace(0.5, 20.0, 8)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "seismic_power", "delta_phi"])
        w.writerows([[f"s{i}", s, law(s)] for i, s in enumerate(sp)])
    return path


def test_settlement_cut_off_by_end_of_shaking(tmp_path):
    """30 s of shaking stops the front at ~2.2 m: settlement = u_terminal x 30 s."""
    ds, wall, path = run(field_spec([shake(30.0)]), tmp_path)
    expected = U_TERMINAL * 30.0
    err = abs(float(ds.settlement[-1]) - expected) / expected
    print(
        f"cut-off: settlement {float(ds.settlement[-1]):.6g} m, expected {expected:.6g} m, "
        f"relative error {err:.2e}, wall {wall:.2f} s"
    )
    assert err < 0.03
    assert wall < WALL_LIMIT
    assert ev(ds, "stop") == "shaking ended"
    assert float(ev(ds, "front_end")[0]) == pytest.approx(U_FRONT * 30.0, rel=1e-9)
    assert ds.attrs["u_terminal"] == pytest.approx(U_TERMINAL, rel=1e-12)
    assert ds.attrs["front_velocity_theory"] == pytest.approx(U_FRONT, rel=1e-12)
    assert contract_problems(path) == []
    assert int(ds.attrs["completed"]) == 1


def test_settlement_when_front_sweeps_layer(tmp_path):
    """120 s of shaking: the front meets the settling surface; settlement H Δφ/(1 − φc)."""
    ds, wall, path = run(field_spec([shake(120.0)]), tmp_path)
    err = abs(float(ds.settlement[-1]) - FULL_SETTLEMENT) / FULL_SETTLEMENT
    t_e = H * DPHI / ((1 - PHI_C) * U_TERMINAL)  # front meets the surface
    print(
        f"sweep: settlement {float(ds.settlement[-1]):.6g} m, expected {FULL_SETTLEMENT:.6g} m, "
        f"relative error {err:.2e}, t_e {float(ds.attrs['t_e']):.4f} s, wall {wall:.2f} s"
    )
    assert err < 0.03
    assert wall < WALL_LIMIT
    assert ev(ds, "stop") == "front met surface"
    assert float(ds.attrs["t_e"]) == pytest.approx(t_e, rel=1e-9)
    # after t_e nothing settles; the whole layer is at phi_c
    late = ds.time.values > t_e + 1.0
    assert np.all(ds.u_sz.values[late] == 0.0)
    interior = ds.z.values < ds.surface_height.values[-1] - ds.attrs["grid_dz"]
    assert ds.porosity.values[-1, interior] == pytest.approx(PHI_C, abs=1e-12)
    assert contract_problems(path) == []
    assert int(ds.attrs["completed"]) == 1


def test_fields_are_drained_theory(tmp_path):
    """Darcy in the drained limit: u_sz = (κ0/η) ∂P'/∂z in every sub-layer clear of the front
    and the surface; P' lithostatic above the front and uniform below; solid conserved."""
    ds, _, _ = run(field_spec([shake(30.0)], front={"t_i": 2.0}), tmp_path)
    dz = ds.attrs["grid_dz"]
    z = ds.z.values
    t = ds.time.values
    active = (t > 2.0) & (t <= 30.0)
    zf = np.where(active, U_FRONT * (t - 2.0), np.nan)
    surface = ds.surface_height.values
    clear = (np.abs(z[None, :] - zf[:, None]) > dz) & (z[None, :] < surface[:, None] - dz)
    clear &= active[:, None]
    darcy = KAPPA0 / ETA * ds.pressure_gradient.values
    assert np.allclose(ds.u_sz.values[clear], darcy[clear], rtol=1e-9, atol=1e-15)
    buoyant = (RHO_S - RHO_F) * G
    above = clear & (z[None, :] > zf[:, None])
    below = clear & (z[None, :] < zf[:, None])
    p = ds.pressure.values
    lith = (1 - PHI0) * buoyant * (surface[:, None] - z[None, :])
    assert np.allclose(p[above], np.broadcast_to(lith, p.shape)[above], rtol=1e-9)
    at_front = (1 - PHI0) * buoyant * (surface - zf)
    assert np.allclose(p[below], np.broadcast_to(at_front[:, None], p.shape)[below], rtol=1e-9)
    # no settling and no P' before t_i or after the shaking
    assert np.all(ds.u_sz.values[~active] == 0) and np.all(p[~active] == 0)
    solid = ((1 - ds.porosity.values) * dz).sum(axis=1)
    assert solid == pytest.approx((1 - PHI0) * H, rel=1e-12)
    assert float(ds.settlement[-1]) == pytest.approx(U_TERMINAL * 28.0, rel=1e-9)
    mean_phi = 1 - (1 - PHI0) * H / surface
    assert ds.mean_porosity.values == pytest.approx(mean_phi, rel=1e-12)
    # wall motion and horizontal velocity: wall below the front, attenuated above
    w = 2 * np.pi * 5.0
    assert ds.wall_x.values[1:] == pytest.approx(1e-3 * np.sin(w * t[1:]), abs=1e-12)
    assert np.allclose(
        ds.u_sx.values[below], np.broadcast_to(ds.wall_u.values[:, None], p.shape)[below]
    )
    assert np.all(ds.u_sx.values[above] == 0)


@pytest.mark.parametrize("water_level", [3.0, 4.99])
def test_water_table_below_surface(tmp_path, water_level):
    """docs/physics.md §4: compaction ends when the front meets the water level, after
    (WL0 − z0)/(u_front − u_fz), or when the water reaches the surface, after
    (H − WL0)/(u_fz + u_szC), whichever comes first (both before the shaking ends here)."""
    spec = field_spec([shake(120.0)], fluid={"water_level": water_level})
    ds, wall, path = run(spec, tmp_path)
    u_fz = (1 - PHI0) / PHI0 * U_TERMINAL
    t_meet = water_level / (U_FRONT - u_fz)
    t_surface = (H - water_level) / (u_fz + U_TERMINAL)
    t_e = min(t_meet, t_surface)
    print(
        f"water table {water_level} m: t_e {float(ds.attrs['t_e']):.4f} s (meet {t_meet:.4f}, "
        f"surface {t_surface:.4f}), wall {wall:.2f} s"
    )
    assert float(ds.attrs["t_e"]) == pytest.approx(t_e, rel=1e-9)
    expected_stop = "front met water level" if t_meet < t_surface else "water reached surface"
    assert ev(ds, "stop") == expected_stop
    assert float(ds.settlement[-1]) == pytest.approx(U_TERMINAL * t_e, rel=1e-9)
    level = float(ev(ds, "water_level_end")[0])
    assert level == pytest.approx(min(water_level + u_fz * t_e, H - U_TERMINAL * t_e), rel=1e-9)
    # P' = 0 at and above the water level, and the initial sigma0 carries the dry crust
    k = int(np.searchsorted(ds.time.values, 0.5 * t_e))
    wl_now = water_level + u_fz * float(ds.time.values[k])
    assert np.all(ds.pressure.values[k, ds.z.values > wl_now] == 0)
    top = ds.z.values > water_level
    assert ds.sigma0.values[top] == pytest.approx(
        (1 - PHI0) * RHO_S * G * np.clip(H - ds.z.values[top], 0, None), rel=1e-9, abs=1e-9
    )
    assert contract_problems(path) == []


def test_until_then_weaker_event_continues(tmp_path):
    """Scene C rules: event 1 stops at H/2 (`until`), a rest, then a weaker event whose front
    starts where the first stopped."""
    schedule = [
        shake(None, until={"front_height": 0.5}),
        {"rest": 1.0},
        shake(20.0, amplitude=0.5e-3),
    ]
    ds, wall, path = run(field_spec(schedule), tmp_path)
    start, end = ev(ds, "start"), ev(ds, "end")
    f0, f1 = ev(ds, "front_start"), ev(ds, "front_end")
    assert ev(ds, "stop") == "until front_height; shaking ended"
    # the detector stops within one output interval of the front passing H/2 (plus its lag)
    assert 0.5 * H <= f1[0] <= 0.5 * H + U_FRONT * (0.25 + 0.4)
    assert ev(ds, "restart").tolist() == [1.0, 0.0]
    assert f0[1] == pytest.approx(f1[0], rel=1e-12)
    assert f1[1] == pytest.approx(f1[0] + U_FRONT * 20.0, rel=1e-9)
    t = ds.time.values
    rest = (t > end[0]) & (t <= start[1])
    assert np.all(ds.u_sz.values[rest] == 0) and np.all(ds.pressure.values[rest] == 0)
    assert np.ptp(ds.settlement.values[rest]) == 0
    k = int(np.searchsorted(t, start[1] + 1.0))
    settling = ds.u_sz.values[k] < -0.99 * U_TERMINAL
    z_settle = ds.z.values[settling]
    front_now = f1[0] + U_FRONT * (t[k] - start[1])
    dz = ds.attrs["grid_dz"]
    # the lowest fully settling sub-layer is the first one above the front
    assert front_now + 0.5 * dz - 1e-9 <= z_settle.min() <= front_now + 1.5 * dz
    total = U_TERMINAL * (end[0] + 20.0)
    assert float(ds.settlement[-1]) == pytest.approx(total, rel=1e-9)
    assert contract_problems(path) == []
    assert wall < WALL_LIMIT


def test_stronger_event_recompacts_from_z0(tmp_path):
    """With Δφ(Sp) from a calibration, a second, stronger event re-liquefies the compacted
    band: its front starts at z0 again and compacts it further to φ0 − Δφ(Sp2)."""
    summary = write_summary(tmp_path / "summary.csv")
    schedule = [shake(None, until={"front_height": 0.5}), {"rest": 1.0}, shake(10.0, 2e-3)]
    spec = field_spec(schedule, front={"calibration": str(summary), "delta_phi": None})
    ds, _, path = run(spec, tmp_path)
    sp = ev(ds, "seismic_power")
    assert sp[1] > sp[0]
    dphi = ev(ds, "delta_phi")
    assert dphi == pytest.approx(0.003 * sp**0.3, rel=1e-9)
    assert ev(ds, "restart").tolist() == [1.0, 1.0]
    assert ev(ds, "front_start").tolist() == [0.0, 0.0]
    assert ds.attrs["calibration_r2"] == pytest.approx(1.0)
    t = ds.time.values
    start = ev(ds, "start")[1]
    # in the band compacted by event 1 (phi_c1) the front runs at (1-phi_c1)/(phi_c1-phi_c2) u
    phi_c1, phi_c2 = PHI0 - dphi[0], PHI0 - dphi[1]
    fast = (1 - phi_c1) / (phi_c1 - phi_c2) * U_TERMINAL
    # at the first sample of event 2 the settling reaches down to the base again, far below
    # where event 1 left its front
    k = int(np.searchsorted(t, start, side="right"))
    dz = ds.attrs["grid_dz"]
    lowest = ds.z.values[ds.u_sz.values[k] < -0.99 * U_TERMINAL].min()
    assert lowest <= fast * (t[k] - start) + 1.5 * dz < 0.1 * ev(ds, "front_end")[0]
    assert ev(ds, "front_end")[1] == pytest.approx(fast * 10.0, rel=1e-9)
    swept = ds.z.values < 0.9 * fast * 10.0
    assert ds.porosity.values[-1, swept] == pytest.approx(phi_c2, abs=1e-12)
    assert contract_problems(path) == []


def test_constant_delta_phi_stronger_event_has_nothing_to_recompact(tmp_path):
    """Without a calibration Δφ does not depend on Sp: a stronger event restarts at z0 but the
    band is already at φc, so the front crosses it at once and settling resumes above it."""
    schedule = [shake(10.0), {"rest": 1.0}, shake(10.0, amplitude=2e-3)]
    ds, _, _ = run(field_spec(schedule), tmp_path)
    assert ev(ds, "restart").tolist() == [1.0, 1.0]
    f1 = ev(ds, "front_end")
    assert f1[1] == pytest.approx(f1[0] + U_FRONT * 10.0, rel=1e-9)


def test_analyze_recovers_theory_front_velocity(tmp_path):
    """`liqsim analyze` on front-model output: front velocity within 5 % of the theory's."""
    analysis = pytest.importorskip(
        "liqsim.analysis", reason="liqsim.analysis (analyze_dataset) is not importable yet"
    )
    if not hasattr(analysis, "analyze_dataset"):
        pytest.skip("liqsim.analysis has no analyze_dataset yet")
    for duration in (30.0, 120.0):
        ds, _, _ = run(field_spec([shake(duration)]), tmp_path, f"out{duration:.0f}.nc")
        summary = analysis.analyze_dataset(ds)
        theory = ds.attrs["front_velocity_theory"]
        err = abs(summary["front_velocity"] - theory) / theory
        print(
            f"analyze ({duration:.0f} s): front velocity {summary['front_velocity']:.6g} m/s, "
            f"theory {theory:.6g} m/s, relative error {err:.2e}"
        )
        assert err < 0.05
        assert summary["delta_phi"] == pytest.approx(DPHI, rel=0.05)
        assert summary["settlement"] == pytest.approx(float(ds.settlement[-1]), rel=1e-9)


def test_until_stop_is_where_analyze_finds_it(tmp_path):
    analysis = pytest.importorskip("liqsim.analysis", reason="liqsim.analysis not importable")
    if not hasattr(analysis, "analyze_dataset"):
        pytest.skip("liqsim.analysis has no analyze_dataset yet")
    schedule = [shake(None, until={"front_height": 0.5}), {"rest": 1.0}, shake(20.0, 0.5e-3)]
    ds, _, _ = run(field_spec(schedule), tmp_path)
    events = analysis.analyze_dataset(ds)["events"]
    assert events[0]["end_rule"] == "until"
    assert events[0]["end"] == pytest.approx(float(ev(ds, "end")[0]), abs=1e-9)
    assert events[1]["start"] == pytest.approx(float(ev(ds, "start")[1]), abs=1e-9)


def test_onset_delay_t_i(tmp_path):
    ds, _, _ = run(field_spec([shake(30.0)], front={"t_i": 5.0, "z0": 0.5}), tmp_path)
    assert float(ds.settlement[-1]) == pytest.approx(U_TERMINAL * 25.0, rel=1e-9)
    assert float(ev(ds, "front_end")[0]) == pytest.approx(0.5 + U_FRONT * 25.0, rel=1e-9)
    t = ds.time.values
    assert np.all(ds.settlement.values[t <= 5.0] == 0)


def test_small_layer_uses_dem_bins(tmp_path):
    """Scene-B-sized layer of 1 cm grains: sub-layers of output.bin_height mean diameters."""
    data = {
        "model": "front",
        "layer": {"height": 1.44},
        "fluid": {"permeability": 6.6e-11},
        "front": {"phi0": 0.4337, "delta_phi": 0.004},
        "shaking": [shake(2.0, amplitude=4.31e-4, frequency=9.32)],
        "output": {"interval": 0.01},
    }
    ds, _, path = run(build_spec(data), tmp_path)
    dz = 2.0 * 0.01
    assert ds.sizes["z"] == int(np.ceil(1.44 / dz)) + 1
    assert ds.z.values == pytest.approx((np.arange(ds.sizes["z"]) + 0.5) * dz)
    assert ds.attrs["grid_rule"].startswith("bins of output.bin_height")
    assert contract_problems(path) == []


def test_record_waveform(tmp_path):
    t = np.linspace(0.0, 10.0, 1001)
    x = 2e-3 * np.sin(2 * np.pi * 2.0 * t)
    np.savetxt(
        tmp_path / "motion.csv", np.c_[t, x], delimiter=",", header="time_s,disp_m", comments=""
    )
    spec = field_spec([{"waveform": "record", "file": str(tmp_path / "motion.csv")}])
    ds, _, path = run(spec, tmp_path)
    assert float(ds.time[-1]) == pytest.approx(10.0)
    assert ds.wall_x.values == pytest.approx(np.interp(ds.time.values, t, x), abs=1e-12)
    pgv = 2e-3 * 2 * np.pi * 2.0
    assert ev(ds, "pgv")[0] == pytest.approx(pgv, rel=0.01)
    assert ev(ds, "seismic_power")[0] == pytest.approx(RHO_S * pgv**2 / 4 * 2.0, rel=0.02)
    assert float(ds.settlement[-1]) == pytest.approx(U_TERMINAL * 10.0, rel=1e-9)
    assert contract_problems(path) == []


def test_config_file_runs(tmp_path):
    spec = load_spec(REPO / "configs" / "field_front.yaml")
    ds, wall, path = run(spec, tmp_path)
    assert contract_problems(path) == []
    assert wall < WALL_LIMIT
    assert ds.attrs["model"] == "front"


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"fluid": {"mode": "hpp"}}, "fluid.mode"),
        ({"front": {"z0": 6.0}}, "front.z0"),
        ({"front": {"calibration": "summary.csv", "delta_phi": 0.004}}, "front.calibration"),
        ({"front": {"calibration": "/nonexistent/summary.csv", "delta_phi": None}}, "does not"),
        ({"front": {"delta_phi": None}}, "front.delta_phi"),
    ],
)
def test_bad_front_settings_are_user_errors(tmp_path, kwargs, key):
    spec = field_spec([shake(1.0)], **kwargs)
    with pytest.raises(LiqsimError, match=key.replace(".", r"\.")) as err:
        run_front(spec, tmp_path / "bad.nc")
    assert "front." in str(err.value) or "fluid.mode" in str(err.value)
    assert not (tmp_path / "bad.nc").exists()


def test_extrapolated_calibration_beyond_phi0_is_refused_before_writing(tmp_path):
    summary = write_summary(tmp_path / "summary.csv", law=lambda sp: 0.01 * sp**2)
    spec = field_spec(
        [shake(1.0, amplitude=0.05)], front={"calibration": str(summary), "delta_phi": None}
    )
    with pytest.raises(LiqsimError, match=r"front\.calibration.*extrapolated"):
        run_front(spec, tmp_path / "bad.nc")
    assert not (tmp_path / "bad.nc").exists()


def test_until_without_analysis_uses_theory_front(tmp_path, monkeypatch):
    """If liqsim.analysis cannot be imported, `until` stops on the theory front instead."""
    monkeypatch.setitem(sys.modules, "liqsim.analysis", None)  # import raises ImportError
    ds, _, _ = run(field_spec([shake(None, until={"front_height": 0.5})]), tmp_path)
    assert ds.attrs["until_rule"].startswith("theory front height")
    front = float(ev(ds, "front_end")[0])
    assert 0.5 * H <= front <= 0.5 * H + U_FRONT * 0.25 + 1e-9


def test_cli_run(tmp_path):
    from typer.testing import CliRunner

    from liqsim.cli import app

    out = tmp_path / "cli.nc"
    result = CliRunner().invoke(
        app, ["run", str(REPO / "configs" / "field_front.yaml"), "-o", str(out), "--quiet"]
    )
    assert result.exit_code == 0, result.output
    assert contract_problems(out) == []
    bad = CliRunner().invoke(
        app,
        [
            "run",
            str(REPO / "configs" / "field_front.yaml"),
            "-o",
            str(out),
            "--set",
            "front.z0=9.0",
        ],
    )
    assert bad.exit_code != 0 and "front.z0" in bad.output
