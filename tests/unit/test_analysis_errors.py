"""User errors of the analysis come out as one-paragraph LiqsimError messages."""

from __future__ import annotations

import pytest

from liqsim.analysis import AnalysisOptions, analyze_dataset, analyze_file
from liqsim.errors import LiqsimError
from tests.synthetic import Scenario, make_dataset, sine_event


@pytest.fixture(scope="module")
def ds():
    return make_dataset(Scenario(schedule=(sine_event(2.0),)))


def _message(excinfo) -> str:
    text = str(excinfo.value)
    assert "\n" not in text  # one paragraph
    return text


def test_missing_variable_is_named(ds):
    with pytest.raises(LiqsimError) as excinfo:
        analyze_dataset(ds.drop_vars(["u_sz", "settlement"]))
    text = _message(excinfo)
    assert "u_sz" in text and "settlement" in text and "contract" in text


def test_single_time_sample(ds):
    with pytest.raises(LiqsimError) as excinfo:
        analyze_dataset(ds.isel(time=[0]))
    assert "1 time sample" in _message(excinfo)


@pytest.mark.parametrize("value", [0.0, -1e-3, "fast", float("nan")])
def test_bad_terminal_velocity(ds, value):
    bad = ds.copy()
    bad.attrs["u_terminal"] = value
    with pytest.raises(LiqsimError) as excinfo:
        analyze_dataset(bad)
    assert "u_terminal" in _message(excinfo)


def test_missing_terminal_velocity(ds):
    bad = ds.copy()
    del bad.attrs["u_terminal"]
    with pytest.raises(LiqsimError, match="u_terminal"):
        analyze_dataset(bad)


def test_wrong_dimensions(ds):
    bad = ds.copy()
    bad["sigma0"] = bad["pressure"]
    with pytest.raises(LiqsimError, match="sigma0"):
        analyze_dataset(bad)


def test_bad_config_yaml(ds):
    bad = ds.copy()
    bad.attrs["config"] = "shaking: [unclosed"
    with pytest.raises(LiqsimError, match="config"):
        analyze_dataset(bad)
    bad.attrs["config"] = "shaking: 3"
    with pytest.raises(LiqsimError, match="shaking"):
        analyze_dataset(bad)


def test_missing_config_uses_defaults(ds):
    bare = ds.copy()
    bare.attrs["config"] = ""
    s = analyze_dataset(bare)
    assert s["events"][0]["measured_from"] == "wall motion"
    assert s["pgv"] == pytest.approx(4.31e-4 * 2 * 3.141592653589793 * 12.04, rel=0.02)


def test_missing_and_foreign_files(tmp_path):
    with pytest.raises(LiqsimError) as excinfo:
        analyze_file(tmp_path / "nope.nc")
    assert "does not exist" in _message(excinfo)
    text_file = tmp_path / "notes.nc"
    text_file.write_text("not a netcdf file\n")
    with pytest.raises(LiqsimError) as excinfo:
        analyze_file(text_file)
    assert "NetCDF" in _message(excinfo)
    with pytest.raises(LiqsimError, match="is not a file"):
        analyze_file(tmp_path)


def test_file_missing_a_variable_is_left_untouched(tmp_path, ds):
    path = tmp_path / "partial.nc"
    ds.drop_vars("porosity").to_netcdf(path)
    before = path.read_bytes()
    with pytest.raises(LiqsimError, match="porosity"):
        analyze_file(path)
    assert path.read_bytes() == before


def test_bad_options(ds):
    with pytest.raises(LiqsimError, match="AnalysisOptions"):
        analyze_dataset(ds, options={"time_window": 0.3})
    with pytest.raises(LiqsimError, match="min_points"):
        AnalysisOptions(min_points=1)
