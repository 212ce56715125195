"""How the fitted front velocity of real runs depends on the fit's RMS tolerance rule
(docs/analysis.md §9).

For each result file, prints one markdown row for its primary event (the first with a
front, else the first): the trajectory noise (in sub-layers, `front_noise`), then the fit -
window [t_i, t_f], front velocity and its ratio to the drained theory - under the rule
before 2026-12-25 (the tolerance, 3 x the noise, clipped at 0.5 sub-layers) and under each
`fit_tolerance` given (the largest tolerance accepted; the default is 5 sub-layers). A
trajectory whose noise is below 1/6 sub-layer has the same fit under both rules; a noisier
one is fitted with a tolerance below 3 x its noise by the old rule, which keeps short
windows (scripts/front_fit_noise_study.py).

    python scripts/front_fit_sensitivity.py FILE.nc [FILE.nc ...] [--caps 5]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from front_fit_noise_study import OLD_CAP, old_rule_options
from report_tools import positive_floats

from liqsim.analysis import analyze
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import open_result, record_from_dataset


def _cell(analysis, index: int) -> str:
    ev = analysis.events[index]
    fit, ratio = ev.fit, ev.summary.get("front_velocity_ratio")
    if fit.found and ratio is not None:
        return f"[{fit.t_i:.1f}, {fit.t_f:.1f}] s, {1e3 * fit.velocity:.1f} mm/s, {ratio:.2f}"
    return fit.status


def row(path: Path, caps: list[float]) -> list[str]:
    """One table row: the file's name, the primary event's noise, and that event's fit under
    the old rule and under each cap."""
    ds = open_result(path)
    dz = record_from_dataset(ds).dz
    a0 = analyze(ds, AnalysisOptions())
    if a0.primary is None:  # no shaking event
        return [path.stem, "–", "no shaking event"] + ["no shaking event" for _ in caps]
    k = a0.primary
    noise = a0.events[k].fit.noise
    if noise is None:  # no front detected: every rule gives the same status
        return [path.stem, "–", _cell(a0, k)] + [_cell(a0, k) for _ in caps]
    # the old rule, exactly for this event (its noise sets the emulated factor)
    cells = [path.stem, f"{noise / dz:.2f}", _cell(analyze(ds, old_rule_options(noise, dz)), k)]
    for cap in caps:  # the default cap's analysis is a0's
        options = AnalysisOptions(fit_tolerance=cap)
        cells.append(_cell(a0 if options == a0.options else analyze(ds, options), k))
    return cells


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", type=Path)
    parser.add_argument("--caps", type=positive_floats, default="5",
                        help="fit_tolerance values, comma-separated")  # fmt: skip
    args = parser.parse_args(argv)
    caps = args.caps
    head = ["file", "noise (sub-layers)", f"clipped at {OLD_CAP:g} (before)"]
    head += [f"fit_tolerance {c:g}" for c in caps]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for path in args.files:
        print("| " + " | ".join(row(path, caps)) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
