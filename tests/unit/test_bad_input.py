"""Bad input, property-based: every spec either validates or is refused with a message naming
the key; never a traceback, never a hang.

Run specs are the tiny scene with one leaf (or section) replaced by a hostile value: wrong
types, zero, negative, NaN, ±inf, absurd magnitudes, empty schedules, missing files. They go
through `liqsim validate` (typer's CliRunner, in-process); a few go through `liqsim run` in a
subprocess with a timeout. Sweep specs are checked through `load_sweep` and `liqsim sweep`.
"""

from __future__ import annotations

import copy
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import tiny_spec_dict
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from liqsim.cli import app
from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError

# bounded for CI; raise LIQSIM_HYPOTHESIS_EXAMPLES for a deeper search
SETTINGS = settings(
    max_examples=int(os.environ.get("LIQSIM_HYPOTHESIS_EXAMPLES", "60")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
RUN_TIMEOUT = 120.0
runner = CliRunner()


def _full_tiny() -> dict[str, Any]:
    """The tiny spec with every default written out (so every leaf can be mutated)."""
    base = RunSpec().model_dump(mode="json")
    for key, value in tiny_spec_dict().items():
        if isinstance(value, dict):
            base[key] = {**base[key], **value}
            if key == "contact":
                base[key]["damping"] = None
        else:
            base[key] = value
    return base


FULL = _full_tiny()


def _leaves(node: Any, prefix: tuple = ()) -> list[tuple]:
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in _leaves(v, (*prefix, k))] + (
            [prefix] if prefix else []
        )
    if isinstance(node, list):
        return [p for i, v in enumerate(node) for p in _leaves(v, (*prefix, i))] + [prefix]
    return [prefix]


PATHS = sorted(_leaves(FULL), key=lambda p: tuple(map(str, p)))

hostile_numbers = st.sampled_from(
    [0, 0.0, -1, -1.0e-12, -0.5, math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300,
     2**63, -(2**63), 1e30, 1e-30, 5e-324]
)  # fmt: skip
hostile_values = st.one_of(
    hostile_numbers,
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**20), max_value=10**20),
    st.none(),
    st.booleans(),
    st.text(max_size=6),
    st.lists(st.integers(min_value=-3, max_value=3), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)


def _get(data: Any, path: tuple) -> Any:
    for part in path:
        data = data[part]
    return data


def _set(data: dict, path: tuple, value: Any) -> dict:
    out = copy.deepcopy(data)
    node: Any = out
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return out


def _named(output: str, path: tuple) -> bool:
    """Does the message name the key: its dotted path (section.key at least), or its
    section together with the key's own name (``contact`` ... `damping`)?"""
    parts = [str(p) for p in path]
    dotted = [".".join(parts[:k]) for k in range(len(parts), min(2, len(parts)) - 1, -1)]
    if any(p in output for p in dotted):
        return True
    if len(parts) > 1 and f"`{parts[0]}" in output and parts[-1] in output:
        return True
    # cross-field geometry and schedule checks name the key they compare against
    return any(k in output for k in ("layer.width", "shaking"))


def _validate(tmp_path: Path, data: Any, *extra: str):
    cfg = tmp_path / "spec.yaml"
    cfg.write_text(yaml.safe_dump(data, allow_unicode=True))
    return runner.invoke(app, ["validate", str(cfg), *extra])


def _assert_clean(res, what: str) -> None:
    """Exit 0, or exit 2 with one `error:` paragraph; no traceback either way."""
    assert res.exception is None or isinstance(res.exception, SystemExit), (
        what,
        repr(res.exception),
    )
    assert "Traceback" not in res.output, what
    assert res.exit_code in (0, 2), (what, res.exit_code, res.output)
    if res.exit_code == 2:
        assert res.output.startswith("error: "), (what, res.output)


@SETTINGS
@given(path=st.sampled_from(PATHS), value=hostile_values)
def test_any_hostile_leaf_validates_or_names_the_key(tmp_path, path, value):
    res = _validate(tmp_path, _set(FULL, path, value))
    _assert_clean(res, f"{'.'.join(map(str, path))} = {value!r}")
    if res.exit_code == 2:
        assert _named(res.output, path), (path, value, res.output)


numeric_paths = [p for p in PATHS if isinstance(_get(FULL, p), int | float) and p]


@SETTINGS
@given(
    changes=st.lists(
        st.tuples(st.sampled_from(numeric_paths), st.one_of(hostile_numbers, st.floats())),
        min_size=2,
        max_size=4,
    )
)
def test_several_extreme_numbers_validate_or_name_a_key(tmp_path, changes):
    data = FULL
    for path, value in changes:
        data = _set(data, path, value)
    res = _validate(tmp_path, data)
    _assert_clean(res, repr(changes))
    if res.exit_code == 2:
        assert any(_named(res.output, p) for p, _ in changes), (changes, res.output)


@SETTINGS
@given(
    path=st.sampled_from([p for p in PATHS if p]),
    value=st.one_of(hostile_numbers, st.text(max_size=5), st.just("[1, 2]"), st.just("{a: 1}")),
)
def test_hostile_set_overrides_validate_or_name_the_key(tmp_path, path, value):
    key = ".".join(map(str, path))
    res = _validate(tmp_path, tiny_spec_dict(), "--set", f"{key}={value}")
    _assert_clean(res, f"--set {key}={value!r}")
    if res.exit_code == 2:
        assert _named(res.output, path), (key, value, res.output)


@SETTINGS
@given(
    key=st.text(alphabet="abcz.0123-_ ", min_size=0, max_size=12),
    value=st.text(max_size=6),
)
def test_garbage_override_keys_are_user_errors(tmp_path, key, value):
    res = _validate(tmp_path, tiny_spec_dict(), "--set", f"{key}={value}")
    _assert_clean(res, f"--set {key!r}={value!r}")


@pytest.mark.parametrize(
    "data, key",
    [
        ({**tiny_spec_dict(), "shaking": []}, "shaking"),
        ({**tiny_spec_dict(), "shaking": {"rest": 1}}, "shaking"),
        ({**tiny_spec_dict(), "shaking": [{"rest": 0}]}, "shaking.0.rest"),
        ({**tiny_spec_dict(), "shaking": [{"waveform": "sine", "amplitude": 1e-3}]}, "shaking.0"),
        ({**tiny_spec_dict(), "layer": {"width": 0.005, "height": 0.06}}, "layer.width"),
        ({**tiny_spec_dict(), "layer": {"width": math.nan, "height": 0.06}}, "layer.width"),
        ({**tiny_spec_dict(), "grains": {"diameter": {"mean": 0.0}}}, "grains.diameter.mean"),
        ({**tiny_spec_dict(), "contact": {"knn": 1e5}}, "contact.knn"),
        ({**tiny_spec_dict(), "output": {"interval": -0.01}}, "output.interval"),
        ({**tiny_spec_dict(), "output": {"checkpoint_interval": 0}}, "output.checkpoint_interval"),
        ({**tiny_spec_dict(), "fluid": {"mode": "wet"}}, "fluid.mode"),
        ({**tiny_spec_dict(), "time": {"dt": math.inf}}, "time.dt"),
        ([1, 2, 3], "mapping"),
        ("just text", "mapping"),
    ],
)
def test_known_bad_specs_name_the_key(tmp_path, data, key):
    res = _validate(tmp_path, data)
    _assert_clean(res, key)
    assert res.exit_code == 2 and key in res.output, res.output


def test_missing_spec_file_is_a_user_error(tmp_path):
    res = runner.invoke(app, ["validate", str(tmp_path / "nope.yaml")])
    _assert_clean(res, "missing file")
    assert res.exit_code == 2 and "nope.yaml" in res.output


# --- `liqsim run` in a subprocess: refused early, with a message, within a timeout ------
def _run_cli(tmp_path: Path, data: dict, *extra: str) -> subprocess.CompletedProcess:
    cfg = tmp_path / "spec.yaml"
    cfg.write_text(yaml.safe_dump(data))
    cmd = [sys.executable, "-m", "liqsim", "run", str(cfg), "-o", str(tmp_path / "o.nc"), *extra]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT)


@pytest.mark.parametrize(
    "data, needle",
    [
        (tiny_spec_dict(layer={"width": 0.1, "height": 0.06, "packing": "missing.h5"}),
         "layer.packing"),
        (tiny_spec_dict(shaking=[{"waveform": "record", "file": "missing.csv"}]),
         "shaking.0.file"),
        # absurd size: about 1e11 grains; refused with the estimate instead of allocating
        (tiny_spec_dict(layer={"width": 1.0e4, "height": 1.0e3}), "grains x"),
        (tiny_spec_dict(shaking=[{"rest": 1.0e9}]), "grain-steps"),
    ],
)  # fmt: skip
def test_run_refuses_bad_input_without_traceback(tmp_path, data, needle):
    proc = _run_cli(tmp_path, data)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.startswith("error: ")
    assert needle in proc.stderr, proc.stderr
    assert not (tmp_path / "o.nc").exists()


def test_cost_refusal_names_force(tmp_path):
    res = _validate(tmp_path, tiny_spec_dict(shaking=[{"rest": 1.0e9}]))
    assert res.exit_code == 0  # a valid spec; only `run` judges the machine
    cfg = tmp_path / "spec.yaml"
    res = runner.invoke(app, ["run", str(cfg), "-o", str(tmp_path / "o.nc"), "--quiet"])
    assert res.exit_code == 2 and "--force" in res.output and "days" in res.output


# --- sweep specs ------------------------------------------------------------------------
def _sweep_files(tmp_path: Path, sweep: Any, base: Any = None) -> Path:
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(tiny_spec_dict() if base is None else base))
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(sweep, allow_unicode=True))
    return path


override_keys = st.one_of(
    st.sampled_from(["shaking.0.frequency", "fluid.permeability", "layer.width", "contact.kn",
                     "shaking.5.amplitude", "contact.knn", "nosuch", "shaking.x", "", "a..b"]),
    st.text(alphabet="abc.0_", max_size=8),
)  # fmt: skip
sweep_structures = st.fixed_dictionaries(
    {},
    optional={
        "base": st.one_of(st.just("base.yaml"), st.just("missing.yaml"), hostile_values),
        "cases": st.one_of(
            hostile_values,
            st.dictionaries(
                st.one_of(st.text(max_size=6), st.integers(-2, 2)),
                st.one_of(st.none(), st.dictionaries(override_keys, hostile_values, max_size=2)),
                max_size=3,
            ),
        ),
        "grid": st.one_of(
            hostile_values,
            st.dictionaries(override_keys, st.lists(hostile_values, max_size=2), max_size=2),
        ),
        "out_dir": st.one_of(st.just("runs"), hostile_values),
        "extra": st.integers(),
    },
)


@SETTINGS
@given(sweep=sweep_structures)
def test_sweep_specs_load_or_name_the_problem(tmp_path, sweep):
    pytest.importorskip("liqsim.sweep")
    from liqsim.sweep import load_sweep

    path = _sweep_files(tmp_path, sweep)
    try:
        loaded = load_sweep(path)
    except LiqsimError as exc:
        msg = str(exc)
        assert "`" in msg and len(msg) < 4000, msg  # names a key or file, one paragraph
        # the CLI says the same, exit 2, without running anything
        res = runner.invoke(app, ["sweep", str(path)])
        _assert_clean(res, repr(sweep))
        assert res.exit_code == 2
        return
    for case in loaded.cases:
        assert (case.spec is None) != (case.error is None)
        if case.error is not None:
            assert "`" in case.error, case.error


@pytest.mark.parametrize(
    "sweep, needle",
    [
        ({"cases": {"a": {}}}, "base"),
        ({"base": "missing.yaml", "cases": {"a": {}}}, "base"),
        ({"base": "base.yaml"}, "cases"),
        ({"base": "base.yaml", "cases": {}, "grid": {}}, "cases"),
        ({"base": "base.yaml", "grid": {"fluid.permeability": []}}, "grid.fluid.permeability"),
        ({"base": "base.yaml", "cases": {"a": {}}, "typo": 1}, "typo"),
        ({"base": "base.yaml", "cases": {"../x": {}}}, "../x"),
    ],
)
def test_bad_sweep_specs_exit_2_naming_the_key(tmp_path, sweep, needle):
    pytest.importorskip("liqsim.sweep")
    res = runner.invoke(app, ["sweep", str(_sweep_files(tmp_path, sweep))])
    _assert_clean(res, repr(sweep))
    assert res.exit_code == 2 and needle in res.output, res.output


@pytest.mark.parametrize(
    "sweep, needle",
    [
        ({"cases": {"a": {}}}, "base"),
        ({"base": "missing.yaml", "cases": {"a": {}}}, "base"),
        ({"base": "base.yaml"}, "cases"),
        ({"base": "base.yaml", "case": {"a": {}}}, "case"),
        ({"base": "base.yaml", "cases": {"a": {"contact.frictionn": 0.3}}}, "contact.frictionn"),
        ({"base": "base.yaml", "cases": {"a": {}, "b": {"fluid.mode": "wet"}}}, "'wet'"),
        ({"base": "base.yaml", "cases": {"a": {"fluid.linear_solver": "nosuch"}}}, "nosuch"),
        ({"base": "base.yaml", "grid": {"fluid.mode": ["hpp", "wet"]}}, "'wet'"),
    ],
)
def test_validate_checks_a_sweep_case_by_case(tmp_path, sweep, needle):
    # `liqsim validate` on a sweep file checks its cases, instead of refusing the sweep keys
    res = runner.invoke(app, ["validate", str(_sweep_files(tmp_path, sweep))])
    _assert_clean(res, repr(sweep))
    assert res.exit_code == 2 and needle in res.output, res.output
    assert "Unknown key `cases`" not in res.output


def test_validate_names_every_invalid_sweep_case(tmp_path):
    sweep = {
        "base": "base.yaml",
        "cases": {"a": {"seed": 2}, "b": {"contact.knn": 1.0}, "c": {"fluid.mode": "wet"}},
    }
    res = runner.invoke(app, ["validate", str(_sweep_files(tmp_path, sweep))])
    _assert_clean(res, repr(sweep))
    assert res.exit_code == 2, res.output
    assert "2 of 3 case(s) invalid" in res.output
    assert "case `b`" in res.output and "contact.knn" in res.output
    assert "case `c`" in res.output and "'wet'" in res.output


def test_validate_a_run_spec_with_a_stray_grid_key_stays_a_run_spec(tmp_path):
    cfg = tmp_path / "spec.yaml"
    cfg.write_text(yaml.safe_dump({**tiny_spec_dict(), "grid": {"seed": [1, 2]}}))
    res = runner.invoke(app, ["validate", str(cfg)])
    _assert_clean(res, "stray grid")
    assert res.exit_code == 2 and "Unknown key `grid`" in res.output, res.output
    assert "in sweep" not in res.output


def test_validate_warns_per_sweep_case(tmp_path):
    sweep = {"base": "base.yaml", "cases": {"a": {}, "b": {"time.dt_factor": 0.3}}}
    res = runner.invoke(app, ["validate", str(_sweep_files(tmp_path, sweep))])
    assert res.exit_code == 0, res.output
    warnings = [line for line in res.output.splitlines() if line.startswith("warning:")]
    assert warnings and all("case `b`" in w for w in warnings), res.output


def test_validate_lists_every_valid_sweep_case(tmp_path):
    sweep = {"base": "base.yaml", "cases": {"a": {"seed": 2}, "b": {"fluid.mode": "hpp"}}}
    path = _sweep_files(tmp_path, sweep)
    res = runner.invoke(app, ["validate", str(path)])
    assert res.exit_code == 0, res.output
    assert "2 case(s)" in res.output
    assert "  a: ok" in res.output and "  b: ok (model dem, mode hpp" in res.output
    grid = _sweep_files(tmp_path, {"base": "base.yaml", "grid": {"seed": [1, 2, 3]}})
    res = runner.invoke(app, ["validate", str(grid)])
    assert res.exit_code == 0 and "3 case(s)" in res.output, res.output
    # --set belongs to run specs: refused with the reason, not applied to some case
    res = runner.invoke(app, ["validate", str(path), "--set", "seed=3"])
    assert res.exit_code == 2 and "sweep spec" in res.output, res.output


# --- input that used to pass `validate` (issue 14): the rule in docs/spec.md "Values" ------
def _assert_refused(res, *needles: str) -> None:
    """Exit 2, one `error:` paragraph naming each needle (key, value), no traceback."""
    _assert_clean(res, repr(needles))
    assert res.exit_code == 2, res.output
    for needle in needles:
        assert needle in res.output, (needle, res.output)


@pytest.mark.parametrize(
    "section, key, value, needles",
    [
        # a YAML boolean is not a number (`true`, `yes`, `on` read as booleans)
        ("layer", "width", True, ["`layer.width`", "True", "not the boolean true"]),
        ("contact", "kn", False, ["`contact.kn`", "False", "boolean false"]),
        ("fluid", "water_level", True, ["`fluid.water_level`", "True", "'top'", "boolean"]),
        ("fluid", "update_interval", True, ["`fluid.update_interval`", "True", "'auto'"]),
        ("front", "grid_points", True, ["`front.grid_points`", "True", "boolean"]),
        # a float or a word where a count belongs
        ("front", "grid_points", 2.5, ["`front.grid_points`", "2.5", "fractional part"]),
        ("fluid", "update_interval", 2.5, ["`fluid.update_interval`", "2.5", "integer"]),
        ("front", "grid_points", "many", ["`front.grid_points`", "'many'", "whole number"]),
        # a quoted word, null, NaN or infinity where a number belongs
        ("layer", "width", "wide", ["`layer.width`", "'wide'", "valid number"]),
        ("contact", "kn", "1e8x", ["`contact.kn`", "'1e8x'", "without a unit"]),
        ("layer", "width", "10 cm", ["`layer.width`", "'10 cm'", "SI units", "0.1 for 10 cm"]),
        ("layer", "height", None, ["`layer.height`", "None", "valid number"]),
        ("contact", "kn", "nan", ["`contact.kn`", "'nan'", "finite number"]),
        ("contact", "restitution", "inf", ["`contact.restitution`", "'inf'", "finite number"]),
        ("contact", "softening", "-Infinity", ["`contact.softening`", "'-Infinity'", "finite"]),
        ("grains", "density", math.inf, ["`grains.density`", "inf", "finite number"]),
        # negative or zero physical quantities
        ("layer", "width", -0.1, ["`layer.width`", "-0.1", "greater than 0"]),
        ("grains", "density", 0, ["`grains.density`", "0", "greater than 0"]),
        ("fluid", "viscosity", -1e-3, ["`fluid.viscosity`", "-0.001", "greater than 0"]),
        ("contact", "friction", -0.5, ["`contact.friction`", "-0.5", "greater than or equal"]),
        # a list or a number where a section (mapping) belongs
        ("layer", "preparation", [1, 2], ["`layer.preparation`", "[1, 2]", "a section",
                                          "shake_time"]),
        ("grains", "diameter", 0.01, ["`grains.diameter`", "0.01", "mapping", "mean"]),
    ],
)  # fmt: skip
def test_wrong_kinds_of_values_are_refused(tmp_path, section, key, value, needles):
    data = tiny_spec_dict()
    data[section] = {**data.get(section, {}), key: value}
    _assert_refused(_validate(tmp_path, data), *needles)
    # the same value through `--set` (parsed as YAML) gets the same answer
    if not isinstance(value, list):
        raw = yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()
        res = _validate(tmp_path, tiny_spec_dict(), "--set", f"{section}.{key}={raw}")
        _assert_refused(res, needles[0])


@pytest.mark.parametrize(
    "top, needles",
    [
        ({"seed": 1.5}, ["`seed`", "1.5", "fractional part"]),
        ({"seed": True}, ["`seed`", "True", "boolean"]),
        ({"seed": -1}, ["`seed`", "-1", "greater than or equal to 0"]),
        ({"layer": [0.1, 0.06]}, ["`layer`", "[0.1, 0.06]", "a section", "width, height"]),
        ({"shaking": [[1, 2]]}, ["`shaking.0`", "[1, 2]", "{rest: seconds}"]),
        ({"shaking": [{"rest": True}]}, ["`shaking.0.rest`", "True", "boolean"]),
        ({"shaking": [{"rest": None}]}, ["`shaking.0.rest`", "None"]),
        ({"shaking": [{"waveform": "sine", "amplitude": 1e-3, "frequency": 5,
                       "duration": "yes"}]}, ["`shaking.0.duration`", "'yes'"]),
        ({"shaking": [{"waveform": "sine", "amplitude": 1e-3, "frequency": 5,
                       "duration": True}]}, ["`shaking.0.duration`", "True", "boolean"]),
        ({"grains": None}, ["`grains`", "None", "a section"]),
        ({"name": 7}, ["`name`", "7", "valid string"]),
        ({"output": {"path": ""}}, ["`output.path`", "''", "at least 1 character"]),
        ({"fluid": {"linear_solver": "lu"}}, ["`fluid.linear_solver`", "'lu'", "cholesky_banded"]),
    ],
)  # fmt: skip
def test_wrong_kinds_at_the_top_and_in_the_schedule(tmp_path, top, needles):
    _assert_refused(_validate(tmp_path, {**tiny_spec_dict(), **top}), *needles)


@pytest.mark.parametrize("text", ["", "\n\n", "# just a comment\n# and another\n", "---\n"])
def test_an_empty_spec_file_is_refused(tmp_path, text):
    cfg = tmp_path / "empty.yaml"
    cfg.write_text(text)
    res = runner.invoke(app, ["validate", str(cfg)])
    _assert_refused(res, "empty.yaml", "is empty (or holds only comments)")
    # an explicit empty mapping is a choice: the default scene
    cfg.write_text("{}\n")
    assert runner.invoke(app, ["validate", str(cfg)]).exit_code == 0


@pytest.mark.parametrize(
    "text, needles",
    [
        ("layer: {width: 0.1, width: 0.2}\n", ["`width` is given twice", "(line 1)"]),
        ("name: a\nseed: 2\nname: b\n", ["`name` is given twice", "(lines 1 and 3)"]),
        ("shaking:\n  - {rest: 1, rest: 2}\n", ["`rest` is given twice"]),
    ],
)
def test_a_key_given_twice_is_refused(tmp_path, text, needles):
    """PyYAML keeps the last of two equal keys silently; a spec must say a value once."""
    cfg = tmp_path / "twice.yaml"
    cfg.write_text(text)
    _assert_refused(runner.invoke(app, ["validate", str(cfg)]), "twice.yaml", *needles)


def test_yaml_1_1_exponents_without_a_dot_stay_numbers(tmp_path):
    """PyYAML reads `1e8` (no dot) as the string '1e8'; it must keep meaning 10^8."""
    from liqsim.config import load_spec

    assert yaml.safe_load("kn: 1e8")["kn"] == "1e8"  # the quirk itself
    cfg = tmp_path / "spec.yaml"
    cfg.write_text(
        "layer: {width: 0.1, height: 0.06}\n"
        "contact: {kn: 1e5, kt: 2.64e5, restitution: 0.5}\n"
        "fluid: {permeability: 6.1e-11, compressibility: 4.5E-10}\n"
        "front: {grid_points: 1e3}\n"
        "seed: '7'\n"
        "shaking: [{waveform: sine, amplitude: 4.31e-3, frequency: 3.8, duration: 5e-1}]\n"
    )
    spec = load_spec(cfg)
    assert spec.contact.kn == 1e5 and isinstance(spec.contact.kn, float)
    assert spec.contact.kt == 2.64e5 and spec.fluid.permeability == 6.1e-11
    assert spec.fluid.compressibility == 4.5e-10 and spec.shaking[0].duration == 0.5
    assert spec.front.grid_points == 1000 and isinstance(spec.front.grid_points, int)
    assert spec.seed == 7
    over = load_spec(cfg, ["contact.kn=2e5", "time.dt=1e-6"])
    assert over.contact.kn == 2e5 and over.time.dt == 1e-6
    res = runner.invoke(app, ["validate", str(cfg), "--set", "contact.kn=1e8"])
    ref = runner.invoke(app, ["validate", str(cfg), "--set", "contact.kn=100000000.0"])
    assert res.exit_code == 0 and res.output == ref.output


def test_missing_or_unreadable_packing_is_refused_by_validate(tmp_path):
    data = tiny_spec_dict(layer={"width": 0.1, "height": 0.06, "packing": "missing.h5"})
    _assert_refused(_validate(tmp_path, data), "`layer.packing`", "missing.h5", "does not exist")
    (tmp_path / "junk.h5").write_text("not HDF5")
    data["layer"]["packing"] = "junk.h5"
    _assert_refused(_validate(tmp_path, data), "`layer.packing`", "junk.h5", "not an HDF5 file")
    import h5py

    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = [1.0]
    data["layer"]["packing"] = "other.h5"
    _assert_refused(
        _validate(tmp_path, data), "`layer.packing`", "other.h5", "not a liqsim packing"
    )
    (tmp_path / "folder.h5").mkdir()
    data["layer"]["packing"] = "folder.h5"
    _assert_refused(_validate(tmp_path, data), "`layer.packing`", "folder.h5", "not a file")


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files whatever their mode")
def test_unreadable_record_is_refused_by_validate(tmp_path):
    rec = tmp_path / "locked.csv"
    rec.write_text("time_s,acc_g\n0,0\n1,0.1\n")
    rec.chmod(0)
    data = tiny_spec_dict(shaking=[{"waveform": "record", "file": "locked.csv"}])
    _assert_refused(_validate(tmp_path, data), "`shaking.0.file`", "locked.csv", "cannot be read")


def test_read_errors_are_refused_with_the_reason(tmp_path, monkeypatch):
    """An I/O error on reading (as for a file without read permission) names key and file."""
    rec = tmp_path / "quake.csv"
    rec.write_text("time_s,acc_g\n0,0\n1,0.1\n")
    (tmp_path / "pack.h5").write_bytes(b"\x89HDF\r\n\x1a\n")
    real_read, real_open = Path.read_text, Path.open

    def read_text(self, *args, **kwargs):
        if self.name == "quake.csv":
            raise PermissionError(13, "Permission denied")
        return real_read(self, *args, **kwargs)

    def open_(self, *args, **kwargs):
        if self.name == "pack.h5":
            raise PermissionError(13, "Permission denied")
        return real_open(self, *args, **kwargs)

    monkeypatch.setattr(Path, "read_text", read_text)
    monkeypatch.setattr(Path, "open", open_)
    data = tiny_spec_dict(shaking=[{"waveform": "record", "file": "quake.csv"}])
    _assert_refused(_validate(tmp_path, data), "`shaking.0.file`", "quake.csv",
                    "cannot be read (Permission denied)")  # fmt: skip
    data = tiny_spec_dict(layer={"width": 0.1, "height": 0.06, "packing": "pack.h5"})
    _assert_refused(_validate(tmp_path, data), "`layer.packing`", "pack.h5",
                    "cannot be read (Permission denied)")  # fmt: skip


def test_missing_record_is_refused_by_validate(tmp_path):
    data = tiny_spec_dict(shaking=[{"rest": 0.1}, {"waveform": "record", "file": "gone.AT2"}])
    _assert_refused(_validate(tmp_path, data), "`shaking.1.file`", "gone.AT2", "does not exist")
    (tmp_path / "folder.AT2").mkdir()
    data["shaking"][1]["file"] = "folder.AT2"
    _assert_refused(_validate(tmp_path, data), "`shaking.1.file`", "folder.AT2", "not a file")
    # and through `--set` on a spec that had none
    res = _validate(
        tmp_path, tiny_spec_dict(), "--set", "shaking.0={waveform: record, file: gone.csv}"
    )
    _assert_refused(res, "`shaking.0.file`", "gone.csv")


def test_sweep_cases_go_through_the_same_rules(tmp_path):
    from liqsim.sweep import load_sweep

    sweep = {
        "base": "base.yaml",
        "cases": {
            "flag": {"layer.width": True},
            "count": {"seed": 2.5},
            "word": {"contact.kn": "stiff"},
            "exp": {"contact.kn": "2e5"},  # YAML 1.1: a string, still a number
            "rec": {"shaking.0": {"waveform": "record", "file": "gone.csv"}},
        },
    }
    cases = {c.id: c for c in load_sweep(_sweep_files(tmp_path, sweep)).cases}
    assert "`layer.width`" in cases["flag"].error and "True" in cases["flag"].error
    assert "`seed`" in cases["count"].error and "2.5" in cases["count"].error
    assert "`contact.kn`" in cases["word"].error and "'stiff'" in cases["word"].error
    assert cases["exp"].error is None and cases["exp"].spec.contact.kn == 2e5
    assert "`shaking.0.file`" in cases["rec"].error and "gone.csv" in cases["rec"].error
    # an empty base spec stops the sweep
    (tmp_path / "base.yaml").write_text("# nothing yet\n")
    res = runner.invoke(app, ["sweep", str(tmp_path / "sweep.yaml")])
    _assert_refused(res, "base.yaml", "is empty")
