"""`analyze_file`: JSON, the `analysis` group (idempotent, contract intact) and figures."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

from liqsim.analysis import analyze_dataset, analyze_file
from tests.synthetic import Scenario, make_dataset, sine_event

FIGURES = {
    "settling_velocity.png",
    "horizontal_velocity.png",
    "pressure_ratio.png",
    "pressure_profiles.png",
    "pressure_depths.png",
    "settlement.png",
    "front.png",
}


def check_result(path: Path) -> str:
    """`liqsim check` in a fresh process: its output ('ok' or the problems)."""
    run = subprocess.run(
        [sys.executable, "-m", "liqsim", "check", str(path)], capture_output=True, text=True
    )
    return run.stdout.strip() + run.stderr.strip()


@pytest.fixture(scope="module")
def result_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("run") / "out.nc"
    make_dataset(Scenario(schedule=(sine_event(6.0),), seed=11)).to_netcdf(path)
    return path


def test_synthetic_file_satisfies_the_contract(result_file):
    assert check_result(result_file) == "ok"


def test_analyze_file_writes_json_group_and_figures(result_file, tmp_path):
    json_path, plots = tmp_path / "summary.json", tmp_path / "plots"
    summary = analyze_file(result_file, json_path=json_path, plots_dir=plots)
    on_disk = json.loads(json_path.read_text())
    assert on_disk == json.loads(json.dumps(summary))
    assert on_disk["liquefied"] is True and on_disk["front_velocity"] > 0
    assert summary["stored"] == "analysis group"
    # same numbers as the in-memory analysis
    with xr.open_dataset(result_file) as root:
        assert analyze_dataset(root)["front_velocity"] == summary["front_velocity"]
    with xr.open_dataset(result_file, group="analysis") as group:
        assert group.sizes["time"] == 701
        assert group["front_height"].attrs["units"] == "m"
        fh = group["front_height"].values
        assert np.isfinite(fh).sum() > 300 and np.nanmax(fh) < 0.28
        assert group.attrs["liquefied"] == 1
        assert group.attrs["front_velocity"] == pytest.approx(summary["front_velocity"])
        assert json.loads(group.attrs["summary_json"])["t_e"] == summary["t_e"]
    assert {p.name for p in plots.iterdir()} == FIGURES
    for name in FIGURES:
        data = (plots / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    assert sorted(Path(p).name for p in summary["figures"]) == sorted(FIGURES)
    # the analysed file still satisfies the result-file contract
    assert check_result(result_file) == "ok"


def test_analyze_file_twice_gives_the_same_file(tmp_path):
    path = tmp_path / "out.nc"
    make_dataset(Scenario(schedule=(sine_event(4.0),), seed=2)).to_netcdf(path)
    with xr.open_dataset(path) as root:
        before = root.load()
    first = analyze_file(path)
    size = path.stat().st_size
    with xr.open_dataset(path, group="analysis") as g:
        group1 = g.load()
    second = analyze_file(path)
    assert second == first
    assert path.stat().st_size == size
    with xr.open_dataset(path, group="analysis") as g:
        xr.testing.assert_identical(g.load(), group1)
    with xr.open_dataset(path) as root:
        xr.testing.assert_identical(root.load(), before)
    assert check_result(path) == "ok"


def test_a_stale_analysis_group_of_another_layout_is_replaced(tmp_path):
    path = tmp_path / "out.nc"
    make_dataset(Scenario(schedule=(sine_event(3.0),), seed=4)).to_netcdf(path)
    with netCDF4.Dataset(path, "a") as nc:
        g = nc.createGroup("analysis")
        g.createDimension("time", 3)
        g.createVariable("old", "f8", ("time",))[:] = [1.0, 2.0, 3.0]
    analyze_file(path)
    with xr.open_dataset(path, group="analysis") as g:
        assert "old" not in g and g.sizes["time"] == 401
    assert check_result(path) == "ok"
