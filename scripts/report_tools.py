"""What the reproduction reports share: paths, Markdown tables, figures, the command line.

Imported by scripts/reproduce_scene_a.py, scripts/reproduce_scene_b.py,
scripts/packing_check.py and the front-fit studies (run from the repository; they put this
folder on sys.path as any script's folder is).
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

REPO = Path(__file__).resolve().parents[1]


def rel(path: Path) -> str:
    """A path as a report names it: relative to the repository root."""
    return Path(os.path.relpath(Path(path).resolve(), REPO)).as_posix()


def fmt(value: float | None, spec: str = ".3g", scale: float = 1.0, empty: str = "–") -> str:
    """A number for a table cell, `empty` for None."""
    return empty if value is None else format(value * scale, spec)


def shaking_span(ds: Any) -> tuple[float, float]:
    """Start and end of the shaking (s), from the file's event attributes or its time axis."""
    time = ds["time"].values
    start = float(ds.attrs.get("event_start", time[0]))
    end = float(ds.attrs.get("event_end", time[-1]))
    return start, min(end, float(time[-1]))


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    return lines + ["| " + " | ".join(r) + " |" for r in rows]


def select(cases: list[Any], **match: Any) -> list[Any]:
    """Cases (anything with a `settings` dict) whose settings match every given key (floats
    within 1e-9 relative)."""

    def same(a: Any, b: Any) -> bool:
        if isinstance(a, float) and isinstance(b, float):
            return math.isclose(a, b, rel_tol=1e-9)
        return a == b

    return [c for c in cases if all(same(c.settings.get(k), v) for k, v in match.items())]


# Two runs from one packing start within this of each other in φ0 (the report's interior
# mean at the first sample), softened to 1e-1 or 1e-2 or not: measured on scene A seed 1,
# 0.432109 / 0.432134 / 0.432138 at 1e-2 / 1e-1 / 1 (2.9e-5 apart). Another realisation of a
# seed (another host's round-off) differed by 1.6e-4 to 4.7e-4 (seeds 1-3), and mostly in
# its grain count too. A softening of 1e-3 moves φ0 by 2.2e-4 from the same packing, so for
# it only the fingerprint tells.
SAME_PACKING_PHI0 = 1.0e-4


def same_packing(a: dict[str, Any], b: dict[str, Any]) -> bool | None:
    """Whether two runs (their metrics) started from one packing: by `packing_fingerprint`
    where both files record it, else by the same grain count and a φ0 within
    SAME_PACKING_PHI0; None when neither can be told."""
    fa, fb = a.get("packing_fingerprint"), b.get("packing_fingerprint")
    if isinstance(fa, str) and isinstance(fb, str) and len(fa) == len(fb) == 16:
        return fa == fb
    na, nb, pa, pb = a.get("n_grains"), b.get("n_grains"), a.get("phi0"), b.get("phi0")
    if None in (na, nb, pa, pb):
        return None
    return na == nb and abs(pa - pb) <= SAME_PACKING_PHI0


def figure(nrows: int, height: float, width: float = 8.0, ncols: int = 1):
    """A figure of nrows x ncols axes (each row `height` inches) on the Agg canvas."""
    fig = Figure(figsize=(width, height * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(nrows, ncols, k + 1) for k in range(nrows * ncols)]
    return fig, axes


def positive_floats(text: str) -> list[float]:
    """argparse type: comma-separated positive numbers ("0.5,1,2")."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if not values or not all(math.isfinite(v) and v > 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected comma-separated positive numbers, got {text!r}")
    return values


def positive_int(text: str) -> int:
    """argparse type: a whole number of at least 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def arguments(description: str, runs_help: str, argv: list[str] | None) -> argparse.Namespace:
    """The reports' common options: --report-only, --runs-dir, --workers, --out."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--report-only", action="store_true", help="skip the sweeps")
    parser.add_argument("--runs-dir", type=Path, default=REPO / "runs", help=runs_help)
    parser.add_argument("--workers", type=int, default=1, help="sweep worker processes")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "reproduction",
                        help="report folder (default docs/reproduction)")  # fmt: skip
    return parser.parse_args(argv)


def run_sweeps(sweeps: list[str], workers: int) -> None:
    """`liqsim sweep FILE --resume --workers N` for each sweep file, in order."""
    for path in sweeps:
        cmd = [sys.executable, "-m", "liqsim", "sweep", path, "--resume", "--workers", str(workers)]
        print("+", " ".join(cmd[2:]), flush=True)
        done = subprocess.run(cmd, cwd=REPO, check=False)
        if done.returncode != 0:
            print(f"(sweep {path} exited {done.returncode}; the report shows what it left)")


def shown_command(script: str, args: argparse.Namespace) -> str:
    """The command line a report names as its origin (defaults left out)."""
    shown = ["python", script]
    if args.report_only:
        shown.append("--report-only")
    if args.runs_dir.resolve() != (REPO / "runs").resolve():
        shown += ["--runs-dir", rel(args.runs_dir)]
    if args.workers != 1 and not args.report_only:
        shown += ["--workers", str(args.workers)]
    return " ".join(shown)
