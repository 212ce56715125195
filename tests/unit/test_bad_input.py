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
