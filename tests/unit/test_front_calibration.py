"""Δφ(Sp) calibration from a sweep summary.csv: recovery of a known law and bad input."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from liqsim.errors import LiqsimError
from liqsim.front.calibration import fit_delta_phi, load_calibration


def write_summary(path, rows, header=("case", "seismic_power", "delta_phi", "front_velocity")):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def test_recovers_generating_power_law(tmp_path):
    """Δφ = 0.0025 Sp^0.35 with 3 % multiplicative noise over Sp = 0.5..30 (12 cases).

    Tolerances: prefactor within 5 %, exponent within 0.03 (a few standard errors at this
    noise), R² > 0.95. Rows without a front (empty or non-positive Δφ) are skipped, counted.
    """
    rng = np.random.default_rng(7)
    sp = np.geomspace(0.5, 30.0, 12)
    dphi = 0.0025 * sp**0.35 * np.exp(rng.normal(0.0, 0.03, sp.size))
    rows = [[f"s{i}", a, b, 0.01] for i, (a, b) in enumerate(zip(sp, dphi, strict=True))]
    rows += [["nofront", 0.2, "", ""], ["neg", 1.0, -0.001, ""], ["nan", "nan", 0.003, ""]]
    fit = load_calibration(write_summary(tmp_path / "summary.csv", rows))
    assert fit.prefactor == pytest.approx(0.0025, rel=0.05)
    assert fit.exponent == pytest.approx(0.35, abs=0.03)
    assert fit.r2 > 0.95
    assert fit.n_rows == 12 and fit.n_skipped == 3
    assert (fit.sp_min, fit.sp_max) == pytest.approx((0.5, 30.0))
    assert fit(4.0) == pytest.approx(fit.prefactor * 4.0**fit.exponent)
    assert fit(0.0) == 0.0
    assert fit.extrapolated(100.0) and not fit.extrapolated(3.0)
    attrs = fit.attrs()
    assert attrs["calibration_r2"] == fit.r2 and "calibration_law" in attrs


def test_rows_the_analysis_called_unmeasurable_are_skipped(tmp_path):
    """A Δφ cell with a non-ok `delta_phi_status` is not a measurement: the fit ignores it.

    The unmeasurable rows carry wild values (10x the law); were they fitted, the prefactor
    would move far outside 1e-9 of the exact law's.
    """
    sp = np.array([1.0, 2.0, 4.0, 8.0])
    rows = [[f"s{i}", a, 0.002 * a**0.4, "ok"] for i, a in enumerate(sp)]
    rows += [["u1", 3.0, 0.02 * 3.0**0.4, "unmeasurable"], ["u2", 6.0, 0.05, "no_front"]]
    header = ("case", "seismic_power", "delta_phi", "delta_phi_status")
    fit = load_calibration(write_summary(tmp_path / "summary.csv", rows, header))
    assert fit.n_rows == 4 and fit.n_skipped == 2
    assert fit.prefactor == pytest.approx(0.002, rel=1e-9)
    assert fit.exponent == pytest.approx(0.4, rel=1e-9)


def test_exact_law_is_exact():
    sp = np.array([1.39, 3.92, 11.1])
    fit = fit_delta_phi(sp, 0.003 * sp**0.5)
    assert fit.prefactor == pytest.approx(0.003, rel=1e-12)
    assert fit.exponent == pytest.approx(0.5, rel=1e-12)
    assert fit.r2 == pytest.approx(1.0)


@pytest.mark.parametrize(
    "rows, header, message",
    [
        ([["a", 1.0, 0.003], ["b", 2.0, 0.004]], None, "at least 3"),
        ([["a", 1.0, 0.003], ["b", 1.0, 0.004], ["c", 1.0, 0.005]], None, "two different"),
        ([["a", 1.0], ["b", 2.0], ["c", 3.0]], ("case", "seismic_power"), "delta_phi"),
    ],
)
def test_bad_summaries_name_the_key(tmp_path, rows, header, message):
    kwargs = {} if header is None else {"header": header}
    path = write_summary(tmp_path / "summary.csv", rows, **kwargs)
    with pytest.raises(LiqsimError, match="front.calibration") as err:
        load_calibration(path)
    assert message in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(LiqsimError, match="front.calibration.*does not exist"):
        load_calibration(tmp_path / "nope.csv")
