"""`liqsim sweep` end to end on the tiny scene: local workers, resume, a failing case, Dask."""

from __future__ import annotations

import csv
import math

import pytest
import xarray as xr
import yaml
from conftest import tiny_spec_dict
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.sweep import SUMMARY_FIELDS, available_cores, run_sweep

DURATION = 0.15


def _write_sweep(folder, cases, name="sweep.yaml"):
    spec = tiny_spec_dict()
    spec["shaking"][0]["duration"] = DURATION
    (folder / "base.yaml").write_text(yaml.safe_dump(spec))
    sweep = {"base": "base.yaml", "cases": cases, "out_dir": "runs"}
    path = folder / name
    path.write_text(yaml.safe_dump(sweep, sort_keys=False))
    return path


def _rows(path):
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweep_local")
    path = _write_sweep(
        folder, {"low": {"shaking.0.amplitude": 2.0e-3}, "high": {"shaking.0.amplitude": 4.31e-3}}
    )
    res = CliRunner().invoke(app, ["sweep", str(path), "--workers", "2"])
    assert res.exit_code == 0, res.output
    return path


def test_two_cases_two_workers(local_sweep):
    runs = local_sweep.parent / "runs"
    assert sorted(p.name for p in runs.glob("*.nc")) == ["high.nc", "low.nc"]
    rows = _rows(runs / "summary.csv")
    assert [r["id"] for r in rows] == ["low", "high"]
    assert [float(r["shaking.0.amplitude"]) for r in rows] == [2.0e-3, 4.31e-3]
    assert all(r["status"] == "ok" and r["error"] == "" for r in rows)
    assert set(SUMMARY_FIELDS) <= set(rows[0])
    for r in rows:
        with xr.open_dataset(runs / r["result"]) as ds:
            assert ds.attrs["completed"] == 1
            assert ds.attrs["name"] == f"tiny-{r['id']}"
            assert float(ds.time[-1]) == pytest.approx(DURATION, abs=2 * ds.attrs["dt"])
            if "threads" in ds.attrs:
                assert int(r["threads"]) == ds.attrs["threads"]
        # two workers share this machine's cores: workers x threads <= cores
        assert 2 * int(r["threads"]) <= max(2, available_cores())
        # the analysis summary of each case: PGV = A ω of its own shaking
        pgv = float(r["shaking.0.amplitude"]) * 2 * math.pi * 3.8
        assert float(r["pgv"]) == pytest.approx(pgv, rel=1e-3)
        # 0.15 s of shaking is shorter than one 0.4 s analysis window: no front can be
        # fitted, so neither case can be classified liquefied
        assert r["liquefied"] == "false"
        assert r["front_velocity"] == ""
        with xr.open_dataset(runs / r["result"]) as ds:
            assert float(r["u_terminal"]) == pytest.approx(ds.attrs["u_terminal"], rel=1e-12)


def test_resume_rewrites_nothing(local_sweep):
    runs = local_sweep.parent / "runs"
    before = {p.name: p.stat().st_mtime_ns for p in runs.glob("*.nc")}
    rows_before = _rows(runs / "summary.csv")
    res = CliRunner().invoke(app, ["sweep", str(local_sweep), "--workers", "2", "--resume"])
    assert res.exit_code == 0, res.output
    assert "0 run, 2 skipped" in res.output
    after = {p.name: p.stat().st_mtime_ns for p in runs.glob("*.nc")}
    assert after == before
    assert sorted(p.name for p in runs.iterdir() if p.name != "summary.csv") == [
        "high.nc",
        "low.nc",
    ]
    assert _rows(runs / "summary.csv") == rows_before


def test_another_spec_on_the_same_out_dir_warns_and_keeps_files(local_sweep):
    # a second spec naming only "low" shares the out_dir: its summary leaves "high" out, and
    # says so, while high.nc stays (runs after the test above, which reads the 2-row summary)
    runs = local_sweep.parent / "runs"
    other = _write_sweep(
        local_sweep.parent, {"low": {"shaking.0.amplitude": 2.0e-3}}, name="other.yaml"
    )
    res = CliRunner().invoke(app, ["sweep", str(other), "--resume"])
    assert res.exit_code == 0, res.output
    assert "lists 1 case(s) this sweep does not name (high)" in " ".join(res.output.split())
    assert [r["id"] for r in _rows(runs / "summary.csv")] == ["low"]
    assert (runs / "high.nc").is_file()


def test_bad_override_is_reported_and_others_run(tmp_path):
    path = _write_sweep(
        tmp_path, {"good": {"shaking.0.frequency": 3.8}, "typo": {"contact.knn": 1.0e5}}
    )
    res = CliRunner().invoke(app, ["sweep", str(path), "--workers", "2"])
    assert res.exit_code == 1, res.output
    assert "failed: typo" in res.output
    rows = {r["id"]: r for r in _rows(tmp_path / "runs" / "summary.csv")}
    assert rows["good"]["status"] == "ok"
    assert rows["typo"]["status"] == "failed"
    assert "contact.knn" in rows["typo"]["error"]
    assert rows["typo"]["result"] == "" and rows["typo"]["front_velocity"] == ""
    assert (tmp_path / "runs" / "good.nc").is_file()
    assert not (tmp_path / "runs" / "typo.nc").exists()


def test_run_error_is_reported(tmp_path):
    """A case that fails inside the run (a missing record file) is a failed row too."""
    path = _write_sweep(
        tmp_path,
        {"missing": {"shaking.0": {"waveform": "record", "file": "nowhere.csv"}},
         "fine": {}},
    )  # fmt: skip
    result = run_sweep(path, workers=2)
    assert result.failed == ["missing"]
    rows = {r["id"]: r for r in result.rows}
    assert "nowhere.csv" in rows["missing"]["error"]
    assert rows["fine"]["status"] == "ok"


def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    path = _write_sweep(
        tmp_path, {"f1": {"shaking.0.frequency": 3.0}, "f2": {"shaking.0.frequency": 3.8}}
    )
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        result = run_sweep(path, scheduler=cluster.scheduler_address)
    assert result.failed == [] and sorted(result.ran) == ["f1", "f2"]
    rows = _rows(tmp_path / "runs" / "summary.csv")
    assert [r["id"] for r in rows] == ["f1", "f2"]
    for r in rows:
        with xr.open_dataset(tmp_path / "runs" / r["result"]) as ds:
            assert ds.attrs["completed"] == 1
        assert float(r["frequency"]) == pytest.approx(float(r["shaking.0.frequency"]))


def test_a_crash_keeps_finished_rows_and_resume_completes(tmp_path):
    path = _write_sweep(tmp_path, {"first": {}, "second": {"shaking.0.frequency": 3.0}})

    def crash_after_first_case(msg):
        if msg.startswith("[1/2]"):
            raise RuntimeError("simulated crash of the sweep process")

    with pytest.raises(RuntimeError):
        run_sweep(path, workers=1, progress=crash_after_first_case)
    runs = tmp_path / "runs"
    rows = _rows(runs / "summary.csv")
    assert [(r["id"], r["status"]) for r in rows] == [("first", "ok")]
    first = (runs / "first.nc").stat().st_mtime_ns
    result = run_sweep(path, workers=1, resume=True)
    assert result.skipped == ["first"] and result.ran == ["second"]
    assert (runs / "first.nc").stat().st_mtime_ns == first
    assert [r["id"] for r in _rows(runs / "summary.csv")] == ["first", "second"]
