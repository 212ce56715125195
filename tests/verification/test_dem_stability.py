"""A DEM time step beyond its bound is caught at run time, with the step and the bound named."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from conftest import tiny_spec_dict
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.config import build_spec
from liqsim.errors import InstabilityError
from liqsim.grains.state import GrainState
from liqsim.model import Model


def test_run_with_huge_time_step_is_stopped_with_clear_message(tmp_path):
    spec = tiny_spec_dict(time={"dt": 2.0e-4})  # soft grains: t_col ≈ 8.4e-5 s
    cfg = tmp_path / "bad_dt.yaml"
    cfg.write_text(yaml.safe_dump(spec))
    out = tmp_path / "bad.nc"
    res = CliRunner().invoke(app, ["run", str(cfg), "-o", str(out), "--quiet"])
    assert res.exit_code != 0
    assert "dt = 0.0002" in res.output and "sqrt(2) t_col" in res.output
    assert "Traceback" not in res.output
    if out.exists():  # never marked complete
        import xarray as xr

        assert int(xr.open_dataset(out).attrs["completed"]) == 0


def test_validate_warns_about_the_same_time_step(tmp_path):
    cfg = tmp_path / "bad_dt.yaml"
    cfg.write_text(yaml.safe_dump(tiny_spec_dict(time={"dt": 2.0e-4})))
    res = CliRunner().invoke(app, ["validate", str(cfg)])
    assert res.exit_code == 0
    assert "warning" in res.output and "t_col" in res.output


@pytest.fixture(scope="module")
def packing():
    from liqsim.preparation import load_or_prepare

    spec = build_spec(tiny_spec_dict(fluid={"mode": "dry"}))
    state, _, _ = load_or_prepare(spec)
    return spec, state


@pytest.mark.parametrize("factor", [2.0, 5.0])
def test_unstable_step_detected_within_bounded_steps(packing, factor):
    # a settled packing integrated beyond the Verlet bound sqrt(2) t_col: overlaps grow
    # geometrically and the model stops within a few hundred steps
    spec, prepared = packing
    state = GrainState.from_dict({k: np.copy(v) for k, v in prepared.to_dict().items()})
    m_min = 2640 * math.pi * 0.008**3 / 6
    spec = spec.model_copy(deep=True)
    spec.time.dt = factor * math.sqrt(m_min / spec.contact.kn)
    model = Model(spec, state, mode="dry", water_level=0.0)
    model.set_event(None)
    with pytest.raises(InstabilityError, match="sqrt\\(2\\) t_col"):
        model.advance(1000)
    assert model.steps_done < 1000


def test_stable_step_passes_the_same_check(packing):
    spec, prepared = packing
    state = GrainState.from_dict({k: np.copy(v) for k, v in prepared.to_dict().items()})
    model = Model(spec, state, mode="dry", water_level=0.0)
    model.set_event(None)
    model.advance(1000)
    assert model.steps_done == 1000
    assert np.isfinite(state.x).all()


def _validate_run_allowed(tmp_path, spec: dict) -> tuple:
    """`validate`, `run`, then `run` with `fluid.allow_unstable`: the three CLI results."""
    cfg = tmp_path / "spec.yaml"
    cfg.write_text(yaml.safe_dump(spec))
    checked = CliRunner().invoke(app, ["validate", str(cfg)])
    refused = CliRunner().invoke(app, ["run", str(cfg), "-o", str(tmp_path / "a.nc"), "--quiet"])
    assert not (tmp_path / "a.nc").exists()
    spec = {**spec, "fluid": {**spec["fluid"], "allow_unstable": True}}
    cfg.write_text(yaml.safe_dump(spec))
    allowed = CliRunner().invoke(app, ["run", str(cfg), "-o", str(tmp_path / "b.nc"), "--quiet"])
    return checked, refused, allowed


def test_coupling_interval_beyond_its_bound_is_stopped_with_clear_message(tmp_path):
    # k_n = 1e5, κ0 = 6.1e-11: auto = 5 steps (τ/2); 40 steps ≈ 3.7 τ is past the ~2τ bound
    spec = tiny_spec_dict(
        fluid={"mode": "dpp", "permeability": 6.1e-11, "update_interval": 40},
        shaking=[{"waveform": "one_minus_cos", "amplitude": 4.31e-4, "frequency": 12.0,
                  "duration": 1.0}],
    )  # fmt: skip
    checked, refused, allowed = _validate_run_allowed(tmp_path, spec)
    assert checked.exit_code == 0 and "update_interval" in checked.output  # warned
    assert refused.exit_code != 0  # refused before stepping
    assert "update_interval = 40" in refused.output and "τ" in refused.output
    assert "Traceback" not in refused.output
    # allowed on purpose, the run guard stops it once it diverges
    assert allowed.exit_code != 0
    assert "The coupled run is unstable" in allowed.output
    assert "update_interval = 40" in allowed.output


def test_time_step_near_the_drag_time_is_refused_even_coupled_every_step(tmp_path):
    # k_n = 1e5 × 1e-2: dt = 8.41e-5 s = 0.95 τ (κ0 = 6.1e-11: τ = 8.8e-5 s), so `auto`
    # couples every step and the interval (one step) is below τ; the grains still blow up
    # (measured: stable at 0.91 τ, unstable from 0.93 τ; docs/coupling.md)
    spec = tiny_spec_dict(
        contact={"kn": 1.0e5, "kt": 2.64e5, "restitution": 0.5, "friction": 0.5,
                 "softening": 1.0e-2},
        fluid={"mode": "dpp", "permeability": 6.1e-11},
        shaking=[{"waveform": "one_minus_cos", "amplitude": 4.31e-4, "frequency": 12.0,
                  "duration": 0.5}],
    )  # fmt: skip
    checked, refused, allowed = _validate_run_allowed(tmp_path, spec)
    assert checked.exit_code == 0 and "0.85 τ" in checked.output  # warned
    assert refused.exit_code != 0 and "Traceback" not in refused.output
    assert "time.dt" in refused.output and "contact.softening" in refused.output
    # allowed on purpose, it does go unstable, and the message names dt against τ
    assert allowed.exit_code != 0 and "Traceback" not in allowed.output
    assert "The coupled run is unstable" in allowed.output
    assert "of the drag relaxation time" in allowed.output
