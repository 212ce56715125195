"""How the fitted front velocity of real runs depends on the fit's RMS cap (docs/analysis.md §9).

For each result file, runs the analysis with `fit_tolerance` (the cap on the straight line's
RMS residual, in sub-layer heights; default 0.5) at several values and prints one markdown
row per file: the fitted window [t_i, t_f], the front velocity and its ratio to the drained
theory at each cap. A trajectory whose own noise is small keeps its fit whatever the cap
(its tolerance is 3 × its noise); a noisy one's window grows with the cap.

    python scripts/front_fit_sensitivity.py FILE.nc [FILE.nc ...] [--caps 0.5,1,2]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from liqsim.analysis import analyze
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import open_result


def row(path: Path, caps: list[float]) -> list[str]:
    """One table row: the file's name and, per cap, window, velocity and ratio (or status)."""
    ds = open_result(path)
    cells = [path.stem]
    for cap in caps:
        a = analyze(ds, AnalysisOptions(fit_tolerance=cap))
        ev = a.events[a.primary]
        fit, ratio = ev.fit, ev.summary.get("front_velocity_ratio")
        if fit.found and ratio is not None:
            cells.append(
                f"[{fit.t_i:.1f}, {fit.t_f:.1f}] s, {1e3 * fit.velocity:.1f} mm/s, {ratio:.2f}"
            )
        else:
            cells.append(fit.status)
    return cells


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", type=Path)
    parser.add_argument("--caps", default="0.5,1,2", help="fit_tolerance values, comma-separated")
    args = parser.parse_args(argv)
    try:
        caps = [float(c) for c in args.caps.split(",")]
    except ValueError:
        print(f"--caps must be comma-separated numbers, got {args.caps!r}", file=sys.stderr)
        return 2
    print("| file | " + " | ".join(f"cap {c:g}: window, velocity, ratio" for c in caps) + " |")
    print("|" + " --- |" * (len(caps) + 1))
    for path in args.files:
        print("| " + " | ".join(row(path, caps)) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
