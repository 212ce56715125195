"""Ground-motion records (liqsim.records): AT2 and CSV reading, units, window, scale, the
wall displacement against closed forms, Arias intensity, and the errors for files it cannot
interpret.

Tolerances come from the integration scheme (docs/spec.md, "Recorded ground motion"): the
trapezoidal rule integrates a sampled cosine with relative error (ωΔ)²/12 and a piecewise
linear acceleration exactly; the wall interpolates its displacement table linearly
(error h² max|X''|/8).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.errors import LiqsimError
from liqsim.grains.wall import RECORD, wall_motion
from liqsim.records import (
    STANDARD_GRAVITY,
    arias_intensity,
    load_motion,
    normalize_unit,
    parse_column,
    read_record,
)

G = STANDARD_GRAVITY
runner = CliRunner()


def write_at2(path: Path, dt: float, values: np.ndarray, line4: str | None = None,
              units: str = "G", per_line: int = 5) -> Path:  # fmt: skip
    """A PEER NGA file: four header lines, then `per_line` E-notation values a line."""
    head = [
        "PEER NGA STRONG MOTION DATABASE RECORD",
        "Synthetic, 01/01/2000, test station, 090",
        f"ACCELERATION TIME SERIES IN UNITS OF {units}",
        line4 if line4 is not None
        else f"NPTS={values.size:7d}, DT=   {dt:.4f} SEC".replace("0.", " ."),
    ]  # fmt: skip
    vals = [f"{v:15.7E}" for v in values]
    rows = ["".join(vals[i : i + per_line]) for i in range(0, len(vals), per_line)]
    path.write_text("\n".join(head + rows) + "\n")
    return path


def write_csv(path: Path, header: str, t: np.ndarray, y: np.ndarray, sep: str = ",") -> Path:
    rows = [f"{a:.17g}{sep}{b:.17g}" for a, b in zip(t, y, strict=True)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


# --- closed forms -----------------------------------------------------------------------
AMP, FREQ = 2e-3, 2.0  # m, Hz
OMEGA = 2 * math.pi * FREQ


def test_at2_cosine_acceleration_gives_the_closed_form_displacement(tmp_path):
    """a = A ω² cos ωt (in g, DT = 5 ms, 8 whole cycles) from rest: X = A (1 − cos ωt)."""
    dt = 0.005
    t = np.arange(0, 4.0 + 0.5 * dt, dt)
    path = write_at2(tmp_path / "cos.AT2", dt, AMP * OMEGA**2 * np.cos(OMEGA * t) / G)
    m = load_motion(path)
    assert m.source == "AT2" and m.quantity == "acceleration" and m.n_samples == t.size
    assert m.duration == pytest.approx(4.0, abs=1e-12) and m.sample_step == pytest.approx(dt)
    # no drift to remove: v(T) = Aω sin(2π·8) = 0
    assert abs(m.baseline_offset) < 1e-6 * AMP * OMEGA**2
    # trapezoid on the record's 5 ms samples: relative error (ωΔ)²/12 = 3.3e-4 of the
    # velocity, so |ΔX| <= 2A · (ωΔ)²/12; the bound is taken twice
    tol = 2 * 2 * AMP * (OMEGA * dt) ** 2 / 12
    np.testing.assert_allclose(m.displacement, AMP * (1 - np.cos(OMEGA * m.t)), rtol=0, atol=tol)
    np.testing.assert_allclose(m.velocity, AMP * OMEGA * np.sin(OMEGA * m.t), rtol=0,
                               atol=2 * AMP * OMEGA * (OMEGA * dt) ** 2 / 12)  # fmt: skip
    # the wall between table nodes (linear interpolation: + h² A ω²/8)
    s = np.random.default_rng(3).uniform(0, 4.0, 200)
    h = m.t[1] - m.t[0]
    for si in s:
        x, _ = wall_motion(si, RECORD, 0.0, 0.0, 0.0, 0.0, m.t, m.displacement)
        assert abs(x - AMP * (1 - math.cos(OMEGA * si))) < tol + h**2 * AMP * OMEGA**2 / 8
    # after the record the wall holds its last displacement, at rest
    assert wall_motion(5.0, RECORD, 0.0, 0.0, 0.0, 0.1, m.t, m.displacement) == (
        0.1 + m.displacement[-1],
        0.0,
    )
    assert m.pga == pytest.approx(AMP * OMEGA**2, rel=1e-6)
    assert m.pgv == pytest.approx(AMP * OMEGA, rel=1e-3)


def test_constant_acceleration_pulse_and_its_drift(tmp_path):
    """a = a0 up to T1 (then 0 one sample later) on a 1 ms CSV: piecewise linear, so the
    trapezoidal velocity is exact: a0 t, then a0 T1e with T1e = T1 + h/2. The drift (the
    wall would keep moving at a0 T1e) is removed as the constant a0 T1e / T, leaving
    X = X_raw − a0 T1e t²/(2T). The trapezoid over the ramp sample (a quadratic velocity)
    shifts X by a0 h²/8 after it; the tolerance is twice that."""
    a0, t1, total, h = 1.5, 0.2, 0.5, 1e-3
    t = np.round(np.arange(0, total + 0.5 * h, h), 12)
    acc = np.where(t <= t1 + 1e-12, a0, 0.0)
    m = load_motion(write_csv(tmp_path / "pulse.csv", "time_s,acceleration_m_s2", t, acc))
    t1e = t1 + 0.5 * h
    raw = np.where(m.t <= t1, 0.5 * a0 * m.t**2, a0 * t1e * m.t - 0.5 * a0 * t1e**2)
    assert m.residual_velocity == pytest.approx(a0 * t1e, rel=1e-12)
    assert m.baseline_offset == pytest.approx(a0 * t1e / total, rel=1e-9)
    expected = raw - 0.5 * m.baseline_offset * m.t**2
    np.testing.assert_allclose(m.displacement, expected, rtol=0, atol=a0 * h**2 / 4)
    # the wall starts and ends at rest
    assert m.velocity[0] == 0.0 and abs(m.velocity[-1]) < 1e-12
    assert m.displacement[0] == 0.0
    # and keeps its permanent offset X(T) = a0 T1e (T − T1e) − a0 T1e² / 2 − a0 T1e T / 2
    x_end = a0 * t1e * total - 0.5 * a0 * t1e**2 - 0.5 * a0 * t1e * total
    assert m.displacement[-1] == pytest.approx(x_end, abs=a0 * h**2 / 4)
    assert m.pga == pytest.approx(a0)


def test_arias_intensity_of_a_sine_matches_the_closed_form(tmp_path):
    """a = A sin ωt over n whole cycles: I_a = π/(2g) · A² T / 2."""
    a, f, n, dt = 0.3 * G, 1.5, 6, 0.01
    total = n / f
    t = np.linspace(0, total, int(round(total / dt)) + 1)
    m = load_motion(write_at2(tmp_path / "s.AT2", dt, 0.3 * np.sin(2 * math.pi * f * t)))
    expected = math.pi / (2 * G) * a**2 * total / 2
    # 8 significant digits in the file
    assert m.arias == pytest.approx(expected, rel=1e-6)
    assert arias_intensity(t, a * np.sin(2 * math.pi * f * t)) == pytest.approx(expected, rel=1e-12)
    # scaling by k scales I_a by k²
    m2 = load_motion(tmp_path / "s.AT2", scale=2.0)
    assert m2.arias == pytest.approx(4 * m.arias, rel=1e-12)


# --- units, columns, formats ------------------------------------------------------------
def _pulse_motion():
    t = np.arange(0, 0.3 + 5e-4, 1e-3)
    return t, 2.0 * np.sin(2 * math.pi * 5 * t) ** 2  # m/s²


@pytest.mark.parametrize(
    "header, factor, units",
    [
        ("time_s,acceleration_m_s2", 1.0, None),
        ("time,acceleration", 1.0, None),  # plain names are SI
        ("t,acc_g", 1 / G, None),
        ("time (s),accel (g)", 1 / G, None),
        ("Time [s],Acceleration [m/s^2]", 1.0, None),
        ("time (s),accel (cm/s2)", 100.0, None),
        ("t,acc (gal)", 100.0, None),
        ("time,acc", 100.0, "cm/s2"),
        ("time,acc", 1 / G, "g"),
        ("time_s,ground_acc_g", 1 / G, "g"),  # header and `units` agree
    ],
)
def test_acceleration_units_convert_to_si(tmp_path, header, factor, units):
    t, acc = _pulse_motion()
    ref = load_motion(write_csv(tmp_path / "ref.csv", "time_s,acceleration_m_s2", t, acc))
    m = load_motion(write_csv(tmp_path / "m.csv", header, t, acc * factor), units=units)
    np.testing.assert_allclose(m.displacement, ref.displacement, rtol=1e-12, atol=1e-15)
    assert m.pga == pytest.approx(2.0, rel=1e-12)


def test_time_in_milliseconds_semicolons_quotes_and_a_byte_order_mark(tmp_path):
    t, acc = _pulse_motion()
    ref = load_motion(write_csv(tmp_path / "ref.csv", "time_s,acceleration_m_s2", t, acc))
    m = load_motion(write_csv(tmp_path / "ms.csv", "time (ms);acc (m/s2)", t * 1e3, acc, ";"))
    np.testing.assert_allclose(m.displacement, ref.displacement, rtol=1e-9, atol=1e-15)
    path = write_csv(tmp_path / "x.csv", '"Time (s)","Accel (g)",station', t, acc / G)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())  # a spreadsheet's export
    m = load_motion(path)
    np.testing.assert_allclose(m.displacement, ref.displacement, rtol=1e-9, atol=1e-15)


def test_velocity_and_displacement_columns(tmp_path):
    """v = Aω sin ωt in cm/s (whole cycles, no drift) and X in mm give X = A (1 − cos ωt)."""
    h = 1e-3
    t = np.arange(0, 2.0 + 0.5 * h, h)
    closed = AMP * (1 - np.cos(OMEGA * t))
    v = load_motion(write_csv(tmp_path / "v.csv", "time (s),velocity (cm/s)", t,
                              100 * AMP * OMEGA * np.sin(OMEGA * t)))  # fmt: skip
    assert v.quantity == "velocity"
    # trapezoid of a sampled sine: relative (ωh)²/12 of |X| <= 2A; the bound taken twice
    tol = 2 * 2 * AMP * (OMEGA * h) ** 2 / 12
    np.testing.assert_allclose(v.displacement, closed, rtol=0, atol=tol)
    d = load_motion(write_csv(tmp_path / "d.csv", "time_s,disp_mm", t, 1e3 * closed))
    assert d.quantity == "displacement"
    np.testing.assert_allclose(d.displacement, closed, rtol=1e-12, atol=1e-15)
    d2 = load_motion(write_csv(tmp_path / "d2.csv", "t,x_value", t, closed), units="m")
    np.testing.assert_allclose(d2.displacement, closed, rtol=1e-12, atol=1e-15)
    # velocity by central differences of the table: PGV within (ωh)²/6
    assert d.pgv == pytest.approx(AMP * OMEGA, rel=(OMEGA * h) ** 2)


def test_headerless_two_columns_need_units(tmp_path):
    t, acc = _pulse_motion()
    path = tmp_path / "bare.csv"
    path.write_text("\n".join(f"{a:.17g},{b:.17g}" for a, b in zip(t, acc / G, strict=True)))
    m = load_motion(path, units="g")
    assert m.pga == pytest.approx(2.0, rel=1e-12)
    with pytest.raises(LiqsimError, match=r"first row .* is numbers, not a header"):
        load_motion(path)


@pytest.mark.parametrize(
    "line4",
    [
        "NPTS=  {n}, DT=   .0050 SEC",
        "NPTS= {n} DT= 0.005",
        "NPTS={n},DT=5.0E-03 SEC",
        "   {n}    .00500    NPTS, DT",  # the pre-NGA layout
    ],
)
@pytest.mark.parametrize("per_line", [1, 5, 8])
def test_at2_header_variants_and_values_per_line(tmp_path, line4, per_line):
    values = np.linspace(-0.2, 0.3, 23)
    path = write_at2(tmp_path / "v.at2", 0.005, values, line4=line4.format(n=23),
                     per_line=per_line)  # fmt: skip
    rec = read_record(path)
    np.testing.assert_allclose(rec.y, values * G, rtol=1e-7)
    np.testing.assert_allclose(rec.t, np.arange(23) * 0.005, rtol=1e-12)


def test_at2_velocity_units_from_line_3(tmp_path):
    path = write_at2(tmp_path / "v.VT2", 0.01, np.ones(4), units="CM/S")
    path.write_text(path.read_text().replace("ACCELERATION", "VELOCITY"))
    rec = read_record(path)
    assert rec.quantity == "velocity" and rec.y == pytest.approx(0.01 * np.ones(4))


@pytest.mark.parametrize(
    "text, expected",
    [("m/s^2", "m/s2"), ("M/S/S", "m/s2"), ("m s-2", "m/s2"), ("m_s2", "m/s2"),
     ("cm/sec/sec", "cm/s2"), ("m/s²", "m/s2"), ("cm_s", "cm/s"), ("G", "g"),
     ("m/sec2", "m/s2"), ("seconds", "seconds"), ("sec", "s")],
)  # fmt: skip
def test_unit_spellings(text, expected):
    assert normalize_unit(text) == expected


def test_column_names():
    assert parse_column("time_s") == ("time", "s")
    assert parse_column("acceleration_m_s2") == ("acceleration", "m/s2")
    assert parse_column("velocity (cm/s)") == ("velocity", "cm/s")
    assert parse_column("disp_m") == ("displacement", "m")
    assert parse_column("station") == (None, None)
    assert parse_column("Time (seconds)") == ("time", "seconds")
    assert parse_column("Acc. (g)") == ("acceleration", "g")
    assert parse_column("Time(s)") == ("time", "s")
    assert parse_column("acc._g") == ("acceleration", "g")


# --- window and scaling -----------------------------------------------------------------
def test_window_cuts_and_starts_at_rest(tmp_path):
    dt = 0.005
    t = np.arange(0, 10.0 + 0.5 * dt, dt)
    acc = np.where((t >= 3.0) & (t <= 5.0), 0.1, 0.0)  # in g
    path = write_at2(tmp_path / "w.AT2", dt, acc)
    m = load_motion(path, start=2.0, end=6.0)
    assert m.duration == pytest.approx(4.0, abs=1e-9)
    assert m.n_samples == 801
    assert m.t[0] == 0.0 and m.velocity[0] == 0.0
    full = load_motion(path)
    assert full.duration == pytest.approx(10.0, abs=1e-9)
    # the window holds the whole pulse: the same PGA and Arias intensity
    assert m.pga == pytest.approx(full.pga) and m.arias == pytest.approx(full.arias, rel=1e-12)
    # a window of the quiet part is at rest
    quiet = load_motion(path, start=6.0)
    assert quiet.pga == 0.0 and np.all(quiet.displacement == 0.0)
    with pytest.raises(LiqsimError, match=r"shaking\.2\.start.*fewer than two samples"):
        load_motion(path, start=20.0, key="shaking.2")


def test_scale_and_scale_to_pga(tmp_path):
    t, acc = _pulse_motion()
    path = write_csv(tmp_path / "m.csv", "time_s,acceleration_m_s2", t, acc)
    ref = load_motion(path)
    double = load_motion(path, scale=2.0)
    np.testing.assert_allclose(double.displacement, 2 * ref.displacement, rtol=1e-12)
    assert double.pga == pytest.approx(4.0) and double.scale == 2.0
    to = load_motion(path, scale_to_pga=0.5 * G)
    assert to.pga == pytest.approx(0.5 * G, rel=1e-12)
    assert to.scale == pytest.approx(0.5 * G / 2.0)
    np.testing.assert_allclose(to.displacement, to.scale * ref.displacement, rtol=1e-12,
                               atol=1e-15)  # fmt: skip
    rest = write_csv(tmp_path / "rest.csv", "time_s,acc_g", t, 0 * t)
    with pytest.raises(LiqsimError, match=r"`shaking\.0\.scale_to_pga`: 1\.0.*at rest"):
        load_motion(rest, scale_to_pga=1.0, key="shaking.0")


# --- files it cannot interpret ----------------------------------------------------------
@pytest.mark.parametrize(
    "content, units, needles",
    [
        ("seconds,value\n0,1\n1,2\n", None,
         ["'seconds'", "'value'", "no time column", "Accepted", "acc_g", "velocity (cm/s)"]),
        ("time,station\n0,1\n1,2\n", None, ["'time'", "'station'", "no motion column"]),
        ("time_s,acc_g,disp_m\n0,1,0\n1,2,0\n", None,
         ["several motion columns", "give `units` to pick one"]),
        ("time_s,acc (kg)\n0,1\n1,2\n", None, ["'acc (kg)' has units 'kg'", "g, m/s2"]),
        ("time_s,acc_g\n0,1\n1,2\n", "m/s2", ["says 'g'", "`units` is 'm/s2'"]),
        ("time_s,acc\n0,1\n1,2\n", "m/s", ["is a acceleration", "velocity unit"]),
        ("time_s,acc_g\n0,1\n0,2\n", None, ["Time must increase", "from 0.0 to 0.0"]),
        ("time_s,acc_g\n0,1\n1,abc\n", None, ["'1,abc'", "no numbers"]),
        ("time_s,acc_g\n0,1\n", None, ["at least two rows"]),
        ("", None, ["no rows"]),
        ("time (h),acc_g\n0,1\n1,2\n", None, ["time units 'h'"]),
    ],
)  # fmt: skip
def test_csv_errors_say_what_was_found_and_what_is_accepted(tmp_path, content, units, needles):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(LiqsimError) as err:
        load_motion(path, units=units, key="shaking.1")
    msg = str(err.value)
    assert msg.startswith("Invalid value for `shaking.1.") and "bad.csv" in msg, msg
    for needle in needles:
        assert needle in msg, (needle, msg)


def test_at2_errors(tmp_path):
    values = np.zeros(10)
    short = write_at2(tmp_path / "short.AT2", 0.01, values, line4="NPTS=   12, DT= .0100 SEC")
    with pytest.raises(LiqsimError, match=r"NPTS = 12 but the file holds 10 values"):
        load_motion(short)
    bad = write_at2(tmp_path / "bad.AT2", 0.01, values, line4="NPTS and DT unknown")
    with pytest.raises(LiqsimError, match=r"gives no `NPTS= n, DT= step`"):
        load_motion(bad)
    ok = write_at2(tmp_path / "ok.AT2", 0.01, values)
    with pytest.raises(LiqsimError, match=r"`shaking\.0\.units`: 'm/s2'.*says 'G'"):
        load_motion(ok, units="m/s2", key="shaking.0")
    with pytest.raises(LiqsimError, match=r"`shaking\.0\.units`: 'furlong'. Allowed: g, m/s2"):
        load_motion(ok, units="furlong", key="shaking.0")
    with pytest.raises(LiqsimError, match=r"`shaking\.0\.file`: .*nope.AT2'. The file does not"):
        load_motion(tmp_path / "nope.AT2", key="shaking.0")


# --- `liqsim validate` on a record event -------------------------------------------------
def _spec(tmp_path: Path, event: dict) -> Path:
    import yaml
    from conftest import tiny_spec_dict

    cfg = tmp_path / "spec.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict(shaking=[event, {"rest": 0.25}])))
    return cfg


def test_validate_prints_the_record_and_counts_its_steps(tmp_path):
    dt = 0.005
    t = np.arange(0, 20.0 + 0.5 * dt, dt)
    write_at2(tmp_path / "rec.AT2", dt, 0.2 * np.sin(2 * math.pi * 1.0 * t))
    cfg = _spec(tmp_path, {"waveform": "record", "file": "rec.AT2", "start": 5, "end": 7.5})
    res = runner.invoke(app, ["validate", str(cfg)])
    assert res.exit_code == 0, res.output
    out = res.output
    assert (
        "shaking.0: AT2 acceleration record rec.AT2: 501 samples at 0.005 s, window 5.0 s to 7.5 s"
        in out
    )
    lines = {ln.strip().split("  ")[0]: ln for ln in out.splitlines()}
    assert lines["duration"].split()[1] == "2.5"
    pga = float(lines["PGA"].split()[1])
    assert pga == pytest.approx(0.2 * G, rel=1e-6)
    arias = float(lines["Arias intensity"].split()[2])
    assert arias == pytest.approx(math.pi / (2 * G) * (0.2 * G) ** 2 * 2.5 / 2, rel=1e-5)
    # the record's 2.5 s and the 0.25 s rest are simulated; steps = T / dt
    sim = float(next(ln for ln in out.splitlines() if "simulated time" in ln).split()[2])
    assert sim == pytest.approx(2.75)
    dt_run = float(next(ln for ln in out.splitlines() if ln.strip().startswith("dt ")).split()[1])
    steps = int(next(ln for ln in out.splitlines() if ln.strip().startswith("steps")).split()[1])
    assert steps == pytest.approx(2.75 / dt_run, rel=1e-3)
    wall = float(next(ln for ln in out.splitlines() if "estimated wall" in ln).split()[3])
    assert wall > 0


@pytest.mark.parametrize(
    "event, needles",
    [
        ({"waveform": "record", "file": "nope.AT2"},
         ["shaking.0.file", "nope.AT2", "does not exist"]),
        ({"waveform": "record", "file": "bad.csv"}, ["shaking.0.file", "'when'", "Accepted"]),
        ({"waveform": "record", "file": "bad.csv", "units": "kg"},
         ["shaking.0.units", "'kg'", "m/s2"]),
        ({"waveform": "record", "file": "bad.csv", "start": 3, "end": 1},
         ["shaking.0", "before `end`"]),
        ({"waveform": "record", "file": "bad.csv", "scale": 2, "scale_to_pga": 1},
         ["shaking.0", "not both"]),
        ({"waveform": "sine", "amplitude": 1e-3, "frequency": 5, "duration": 1, "file": "x.csv"},
         ["shaking.0", "`file` applies to `waveform: record`"]),
        ({"waveform": "record", "file": "bad.csv", "scale_to_pga": True},
         ["shaking.0.scale_to_pga", "True", "boolean"]),
    ],
)  # fmt: skip
def test_validate_refuses_bad_record_events(tmp_path, event, needles):
    (tmp_path / "bad.csv").write_text("when,what\n0,1\n1,2\n")
    res = runner.invoke(app, ["validate", str(_spec(tmp_path, event))])
    assert res.exit_code == 2, res.output
    assert res.output.startswith("error: ") and "Traceback" not in res.output
    for needle in needles:
        assert needle in res.output, (needle, res.output)
