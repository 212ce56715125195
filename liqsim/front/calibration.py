"""Δφ(seismic power) from a DEM sweep's summary.csv: a power law fitted in log-log space."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from liqsim.errors import LiqsimError

SP_COLUMN = "seismic_power"
DPHI_COLUMN = "delta_phi"
STATUS_COLUMN = "delta_phi_status"
# a two-parameter fit needs a third point before its R² says anything
MIN_ROWS = 3
LAW = "delta_phi = prefactor * seismic_power**exponent (least squares on log delta_phi)"


@dataclass(frozen=True)
class DeltaPhiFit:
    """Δφ = c · Sp^n, fitted to (Sp, Δφ) pairs by least squares on ln Δφ = ln c + n ln Sp.

    Why a power law: Δφ must stay positive for every seismic power, DEM sweeps span Sp over a
    decade or more (scene C: 1.39-11.1 J m⁻³ s⁻¹), and the scatter of Δφ between runs is
    closer to multiplicative than additive. A straight line in ln Sp would go negative below
    the sweep and has no such scale freedom.

    Attributes
    ----------
    prefactor, exponent : float
        c (Δφ at Sp = 1 J m⁻³ s⁻¹) and n.
    r2 : float
        Coefficient of determination of the log-log fit.
    r2_linear : float
        R² of the fitted law against Δφ itself (not logs), for reference.
    n_rows : int
        Rows used; `n_skipped` rows lacked a positive finite Sp or Δφ.
    sp_min, sp_max : float
        Range of Sp in the data (outside it the law is extrapolated).
    source : str
        The file the data came from (empty for arrays).
    """

    prefactor: float
    exponent: float
    r2: float
    r2_linear: float
    n_rows: int
    n_skipped: int
    sp_min: float
    sp_max: float
    source: str = ""

    def __call__(self, seismic_power: float) -> float:
        """Δφ at a seismic power (0 for Sp <= 0: no shaking, no compaction)."""
        if not seismic_power > 0:
            return 0.0
        return float(self.prefactor * seismic_power**self.exponent)

    def extrapolated(self, seismic_power: float) -> bool:
        """True when `seismic_power` lies outside the fitted range."""
        return not (self.sp_min <= seismic_power <= self.sp_max)

    def attrs(self) -> dict[str, float | int | str]:
        """Result-file attributes describing the fit."""
        return {
            "calibration_file": self.source,
            "calibration_law": LAW,
            "calibration_prefactor": self.prefactor,
            "calibration_exponent": self.exponent,
            "calibration_r2": self.r2,
            "calibration_r2_linear": self.r2_linear,
            "calibration_rows": self.n_rows,
            "calibration_rows_skipped": self.n_skipped,
            "calibration_sp_min": self.sp_min,
            "calibration_sp_max": self.sp_max,
        }


def fit_delta_phi(
    seismic_power: np.ndarray, delta_phi: np.ndarray, source: str = "", n_skipped: int = 0
) -> DeltaPhiFit:
    """Fit Δφ = c Sp^n to positive (Sp, Δφ) pairs.

    Parameters
    ----------
    seismic_power, delta_phi : array_like
        Positive, finite values of equal length (at least 3, with two distinct Sp).
    source : str
        Where the data came from (for messages and attributes).
    n_skipped : int
        Rows dropped before the fit (reported only).

    Returns
    -------
    DeltaPhiFit

    Raises
    ------
    LiqsimError
        Too few usable rows, or a single seismic power.
    """
    sp = np.asarray(seismic_power, dtype=float)
    dphi = np.asarray(delta_phi, dtype=float)
    where = f" in `{source}`" if source else ""
    if sp.size < MIN_ROWS:
        raise LiqsimError(
            f"`front.calibration`: only {sp.size} usable row(s){where} with positive, finite "
            f"`{SP_COLUMN}` and `{DPHI_COLUMN}`; the Δφ(Sp) fit needs at least {MIN_ROWS} "
            f"(skipped {n_skipped} row(s) without both values)."
        )
    x, y = np.log(sp), np.log(dphi)
    if np.ptp(x) <= 0:
        raise LiqsimError(
            f"`front.calibration`: every usable row{where} has the same seismic power "
            f"({sp[0]:.4g}); the Δφ(Sp) fit needs at least two different powers."
        )
    exponent, intercept = np.polyfit(x, y, 1)
    pred = intercept + exponent * x
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - pred) ** 2)) / ss_tot if ss_tot > 0 else 1.0
    lin = np.exp(pred)
    ss_lin = float(np.sum((dphi - dphi.mean()) ** 2))
    r2_lin = 1.0 - float(np.sum((dphi - lin) ** 2)) / ss_lin if ss_lin > 0 else 1.0
    return DeltaPhiFit(
        prefactor=float(math.exp(intercept)),
        exponent=float(exponent),
        r2=r2,
        r2_linear=r2_lin,
        n_rows=int(sp.size),
        n_skipped=int(n_skipped),
        sp_min=float(sp.min()),
        sp_max=float(sp.max()),
        source=source,
    )


def _number(text: str | None) -> float:
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


def load_calibration(path: str | Path) -> DeltaPhiFit:
    """Read a sweep summary.csv and fit Δφ(Sp) (see `DeltaPhiFit`).

    Rows whose `seismic_power` or `delta_phi` is empty, not a number, not finite or not
    positive (runs without a front), and rows whose `delta_phi_status` (where the file has
    that column) is not ``ok``, are skipped and counted.

    Parameters
    ----------
    path : str or Path
        The CSV file; it needs a header with `seismic_power` and `delta_phi` columns.

    Returns
    -------
    DeltaPhiFit

    Raises
    ------
    LiqsimError
        Missing or unreadable file, missing columns, too few usable rows (naming
        `front.calibration`).
    """
    p = Path(path)
    if not p.is_file():
        raise LiqsimError(
            f"`front.calibration`: `{path}` does not exist or is not a file; give the "
            "summary.csv of a DEM sweep (columns `seismic_power` and `delta_phi`)."
        )
    try:
        with p.open(newline="") as fh:
            reader = csv.DictReader(fh)
            header = reader.fieldnames or []
            missing = [c for c in (SP_COLUMN, DPHI_COLUMN) if c not in header]
            if missing:
                raise LiqsimError(
                    f"`front.calibration`: `{path}` has no column(s) {', '.join(missing)}; "
                    f"found {', '.join(header) if header else 'no header'}. The file must be "
                    "a sweep summary.csv with `seismic_power` and `delta_phi` columns."
                )
            # a row whose Δφ the analysis called unmeasurable (or found no front for) is
            # not a measurement, whatever number its delta_phi cell holds
            rows = [
                (_number(r.get(SP_COLUMN)), _number(r.get(DPHI_COLUMN)))
                if r.get(STATUS_COLUMN) in (None, "", "ok")
                else (math.nan, math.nan)
                for r in reader
            ]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise LiqsimError(f"`front.calibration`: could not read `{path}`: {exc}.") from None
    data = np.array(rows, dtype=float).reshape(-1, 2)
    good = np.isfinite(data).all(axis=1) & (data > 0).all(axis=1)
    return fit_delta_phi(
        data[good, 0], data[good, 1], source=str(path), n_skipped=int((~good).sum())
    )
