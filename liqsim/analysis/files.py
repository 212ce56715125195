"""Analyse one result file: compute the summary, store it in the file, draw figures, write JSON."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import open_result
from liqsim.analysis.store import write_analysis
from liqsim.analysis.summary import analyze
from liqsim.errors import LiqsimError


def analyze_file(
    path: str | Path,
    json_path: str | Path | None = None,
    plots_dir: str | Path | None = None,
    options: AnalysisOptions | None = None,
) -> dict[str, Any]:
    """Analyse a result file, store the front trajectory and summary in it, and report.

    The file gains (or has replaced) an `analysis` group: `front_height(time)` (centred
    window), `front_height_online(time)` (causal, the stop condition's view), `front_fit(time)`
    and the summary as attributes and as `summary_json`. Running it twice gives the same file
    content. The root group is not touched.

    Parameters
    ----------
    path : str or Path
        Result file (NetCDF4).
    json_path : str or Path, optional
        Where to write the summary as JSON.
    plots_dir : str or Path, optional
        Directory for the PNG figures (created if missing).
    options : AnalysisOptions, optional

    Returns
    -------
    dict
        The summary (as `analyze_dataset`), plus `file`, `stored` and `figures`.

    Raises
    ------
    LiqsimError
        Missing or unreadable file, contract violations, unwritable outputs.
    """
    ds = open_result(path)
    analysis = analyze(ds, options)
    summary = dict(analysis.summary)
    summary["file"] = str(path)
    summary["stored"] = write_analysis(path, analysis)
    if plots_dir is not None:
        from liqsim.analysis.figures import make_figures

        summary["figures"] = [str(p) for p in make_figures(analysis, plots_dir)]
    if json_path is not None:
        try:
            Path(json_path).write_text(json.dumps(summary, indent=2) + "\n")
        except OSError as exc:
            raise LiqsimError(
                f"Could not write the JSON summary to `{json_path}`: {exc}."
            ) from None
    return summary
