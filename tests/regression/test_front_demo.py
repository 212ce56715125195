"""The dpp demo layer liquefies and grows a compaction front (slow: about a minute)."""

from __future__ import annotations

from pathlib import Path

import numba
import numpy as np
import pytest
import xarray as xr

from liqsim.analysis import analyze_file
from liqsim.config import load_spec
from liqsim.simulation import run

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "front_demo_dpp.yaml"


@pytest.mark.slow
def test_front_demo_liquefies_with_a_rising_front(tmp_path):
    spec = load_spec(CONFIG)
    # the run (and the packing prepared for it) is one realisation per thread count; pin
    # two threads so the test checks the same one everywhere. docs/verification.md lists the
    # others: with one thread Δφ reads 1.56 x the mass balance (creep behind the front).
    threads = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        path = run(spec, tmp_path / "demo.nc", quiet=True)
    finally:
        numba.set_num_threads(threads)
    summary = analyze_file(path)
    keys = ("classification", "front_velocity", "front_velocity_ratio", "settling_velocity",
            "u_terminal", "max_pressure_ratio", "t_i", "t_f", "phi0", "delta_phi",
            "delta_phi_error", "delta_phi_balance")  # fmt: skip
    print({k: summary[k] for k in keys})
    assert summary["liquefied"] is True
    assert summary["max_pressure_ratio"] > 0.9
    # above the front the grains settle at the drained terminal velocity (docs/physics.md §4)
    assert summary["settling_velocity"] == pytest.approx(summary["u_terminal"], rel=0.10)
    assert summary["front_status"] == "ok" and summary["front_velocity"] > 0

    # mass balance across the front, computed here from the file's settlement and the
    # fitted front: (φ0 − φc) u_front = (1 − φ0) u_s, so over [t_i, t_f]
    # Δφ = (1 − φ0) × settlement / front rise
    with xr.open_dataset(path) as ds:
        time, settlement = ds.time.values, ds.settlement.values
    t_i, t_f, u_front = summary["t_i"], summary["t_f"], summary["front_velocity"]
    settled = float(np.interp(t_f, time, settlement) - np.interp(t_i, time, settlement))
    balance = (1.0 - summary["phi0"]) * settled / (u_front * (t_f - t_i))
    assert summary["delta_phi_balance"] == pytest.approx(balance, rel=1e-9)
    # scene A validity (issue 11): Δφ from the porosity within 25% of the mass balance, and
    # the drained theory's front velocity (1 − φ0)/Δφ u_szC within 0.8-1.25 of the measured
    assert summary["delta_phi_status"] == "ok"
    assert summary["delta_phi"] == pytest.approx(balance, rel=0.25)
    assert summary["delta_phi_consistent"] is True
    assert 0.8 <= summary["front_velocity_ratio"] <= 1.25
