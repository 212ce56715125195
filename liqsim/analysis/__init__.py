"""Post-processing of result files: front, indicators, theory comparison (docs/analysis.md)."""

from pathlib import Path

from liqsim.analysis.files import analyze_file
from liqsim.analysis.front import (
    FrontFit,
    fit_front,
    front_height,
    front_trajectory,
    scan_front,
    smoothed_settling,
)
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.results import Analysis
from liqsim.analysis.summary import analyze, analyze_dataset, to_jsonable
from liqsim.analysis.theory import front_velocity_theory, theory_pressure


def make_figures(analysis: Analysis, plots_dir: str | Path) -> list[Path]:
    """Write the PNG figures of an `Analysis` into `plots_dir` (see `figures.make_figures`).

    matplotlib is imported only here, so importing `liqsim.analysis` stays light.
    """
    from liqsim.analysis.figures import make_figures as _make

    return _make(analysis, plots_dir)


__all__ = [
    "Analysis",
    "AnalysisOptions",
    "FrontFit",
    "analyze",
    "analyze_dataset",
    "analyze_file",
    "fit_front",
    "front_height",
    "front_trajectory",
    "front_velocity_theory",
    "make_figures",
    "scan_front",
    "smoothed_settling",
    "theory_pressure",
    "to_jsonable",
]
