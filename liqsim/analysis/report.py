"""The few lines `liqsim run` ends with: what the run did, by the analysis summary of its file."""

from __future__ import annotations

import math
import shlex
from pathlib import Path
from typing import Any

from liqsim.analysis.record import open_result
from liqsim.analysis.summary import analyze_dataset


def _number(value: Any) -> float | None:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


def _seconds(value: float | None, decimals: int | None = None) -> str:
    if value is None:
        return "n/a"
    return f"{value:.{decimals}f} s" if decimals is not None else f"{value:.3g} s"


def _pressure_line(summary: dict[str, Any]) -> str:
    ratio = _number(summary.get("max_pressure_ratio"))
    if ratio is not None:
        return f"max P'/σ0 {ratio:#.3g}"
    mode = summary.get("mode")
    loss = _number(summary.get("max_stress_loss"))
    why = f"{mode} mode, no dynamic pore pressure" if mode in ("hpp", "dry") else "not measured"
    if loss is not None:
        return f"max P'/σ0 n/a ({why}); max contact-stress loss {loss:#.3g}"
    return f"max P'/σ0 n/a ({why})"


def _verdict_line(summary: dict[str, Any]) -> str:
    passed = summary.get("indicators_passed")
    available = summary.get("indicators_available")
    counts = ""
    if isinstance(passed, int) and isinstance(available, int):
        counts = f", {passed} of {available} indicators pass"
    answer = "yes" if summary.get("liquefied") else "no"
    return (
        f"liquefied: {answer} (classification `{summary.get('classification')}`{counts}; "
        "rule in docs/analysis.md)"
    )


def run_report(path: str | Path, plots_dir: str = "plots") -> list[str]:
    """Lines that say what a finished run did, read back from its result file.

    The file is analysed in memory with the default options (`analyze_dataset`, the same
    summary `liqsim analyze` prints); it is not modified and no figure is drawn.

    Parameters
    ----------
    path : str or Path
        A result file written by `liqsim run`.
    plots_dir : str
        The figure folder the suggested `liqsim analyze` command names.

    Returns
    -------
    list of str
        Simulated duration and wall time, settlement, max P'/σ0, whether the layer
        liquefied by the analysis rule, and the command that draws the figures.

    Raises
    ------
    LiqsimError
        The file cannot be read or breaks the contract the analysis needs.
    """
    ds = open_result(path)
    summary = analyze_dataset(ds)
    time = ds["time"].values
    duration = float(time[-1] - time[0]) if time.size else None
    wall = _number(ds.attrs.get("wall_seconds"))
    settlement = _number(summary.get("settlement"))
    shown = "n/a" if settlement is None else f"{1e3 * settlement:#.3g} mm"
    figures = shlex.join(["liqsim", "analyze", str(path), "--plots", plots_dir])
    return [
        f"simulated {_seconds(duration, 2)} in {_seconds(wall)} wall time",
        f"settlement {shown}",
        _pressure_line(summary),
        _verdict_line(summary),
        f"figures: {figures}",
    ]
