"""Schedule parsing, event times and shaking measures; the classification rule."""

from __future__ import annotations

import math

import numpy as np
import pytest

from liqsim.analysis import AnalysisOptions
from liqsim.analysis.indicators import classify
from liqsim.analysis.shaking import parse_schedule, resolve_timeline, shaking_measures
from liqsim.errors import LiqsimError

OPT = AnalysisOptions()


def test_schedule_times_with_rest_and_until():
    config = {
        "shaking": [
            {"waveform": "one_minus_cos", "amplitude": 4.31e-4, "frequency": 9.32,
             "until": {"front_height": 0.5}},
            {"rest": 1.0},
            {"waveform": "sine", "amplitude": 4.31e-4, "frequency": 6.59, "duration": 2.0},
        ]
    }  # fmt: skip
    time = np.arange(0, 8, 0.01)
    online = np.where(time > 1.0, 0.1 * (time - 0.995), np.nan)  # 0.14 m at t = 2.395 s
    events = resolve_timeline(parse_schedule(config), time, online, 0.28, np.ones_like(time))
    assert [e.kind for e in events] == ["shake", "rest", "shake"]
    assert events[0].end == pytest.approx(2.4) and events[0].end_rule == "until"
    assert events[1].start == pytest.approx(2.4) and events[1].end == pytest.approx(3.4)
    assert events[2].end == pytest.approx(5.4) and events[2].end_rule == "duration"


def test_until_not_reached_ends_with_the_wall_motion_or_record():
    config = {"shaking": [{"waveform": "sine", "until": {"front_height": 0.9}}]}
    time = np.arange(0, 5, 0.01)
    wall = np.where(time < 3.0, np.cos(time * 50), 0.0)
    (ev,) = resolve_timeline(parse_schedule(config), time, np.full(time.size, np.nan), 0.3, wall)
    assert ev.end == pytest.approx(5.0 - 0.01) and ev.end_rule == "record end"
    config = {"shaking": [{"waveform": "record", "file": "m.csv"}]}
    (ev,) = resolve_timeline(parse_schedule(config), time, np.full(time.size, np.nan), 0.3, wall)
    assert ev.end == pytest.approx(2.99, abs=0.02) and ev.end_rule == "wall motion"


def test_harmonic_measures():
    (ev,) = parse_schedule(
        {"shaking": [{"waveform": "sine", "amplitude": 4.31e-4, "frequency": 13.19,
                      "duration": 5}]}
    )  # fmt: skip
    m = shaking_measures(ev, 2640.0, np.zeros(2), np.zeros(2))
    w = 2 * math.pi * 13.19
    assert m["pgv"] == pytest.approx(4.31e-4 * w)
    assert m["pga"] == pytest.approx(4.31e-4 * w**2)
    assert m["gamma"] == pytest.approx(4.31e-4 * w**2 / 9.81)
    assert m["energy_density"] == pytest.approx(2640 * (4.31e-4 * w) ** 2 / 4)
    # the 2023 manuscript's "high" seismic power at 13.19 Hz: 11.1 J m-3 s-1
    assert m["seismic_power"] == pytest.approx(11.1, rel=0.01)


def test_record_measures_come_from_the_wall_motion():
    (ev,) = parse_schedule({"shaking": [{"waveform": "record", "file": "m.csv", "duration": 4}]})
    time = np.arange(0, 4, 0.001)
    a, f = 1e-3, 5.0
    wall = a * 2 * math.pi * f * np.cos(2 * math.pi * f * time)
    resolve_timeline([ev], time, np.full(time.size, np.nan), 0.3, wall)
    m = shaking_measures(ev, 2640.0, time, wall)
    assert m["measured_from"] == "wall motion"
    assert m["frequency"] == pytest.approx(f, rel=0.01)
    assert m["pgv"] == pytest.approx(a * 2 * math.pi * f, rel=1e-3)
    assert m["pga"] == pytest.approx(a * (2 * math.pi * f) ** 2, rel=0.01)


def test_bad_schedule_entries():
    with pytest.raises(LiqsimError, match="shaking.1"):
        parse_schedule({"shaking": [{"rest": 1.0}, "shake!"]})
    with pytest.raises(LiqsimError, match="amplitude"):
        parse_schedule({"shaking": [{"waveform": "sine", "amplitude": "big", "duration": 1}]})


@pytest.mark.parametrize(
    ("args", "label"),
    [
        ((True, 0.98, None, 1.0, 0.1, True), "liquefied"),
        ((True, 0.98, None, 1.0, 0.9, True), "partial"),
        ((False, 0.1, None, 0.0, 1.0, True), "not"),
        ((True, None, 0.95, 1.1, 0.2, False), "liquefied"),  # hpp: contact stress instead
        ((True, None, None, 1.1, 0.2, False), "liquefied"),  # hpp, no normal_stress: 3 left
        ((True, None, None, None, None, False), "partial"),  # too few indicators
        ((False, 0.3, None, 3.0, 1.0, True), "not"),  # fast free fall is not u_terminal
    ],
)
def test_classification_rule(args, label):
    verdict = classify(*args, OPT)
    assert verdict["classification"] == label
    assert verdict["liquefied"] is (label == "liquefied")
