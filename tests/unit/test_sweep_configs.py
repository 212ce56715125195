"""Every file in configs/ passes `liqsim validate`; sweep files case by case."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.config import derive, load_spec
from liqsim.config.schema import ShakeEvent
from liqsim.sweep import load_sweep

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
FILES = sorted(CONFIGS.glob("*.yaml"))
SWEEPS = [p for p in FILES if "base" in (yaml.safe_load(p.read_text()) or {})]
SPECS = [p for p in FILES if p not in SWEEPS]


def _scalar(value) -> str:
    """A value as `--set` text that YAML reads back as the same value."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def _validate(path: Path, sets: list[str] | None = None) -> str:
    args = ["validate", str(path)]
    for item in sets or []:
        args += ["--set", item]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, f"{path.name} {sets}: {res.output}"
    return res.output


def test_the_reference_configs_exist():
    names = {p.name for p in FILES}
    expected = {
        "quickstart.yaml",
        "field_front.yaml",
        "scene_a_hpp_g010.yaml",
        "scene_a_hpp_g025.yaml",
        "scene_a_dpp_g010.yaml",
        "scene_a_dpp_g025.yaml",
        "sweep_scene_a.yaml",
        "scene_b.yaml",
        "sweep_scene_b.yaml",
        "scene_c.yaml",
        "sweep_scene_c.yaml",
    }
    assert expected <= names


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_run_spec_validates(path):
    out = _validate(path)
    assert "ok" in out.splitlines()[0]
    assert "warning" not in out


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_config_starts_with_what_and_cost(path):
    head = []
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break
        head.append(line)
    assert len(head) >= 3, f"{path.name}: no header comment"
    if path.name.startswith(("scene_", "sweep_")):
        text = " ".join(head)
        assert "Cost" in text and "docs/physics.md" in text


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.name)
def test_sweep_cases_validate(path):
    sweep = load_sweep(path)
    assert sweep.cases
    bad = {c.id: c.error for c in sweep.cases if c.error}
    assert not bad
    listing = _validate(path)  # `liqsim validate` reads a sweep case by case
    assert f"{len(sweep.cases)} case(s)" in listing.splitlines()[0]
    assert all(f"  {c.id}: ok" in listing for c in sweep.cases)
    for case in sweep.cases:
        sets = [f"{k}={_scalar(v)}" for k, v in case.overrides.items()]
        _validate(sweep.base, sets)
        again = load_spec(sweep.base, sets)
        assert again.shaking == case.spec.shaking and again.fluid == case.spec.fluid
        derive(case.spec)


def _cases(name):
    return {c.id: c.spec for c in load_sweep(CONFIGS / name).cases}


def test_scene_b_cases_are_the_papers():
    # docs/physics.md §5 B: amplitude (cm), frequency (Hz)
    table = {
        "s1": (0.0431, 5.38), "s2": (0.0431, 7.61), "s3": (0.0431, 9.32),
        "s4": (0.0431, 10.77), "s5": (0.0431, 12.04), "s6": (0.0431, 13.19),
        "s7": (0.431, 2.41), "s8": (0.431, 3.81), "s9": (0.0431, 3.81),
        "s10": (0.0431, 6.59), "s11": (0.0431, 8.51), "s12": (0.0215, 7.61),
        "s13": (0.0215, 10.77), "s14": (0.0215, 13.19), "s15": (0.0862, 6.59),
        "s16": (0.0862, 5.38), "s17": (0.0862, 3.81), "s18": (0.0862, 2.68),
        "s19": (0.0215, 5.38), "s20": (0.0431, 4.49),
    }  # fmt: skip
    specs = _cases("sweep_scene_b.yaml")
    assert sorted(specs) == sorted(table)  # listed cheapest first, not in the paper's order
    for case_id, (amp_cm, freq) in table.items():
        (ev,) = specs[case_id].shaking
        assert ev.waveform == "one_minus_cos"
        assert ev.amplitude == pytest.approx(amp_cm / 100, rel=1e-12)
        assert ev.frequency == freq
        assert specs[case_id].fluid.permeability == 6.6e-11
        assert specs[case_id].fluid.mode == "dpp"


def test_scene_c_pairs_and_schedule():
    levels = {"low": (6.59, 1.39), "mid": (9.32, 3.92), "high": (13.19, 11.1)}
    specs = _cases("sweep_scene_c.yaml")
    assert len(specs) == 9
    for first, (f1, sp1) in levels.items():
        for second, (f2, sp2) in levels.items():
            ev1, rest, ev2 = specs[f"{first}_{second}"].shaking
            assert isinstance(ev1, ShakeEvent) and isinstance(ev2, ShakeEvent)
            assert (ev1.frequency, ev2.frequency) == (f1, f2)
            assert ev1.until.front_height == 0.5 and ev1.duration is not None
            assert rest.rest == 1.0
            for ev, sp in ((ev1, sp1), (ev2, sp2)):
                assert ev.amplitude == 4.31e-4
                pgv = ev.amplitude * 2 * math.pi * ev.frequency
                assert 2640 / 4 * pgv**2 * ev.frequency == pytest.approx(sp, rel=0.01)
    # scene C shakes scene B's layer: same packing
    from liqsim.preparation import packing_key

    b = load_spec(CONFIGS / "scene_b.yaml")
    assert packing_key(specs["low_high"]) == packing_key(b)


@pytest.mark.parametrize("name", ["scene_a_hpp_g010.yaml", "scene_a_hpp_g025.yaml",
                                  "scene_a_dpp_g010.yaml", "scene_a_dpp_g025.yaml"])  # fmt: skip
def test_scene_a_gamma(name):
    spec = load_spec(CONFIGS / name)
    (ev,) = spec.shaking
    gamma = ev.amplitude * (2 * math.pi * ev.frequency) ** 2 / 9.81
    assert gamma == pytest.approx(0.10 if "g010" in name else 0.25, rel=1e-3)
    assert ev.waveform == "sine" and ev.duration == 10.0
    assert spec.fluid.permeability == 6.1e-11
    assert spec.fluid.mode == ("dpp" if "_dpp_" in name else "hpp")


def test_scene_a_sweep_covers_both_amplitudes():
    for case_id, spec in _cases("sweep_scene_a.yaml").items():
        (ev,) = spec.shaking
        gamma = ev.amplitude * (2 * math.pi * ev.frequency) ** 2 / 9.81
        assert gamma == pytest.approx(0.10 if "g010" in case_id else 0.25, rel=1e-3)
        assert ev.amplitude == (4.31e-3 if case_id.endswith("large") else 4.31e-4)
        assert spec.fluid.mode == case_id[:3]
