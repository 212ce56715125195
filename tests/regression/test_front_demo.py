"""The dpp demo column liquefies and grows a compaction front whose velocity the drained theory
predicts on average over realisations (slow: about ten minutes)."""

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
SEEDS = (1, 2, 3)


def _demo(tmp_path: Path, seed: int) -> tuple[dict, Path]:
    spec = load_spec(CONFIG, [f"seed={seed}"])
    # the run (and the packing prepared for it) is one realisation per seed and thread
    # count; pin two threads so the test checks the same three everywhere
    threads = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        path = run(spec, tmp_path / f"demo_s{seed}.nc", quiet=True)
    finally:
        numba.set_num_threads(threads)
    return analyze_file(path), path


@pytest.mark.slow
def test_front_demo_liquefies_and_the_theory_predicts_its_front_on_average(tmp_path):
    ratios, errors = [], []
    for seed in SEEDS:
        summary, path = _demo(tmp_path, seed)
        keys = ("classification", "front_velocity", "front_velocity_ratio", "t_i", "t_f",
                "phi0", "delta_phi", "delta_phi_error", "delta_phi_balance",
                "settling_velocity", "u_terminal")  # fmt: skip
        print(seed, {k: summary[k] for k in keys})
        assert summary["liquefied"] is True
        assert summary["max_pressure_ratio"] > 0.9
        # above the front the grains settle at the drained terminal velocity (physics §4)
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
        # scene A validity (issue 11): Δφ from the porosity within 25% of the mass balance
        assert summary["delta_phi_status"] == "ok"
        assert summary["delta_phi"] == pytest.approx(balance, rel=0.25)
        assert summary["delta_phi_consistent"] is True

        # the theory's velocity (1 − φ0)/Δφ u_szC carries Δφ's error, 29-37 % on this narrow
        # column; one realisation's ratio scatters with s.d. 0.19 (0.81-1.30 over six,
        # docs/verification.md), so a per-run band is not asserted, only printed
        ratio = summary["front_velocity_ratio"]
        rel = np.hypot(
            summary["front_velocity_theory_error"] / summary["front_velocity_theory"],
            summary["front_velocity_error"] / summary["front_velocity"],
        )
        ratios.append(ratio)
        errors.append(rel * ratio)
    # the papers: "a good prediction for the front velocity"; issue 11's band, over the three
    # realisations (docs/verification.md: 1.10 on two threads, 1.05 over six)
    print("ratios", ratios, "errors", errors)
    assert 0.8 <= float(np.mean(ratios)) <= 1.25
