"""What `liqsim run` says at the end: the report lines, read back from the result file."""

from __future__ import annotations

from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

from liqsim.analysis import analyze_dataset
from liqsim.analysis.report import run_report
from liqsim.cli import app
from tests.synthetic import Scenario, make_dataset, sine_event

REPO = Path(__file__).resolve().parents[2]


def _file(tmp_path: Path, sc: Scenario) -> tuple[Path, dict]:
    path = tmp_path / "out.nc"
    ds = make_dataset(sc)
    ds.attrs["wall_seconds"] = 42.5
    ds.to_netcdf(path)
    return path, analyze_dataset(ds)


def test_liquefied_dpp_file(tmp_path):
    sc = Scenario(schedule=(sine_event(6.0),), seed=3)
    path, summary = _file(tmp_path, sc)
    assert summary["liquefied"] is True  # the scenario is the drained theory: it liquefies
    lines = run_report(path, plots_dir="figs")
    with xr.open_dataset(path) as ds:
        span = float(ds.time[-1] - ds.time[0])
    assert lines == [
        f"simulated {span:.2f} s in 42.5 s wall time",
        f"settlement {1e3 * summary['settlement']:#.3g} mm",
        f"max P'/σ0 {summary['max_pressure_ratio']:#.3g}",
        f"liquefied: yes (classification `liquefied`, {summary['indicators_passed']} of "
        f"{summary['indicators_available']} indicators pass; rule in docs/analysis.md)",
        f"figures: liqsim analyze {path} --plots figs",
    ]
    assert 0.8 <= summary["max_pressure_ratio"] <= 1.2


def test_rigid_hpp_file_did_not_liquefy(tmp_path):
    sc = Scenario(schedule=(sine_event(4.0),), mode="hpp", rigid=True, seed=4)
    path, summary = _file(tmp_path, sc)
    lines = run_report(path)
    assert lines[2].startswith("max P'/σ0 n/a (hpp mode, no dynamic pore pressure)")
    assert lines[3].startswith(f"liquefied: no (classification `{summary['classification']}`")
    assert summary["liquefied"] is False
    assert lines[4] == f"figures: liqsim analyze {path} --plots plots"


def test_run_prints_the_report_and_quiet_keeps_only_the_path(tmp_path):
    """A `model: front` run through the CLI (a second of wall time)."""
    cfg = REPO / "configs" / "field_front.yaml"
    out = tmp_path / "field.nc"
    res = CliRunner().invoke(app, ["run", str(cfg), "-o", str(out)])
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines[0] == str(out)
    assert lines[1:] == [f"  {line}" for line in run_report(out)]
    # docs/physics.md §4 in closed form: u_terminal × 30 s of shaking = 14.5 mm
    assert lines[1].startswith("  simulated 30.00 s in ")
    assert lines[2] == "  settlement 14.5 mm"
    assert lines[4].startswith("  liquefied: yes")
    quiet = CliRunner().invoke(app, ["run", str(cfg), "-o", str(out), "--quiet"])
    assert quiet.exit_code == 0 and quiet.stdout == f"{out}\n"


def test_a_failing_summary_does_not_fail_the_run(tmp_path, monkeypatch):
    import liqsim.analysis.report as report

    def broken(path, plots_dir="plots"):
        raise RuntimeError("no front today")

    monkeypatch.setattr(report, "run_report", broken)
    out = tmp_path / "field.nc"
    res = CliRunner().invoke(
        app, ["run", str(REPO / "configs" / "field_front.yaml"), "-o", str(out)]
    )
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines() == [
        str(out),
        f"  no summary (no front today); try `liqsim analyze {out}`",
    ]


@pytest.mark.slow
def test_quickstart_run_reports(tmp_path):
    """The README's quickstart scene, as a user runs it (about a minute)."""
    out = tmp_path / "quickstart.nc"
    res = CliRunner().invoke(
        app, ["run", str(REPO / "configs" / "quickstart.yaml"), "-o", str(out)]
    )
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines[0] == str(out) and lines[1].startswith("  simulated 3.00 s in ")
    assert lines[1:] == [f"  {line}" for line in run_report(out)]
    assert lines[-1] == f"  figures: liqsim analyze {out} --plots plots"
