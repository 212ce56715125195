"""Progress lines: the plain log line, the labelled one a sweep case writes, durations."""

from __future__ import annotations

import math

import pytest
from conftest import tiny_spec_dict

from liqsim import progress, simulation
from liqsim.config import build_spec
from liqsim.progress import Progress, duration_text
from liqsim.sweep import case as sweep_case


@pytest.mark.parametrize(
    "seconds, text",
    [(5.0, "5 s"), (119.4, "119 s"), (150.0, "2.5 min"), (7199.0, "120.0 min"),
     (9000.0, "2.50 h"), (math.inf, "?")],
)  # fmt: skip
def test_duration_text(seconds, text):
    assert duration_text(seconds) == text


def test_a_labelled_progress_logs_prefixed_lines_even_on_a_terminal(monkeypatch):
    lines = []
    monkeypatch.setattr(progress, "stderr_line", lines.append)
    monkeypatch.setattr(progress.sys.stderr, "isatty", lambda: True, raising=False)
    p = Progress(1000, 1e-5, label="s6", log_every=0.0)
    assert p.bar is None  # no live bar: sweep workers share one stderr
    p.update(250, 0.0025)
    p.update(250, 0.0050)
    assert len(lines) == 2 and all(line.startswith("s6: t = ") for line in lines)
    assert " 50.0%" in lines[1] and "ETA" in lines[1]
    quiet = Progress(1000, 1e-5, quiet=True, log_every=0.0)
    quiet.update(500, 0.005)
    assert len(lines) == 2  # quiet and unlabelled: nothing
    rare = Progress(1000, 1e-5, label="s7", log_every=3600.0)
    rare.update(500, 0.005)
    assert len(lines) == 2  # not yet an hour since the start: no line
    resumed = Progress(1000, 1e-5, label="s8", log_every=0.0)
    resumed.resume_from(600)  # a resumed case: 600 steps were done in an earlier sitting
    resumed.update(100, 0.007)
    assert lines[-1].startswith("s8: t = 0.007 s") and " 70.0%" in lines[-1]


def test_a_sweep_case_reports_its_progress_under_its_id(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(simulation, "SWEEP_LOG_EVERY", 0.0)
    spec = build_spec(tiny_spec_dict(shaking=[{"waveform": "sine", "amplitude": 1e-3,
                                               "frequency": 5.0, "duration": 0.05}]))  # fmt: skip
    path = sweep_case._run_dem(spec, tmp_path / "c1.nc", False, "c1")
    assert path.is_file()
    err = capsys.readouterr().err
    assert "c1: t = " in err and "%" in err
    # the case stays quiet otherwise: no "wrote ..." line, only the labelled progress lines
    assert "wrote" not in err
    assert all(line.startswith("c1: ") for line in err.splitlines() if line.strip())
