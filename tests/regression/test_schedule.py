"""Shaking schedules end to end: sine -> rest -> sine, `until: front_height`, `record` events.

Small runs of the tiny scene (tests/conftest.py). numba runs on one thread here: on a loaded
two-core machine the parallel kernels' launch cost dominates such small layers (a run of
52 grains is ~10x slower on two contended threads than on one).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest
import xarray as xr
from conftest import tiny_spec_dict

from liqsim.analysis import front_height
from liqsim.config import build_spec
from liqsim.simulation import run

AMPLITUDE = 4.31e-3
FREQUENCY = 3.8  # Γ = A ω² / g = 0.25
FRONT_STOP = 0.4  # `until: {front_height: ...}` as a fraction of H


@pytest.fixture
def one_thread():
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def _run(tmp_path, name, **sections):
    spec = build_spec(tiny_spec_dict(**sections))
    out = run(spec, tmp_path / f"{name}.nc", quiet=True)
    with xr.open_dataset(out) as ds:
        return ds.load()


def test_sine_rest_sine(tmp_path, one_thread):
    durations = (0.1, 0.1, 0.1)
    shaking = [
        {"waveform": "sine", "amplitude": AMPLITUDE, "frequency": FREQUENCY, "duration": 0.1},
        {"rest": 0.1},
        {"waveform": "sine", "amplitude": AMPLITUDE, "frequency": FREQUENCY, "duration": 0.1},
    ]
    ds = _run(tmp_path, "sine_rest_sine", shaking=shaking)
    dt = ds.attrs["dt"]
    t = ds.time.values
    start, end = ds.attrs["event_start"], ds.attrs["event_end"]
    assert ds.attrs["completed"] == 1
    # the run ends at the end of the schedule
    assert t[-1] == pytest.approx(sum(durations), abs=2 * dt)
    np.testing.assert_allclose(end - start, durations, atol=2 * dt)
    np.testing.assert_allclose(start[1:], end[:-1])
    # during the rest the wall is still, at the displacement the first sine left it
    rest = (t > start[1] + 0.5 * dt) & (t < end[1] + 0.5 * dt)
    assert rest.sum() >= 9
    assert np.all(ds.wall_u.values[rest] == 0.0)
    x_rest = ds.wall_x.values[rest]
    assert np.all(x_rest == x_rest[0])
    omega = 2 * math.pi * FREQUENCY
    assert x_rest[0] == pytest.approx(AMPLITUDE * math.sin(omega * end[0]), abs=1e-12)
    assert abs(x_rest[0]) > 0.5 * AMPLITUDE  # a non-trivial standstill
    # both sines move the wall; the second starts from where the wall stood
    first = t < end[0] - 0.5 * dt
    second = t > start[2] + 0.5 * dt
    assert np.abs(ds.wall_u.values[first]).max() > 0.5 * AMPLITUDE * omega
    expected = x_rest[0] + AMPLITUDE * np.sin(omega * (t[second] - start[2]))
    np.testing.assert_allclose(ds.wall_x.values[second], expected, atol=1e-12)
    # per-event shaking measures: the rest has none
    np.testing.assert_allclose(ds.attrs["event_pgv"], [AMPLITUDE * omega, 0.0, AMPLITUDE * omega])


def test_until_front_height_stops_event(tmp_path, one_thread):
    """A dpp column 16 cm high (~300 grains) stops its event when the front reaches 0.4 H.

    κ0 is 5x the scene-A 6.1e-11 m²: the front then rises 5x faster and the fluid is
    coupled 5x less often, so the front is well up the column within ~1 s instead of ~5 s.
    The trigger sits below the front detector's ceiling in so short a column: its 10 cm
    depth window counts heights above the surface as not settling, so the detected front
    tops out near 0.55 H. Measured (2026-12-15, seeds 1-3 at this width): 0.4 H reached at
    0.46-1.12 s, 0.5 H at 1.03-1.67 s with a maximum of 0.54-0.56 H; at 10 cm width
    (~150 grains) 2 of 4 seeds never reached 0.5 H. The old 10 cm, 0.5 H version passed or
    failed with the last bits of the contact arithmetic.
    """
    cap = 4.0
    ds = _run(
        tmp_path,
        "until",
        layer={"width": 0.2, "height": 0.16},
        fluid={"mode": "dpp", "permeability": 3.05e-10},
        shaking=[
            {
                "waveform": "one_minus_cos",
                "amplitude": AMPLITUDE,
                "frequency": FREQUENCY,
                "duration": cap,
                "until": {"front_height": FRONT_STOP},
            }
        ],
    )
    assert ds.attrs["completed"] == 1
    t = ds.time.values
    height = ds.attrs["layer_height"]
    assert t[-1] < cap - 0.5, "the event ran to its cap: the front never reached 0.4 H"
    # a one-element array attribute reads back as a scalar
    assert np.atleast_1d(ds.attrs["event_end"])[0] == pytest.approx(t[-1])
    h = front_height(t, ds.z.values, ds.u_sz.values, ds.attrs["u_terminal"])
    # reached at one of the samples since the last check (every 5 samples; the front is
    # noisy and can drop back below between checks), and not earlier
    assert np.any(h[-5:] >= FRONT_STOP * height)
    assert not np.any(h[:-5] >= FRONT_STOP * height)
    assert t[-1] > 0.3  # the column took its time to compact (first detection ~0.4 s)


def _write_at2(path, dt, acc_g):
    """A PEER NGA record: four header lines, then five E-notation values a line (in g)."""
    head = [
        "PEER NGA STRONG MOTION DATABASE RECORD",
        "Synthetic 10 Hz burst, 01/01/2000, test station, 000",
        "ACCELERATION TIME SERIES IN UNITS OF G",
        f"NPTS={acc_g.size:6d}, DT= {dt:.4f} SEC",
    ]
    vals = [f"{v:15.7E}" for v in acc_g]
    rows = ["".join(vals[i : i + 5]) for i in range(0, len(vals), 5)]
    path.write_text("\n".join(head + rows) + "\n")


def test_record_event_follows_the_closed_form_of_an_at2_record(tmp_path, one_thread):
    """a(t) = A ω² cos ωt + c over two whole cycles, from an AT2 file in g.

    From rest, the trapezoidal velocity is Aω sin ωt + c t; its end value cT is the drift
    the baseline removes (c), leaving X = A (1 − cos ωt) exactly but for the trapezoid's
    relative error (ωh)²/12 = 8e-5 and the wall's linear interpolation between table
    nodes, h² A ω²/8 = 2.5e-7 m: within 1e-6 m (0.05 % of A).
    """
    from liqsim.records import STANDARD_GRAVITY

    h, amp, omega, offset = 5e-4, 2e-3, 2 * math.pi * 10.0, 0.05
    t = np.arange(0.0, 0.2 + 0.5 * h, h)
    acc = amp * omega**2 * np.cos(omega * t) + offset
    _write_at2(tmp_path / "burst.AT2", h, acc / STANDARD_GRAVITY)
    ds = _run(
        tmp_path, "record", shaking=[{"waveform": "record", "file": str(tmp_path / "burst.AT2")}]
    )
    assert ds.attrs["completed"] == 1
    dt = ds.attrs["dt"]
    time = ds.time.values
    assert time[-1] == pytest.approx(t[-1], abs=2 * dt)
    expected = amp * (1.0 - np.cos(omega * time))
    np.testing.assert_allclose(ds.wall_x.values, expected, rtol=0, atol=1e-6)
    # without the baseline the offset would drift the wall by c T²/2 = 1 mm by the end
    assert abs(ds.wall_x.values[-1]) < 1e-6 and 0.5 * offset * t[-1] ** 2 > 9e-4
    # the result's event measures are the record's: PGA = Aω² + c, PGV = Aω
    assert np.atleast_1d(ds.attrs["event_pga"])[0] == pytest.approx(
        amp * omega**2 + offset, rel=1e-6
    )
    assert np.atleast_1d(ds.attrs["event_pgv"])[0] == pytest.approx(amp * omega, rel=1e-3)


def test_record_file_may_start_with_a_comment(tmp_path):
    from liqsim.records import load_motion

    csv = tmp_path / "motion.csv"
    csv.write_text("# a comment\ntime,displacement\n0.0,0.0\n0.001,1e-6\n0.002,2e-6\n")
    rec = load_motion(csv)
    np.testing.assert_allclose(rec.displacement, [0.0, 1e-6, 2e-6])
