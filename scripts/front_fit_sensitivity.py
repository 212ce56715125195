"""How the fitted front velocity of real runs depends on the fit's RMS tolerance rule
(docs/analysis.md §9).

For each result file, prints one markdown row: the primary event's trajectory noise (in
sub-layers, `front_noise`), then the fit - window [t_i, t_f], front velocity and its ratio
to the drained theory - under the rule before 2026-12-25 (the tolerance, 3 x the noise,
clipped at 0.5 sub-layers) and under each `fit_tolerance` given (the largest tolerance
accepted; the default is 5 sub-layers). A trajectory whose noise is below 1/6 sub-layer has
the same fit under both rules; a noisier one is fitted with a tolerance below 3 x its noise
by the old rule, which keeps short windows (scripts/front_fit_noise_study.py).

    python scripts/front_fit_sensitivity.py FILE.nc [FILE.nc ...] [--caps 5]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from report_tools import positive_floats

from liqsim.analysis import analyze
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import open_result, record_from_dataset

OLD_CAP = 0.5  # sub-layers: the clip of the rule before 2026-12-25


def _cell(analysis) -> str:
    ev = analysis.events[analysis.primary]
    fit, ratio = ev.fit, ev.summary.get("front_velocity_ratio")
    if fit.found and ratio is not None:
        return f"[{fit.t_i:.1f}, {fit.t_f:.1f}] s, {1e3 * fit.velocity:.1f} mm/s, {ratio:.2f}"
    return fit.status


def row(path: Path, caps: list[float]) -> list[str]:
    """One table row: the file's name, its noise, the old rule's fit and one per cap."""
    ds = open_result(path)
    dz = record_from_dataset(ds).dz
    default = AnalysisOptions()
    a0 = analyze(ds, default)
    noise = a0.events[a0.primary].fit.noise
    if noise is None:  # no front detected: every rule gives the same status
        return [path.stem, "–", _cell(a0)] + [_cell(a0) for _ in caps]
    # the old rule, exactly: tolerance = clip(3 noise, 0.1 dz, 0.5 dz), which the default
    # rule gives with the noise factor lowered to 0.5 dz / noise
    factor = min(default.fit_noise_factor, OLD_CAP * dz / noise) if noise > 0 else 3.0
    cells = [
        path.stem,
        f"{noise / dz:.2f}",
        _cell(analyze(ds, AnalysisOptions(fit_noise_factor=factor))),
    ]
    for cap in caps:
        cells.append(_cell(analyze(ds, AnalysisOptions(fit_tolerance=cap))))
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
