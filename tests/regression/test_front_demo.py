"""The dpp demo layer liquefies and grows a compaction front (slow: about a minute)."""

from __future__ import annotations

from pathlib import Path

import pytest

from liqsim.analysis import analyze_file
from liqsim.config import load_spec
from liqsim.simulation import run

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "front_demo_dpp.yaml"


@pytest.mark.slow
def test_front_demo_liquefies_with_a_rising_front(tmp_path):
    spec = load_spec(CONFIG)
    summary = analyze_file(run(spec, tmp_path / "demo.nc", quiet=True))
    print({k: summary[k] for k in ("classification", "front_velocity", "settling_velocity",
                                   "u_terminal", "max_pressure_ratio", "t_i", "t_f")})  # fmt: skip
    assert summary["liquefied"] is True
    assert summary["max_pressure_ratio"] > 0.9
    # above the front the grains settle at the drained terminal velocity (docs/physics.md §4)
    assert summary["settling_velocity"] == pytest.approx(summary["u_terminal"], rel=0.10)
    assert summary["front_velocity"] is not None and summary["front_velocity"] > 0
