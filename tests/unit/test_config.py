"""Run-spec schema, overrides, derived numbers and the CLI's error messages."""

from __future__ import annotations

import math

import pytest
import yaml
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.config import build_spec, derive
from liqsim.errors import LiqsimError
from liqsim.scales import alpha_from_permeability, permeability_from_alpha

runner = CliRunner()


def write(tmp_path, data, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return p


def test_defaults_are_valid_and_scene_a_like():
    spec = build_spec({})
    assert spec.layer.width == 0.8 and spec.contact.kn == 1e8
    d = derive(spec)
    # docs/physics.md §7: t_col,min ≈ 2.7e-6 s, dt ≈ 2.7e-7 s
    assert d.t_col == pytest.approx(2.66e-6, rel=0.01)
    assert d.dt == pytest.approx(0.1 * d.t_col)
    # ≈ 2,400 grains for scene A
    assert 2000 < d.n_grains < 2800


def test_unknown_key_is_named(tmp_path):
    p = write(tmp_path, {"contact": {"knn": 1e8}})
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code != 0
    assert "contact.knn" in res.output
    assert "kn" in res.output  # what is allowed
    assert "Traceback" not in res.output


@pytest.mark.parametrize(
    ("data", "key"),
    [
        ({"contact": {"kn": -1}}, "contact.kn"),
        ({"contact": {"kn": "stiff"}}, "contact.kn"),
        ({"layer": {"width": 0.005}}, "layer.width"),
        ({"fluid": {"mode": "wet"}}, "fluid.mode"),
        ({"fluid": {"permeability": 1e-11, "alpha": 1e-6}}, "fluid"),
        ({"shaking": []}, "shaking"),
        ({"shaking": [{"waveform": "sine", "amplitude": 1e-3}]}, "shaking.0"),
        ({"grains": {"diameter": {"min": 0.02, "max": 0.01}}}, "grains.diameter"),
        ({"time": {"dt": float("nan")}}, "time.dt"),
        ({"contact": {"damping": 1e5, "restitution": 0.5}}, "contact"),
    ],
)
def test_bad_values_name_the_key(tmp_path, data, key):
    with pytest.raises(LiqsimError) as exc:
        build_spec(data)
    assert key in str(exc.value)
    p = write(tmp_path, data)
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code == 2
    assert key in res.output and "Traceback" not in res.output


def test_set_overrides_by_dotted_path_and_index():
    spec = build_spec(
        {"shaking": [{"waveform": "sine", "amplitude": 1e-3, "frequency": 5.0, "duration": 1}]},
        ["shaking.0.frequency=9.32", "contact.kn=1e6", "fluid.mode=dpp"],
    )
    assert spec.shaking[0].frequency == 9.32
    assert spec.contact.kn == 1e6
    assert spec.fluid.mode == "dpp"
    with pytest.raises(LiqsimError, match="shaking.3"):
        build_spec({}, ["shaking.3.frequency=1"])
    with pytest.raises(LiqsimError, match="key.path=value"):
        build_spec({}, ["contact.kn"])


def test_missing_and_malformed_files(tmp_path):
    res = runner.invoke(app, ["validate", str(tmp_path / "nope.yaml")])
    assert res.exit_code == 2 and "does not exist" in res.output
    p = write(tmp_path, "contact: {kn: [1,\n")
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code == 2 and "not valid YAML" in res.output
    p = write(tmp_path, "- 1\n- 2\n")
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code == 2 and "mapping" in res.output


def test_kappa0_alpha_round_trip():
    r, phi = 0.005, 0.434
    k0 = permeability_from_alpha(1e-6, r, phi)
    assert alpha_from_permeability(k0, r, phi) == pytest.approx(1e-6)
    spec = build_spec({"fluid": {"permeability": 6.1e-11}})
    d = derive(spec)
    assert d.kappa0 == 6.1e-11
    assert permeability_from_alpha(d.alpha, 0.005, d.phi0) == pytest.approx(6.1e-11)
    # u_terminal = κ0/η (1 − φ0)(ρs − ρf) g
    assert d.u_terminal == pytest.approx(6.1e-11 / 1e-3 * (1 - 0.434) * 1640 * 9.81)


def test_deborah_number_definition():
    spec = build_spec({"fluid": {"permeability": 6.1e-11}})
    d = derive(spec)
    h, w = 0.28, 20 * 0.01
    f = spec.shaking[0].frequency
    assert d.deborah == pytest.approx(h * w * 4.5e-10 * 1e-3 * 0.434 * f / 6.1e-11)


def test_restitution_gives_that_restitution():
    spec = build_spec({"contact": {"kn": 1e5, "restitution": 0.6}})
    d = derive(spec)
    assert d.restitution == pytest.approx(0.6, rel=1e-6)
    assert math.isfinite(d.damping) and d.damping > 0


def test_validate_prints_derived_numbers(tmp_path):
    p = write(tmp_path, {"fluid": {"mode": "dpp", "permeability": 6.1e-11}})
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code == 0, res.output
    for label in ("t_col", "dt", "kappa0", "alpha", "Deborah", "u_terminal", "grain-steps",
                  "estimated wall time", "grains (estimate)"):  # fmt: skip
        assert label in res.output


def test_validate_warns_about_large_time_step(tmp_path):
    p = write(tmp_path, {"time": {"dt_factor": 0.5}})
    res = runner.invoke(app, ["validate", str(p)])
    assert res.exit_code == 0
    assert "warning" in res.output and "dt" in res.output


def test_version():
    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0 and "liqsim" in res.output


@pytest.mark.parametrize("softening", [1e-1, 1e-2, 1e-4])
def test_softening_keeps_restitution_and_scales_time_step(softening):
    stiff = derive(build_spec({}))
    soft = derive(build_spec({"contact": {"softening": softening}}))
    assert soft.restitution == pytest.approx(stiff.restitution, rel=1e-9)
    assert soft.dt == pytest.approx(stiff.dt / math.sqrt(softening), rel=1e-9)
    assert soft.contact_duration == pytest.approx(stiff.contact_duration / math.sqrt(softening))
