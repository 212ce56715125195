"""A tiny hpp run end to end through the CLI: the result file honours the contract."""

from __future__ import annotations

import subprocess
import sys

import h5py
import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import tiny_spec_dict
from typer.testing import CliRunner

from liqsim.analysis.report import run_report
from liqsim.cli import app
from liqsim.config import build_spec
from liqsim.config.fidelity import PRESETS
from liqsim.output.contract import contract_problems
from liqsim.output.packing_io import read_packing


@pytest.fixture(scope="module")
def tiny_result(tmp_path_factory):
    d = tmp_path_factory.mktemp("tiny")
    cfg = d / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict()))
    out = d / "tiny.nc"
    res = CliRunner().invoke(app, ["run", str(cfg), "-o", str(out), "--quiet"])
    assert res.exit_code == 0, res.output
    assert res.stdout == f"{out}\n"  # --quiet: only the path
    return out


def test_contract(tiny_result):
    assert contract_problems(tiny_result) == []


def test_liqsim_check_passes(tiny_result):
    proc = subprocess.run([sys.executable, "-m", "liqsim", "check", str(tiny_result)],
                          capture_output=True, text=True)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.strip() == "ok"


def test_plausible_physics(tiny_result):
    ds = xr.open_dataset(tiny_result)
    assert ds.attrs["completed"] == 1
    assert 0.38 < ds.attrs["phi0"] < 0.50
    assert ds.max_overlap.max() < 0.01
    assert ds.attrs["n_grains"] > 20
    # the packing was shaken at the default preparation Γ = 0.042 and nothing stronger
    assert ds.attrs["prep_gamma_max"] == pytest.approx(0.042, rel=1e-12)
    # hpp: pressure variables present and zero
    assert float(np.abs(ds.pressure).max()) == 0.0
    assert float(np.abs(ds.pressure_gradient).max()) == 0.0
    # the resolved spec is stored and round-trips
    cfg = yaml.safe_load(ds.attrs["config"])
    assert cfg["contact"]["kn"] == 1.0e5 and cfg["fluid"]["mode"] == "hpp"
    # no preset: `paper`, left out of the stored config (as before the key existed)
    assert ds.attrs["fidelity"] == "paper" and "fidelity" not in cfg
    # the wall follows X = A (1 − cos ωt)
    w = 2 * np.pi * 3.8
    np.testing.assert_allclose(ds.wall_x, 4.31e-3 * (1 - np.cos(w * ds.time)), atol=1e-12)
    # time strictly increasing, last sample at the end of the schedule
    assert float(ds.time[-1]) == pytest.approx(0.5, abs=ds.attrs["dt"])


def test_packing_is_cached_and_reused(tmp_path, monkeypatch):
    """The first run prepares the packing and writes it to the cache; the second finds it
    there and prepares nothing: the cache holds the same one file, untouched (same
    modification time), and both results name it."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("LIQSIM_CACHE", str(cache))
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict()))
    runner = CliRunner()
    outs, files = [], []
    for k, flags in enumerate((["--quiet"], [])):
        out = tmp_path / f"r{k}.nc"
        res = runner.invoke(app, ["run", str(cfg), "-o", str(out), *flags])
        assert res.exit_code == 0, res.output
        outs.append(xr.open_dataset(out))
        files.append({p: p.stat().st_mtime_ns for p in cache.rglob("*.h5")})
    # --quiet prints only the path; without it the run ends with what happened
    lines = res.stdout.splitlines()
    assert lines[0] == str(out) and lines[1:] == [f"  {x}" for x in run_report(out)]
    assert lines[1].startswith("  simulated 0.50 s in ")
    assert lines[-1] == f"  figures: liqsim analyze {out} --plots plots"
    assert len(files[0]) == 1, files[0]  # the first run prepared and cached one packing
    assert files[1] == files[0]  # the second wrote nothing: no new file, same mtime
    (packing,) = files[0]
    assert outs[0].attrs["packing"] == outs[1].attrs["packing"] == str(packing)
    # same spec, same seed, same packing: identical fields
    np.testing.assert_array_equal(outs[0].u_sx.values, outs[1].u_sx.values)


def test_prepare_command_writes_packing(tmp_path):
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict()))
    pk = tmp_path / "pack.h5"
    res = CliRunner().invoke(app, ["prepare", str(cfg), "-o", str(pk)])
    assert res.exit_code == 0, res.output
    assert pk.is_file() and "porosity" in res.output
    assert "coordination number" in res.output
    assert "largest Gamma during preparation 0.042" in res.output
    with h5py.File(pk) as f:
        assert f.attrs["prep_gamma_max"] == pytest.approx(0.042, rel=1e-12)
    # the printed fingerprint is the written packing's
    assert f"fingerprint {read_packing(pk)[0].fingerprint()}" in res.output
    # a run from the explicit packing
    out = tmp_path / "from_pack.nc"
    res = CliRunner().invoke(app, ["run", str(cfg), "-o", str(out), "--quiet",
                                   "--set", f"layer.packing={pk}"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert xr.open_dataset(out).attrs["packing"] == str(pk)
    # and the run records it: it started from that packing
    assert xr.open_dataset(out).attrs["packing_fingerprint"] == read_packing(pk)[0].fingerprint()


def test_the_result_records_the_preset_and_its_knobs(tiny_result, tmp_path):
    """`fidelity: fast` on the tiny scene: same packing (prepared as paper would), softened
    run; the preset is an attribute and the knobs it resolved to are in `config`."""
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict()))
    out = tmp_path / "fast.nc"
    args = ["run", str(cfg), "-o", str(out), "--quiet", "--set", "fidelity=fast",
            "--set", "shaking.0.duration=0.05"]  # fmt: skip
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds, xr.open_dataset(tiny_result) as paper:
        assert ds.attrs["fidelity"] == "fast"
        stored = yaml.safe_load(ds.attrs["config"])
        assert stored["fidelity"] == "fast"
        # the tiny scene's soft contacts (k_n = 1e5 N/m) put its resonance near the shaking
        # at the preset's 1e-2: the resonance guard stiffens it (f0 >= 5 f)
        soft = build_spec({**tiny_spec_dict(), "fidelity": "fast"}).contact.softening
        assert soft > PRESETS["fast"]["contact.softening"]
        assert stored["contact"]["softening"] == soft
        assert stored["layer"]["preparation"]["softening"] == 1.0
        assert ds.attrs["packing"] == paper.attrs["packing"]
        assert ds.attrs["dt"] == pytest.approx(paper.attrs["dt"] / soft**0.5, rel=1e-12)
