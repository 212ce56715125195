"""How the automatic front fit behaves on noisy synthetic trajectories (docs/analysis.md §9).

A synthetic front rises at 50 mm/s from 0.3 m at t = 3 s for 20 s of record, sampled every
0.01 s, in three shapes: `steady` (rises to the end), `stall` (stops at 15 s) and `kink`
(halves its speed at 11 s). Its noise is white noise averaged over one time window (as the
analysis' centred smoothing correlates a real trajectory) and scaled so that
`trajectory_noise` reads the stated level, in sub-layers of 2 cm. Each trajectory is fitted
with the default options and with the old rule (the RMS tolerance clipped at 0.5
sub-layers). One markdown row per shape and noise level: the fraction of seeds with a fit,
the velocity's mean relative error ± its seed spread, and the median fitted [t_i, t_f].

    python scripts/front_fit_noise_study.py [--seeds 20] [--levels 0.25,0.5,1,1.5,2]
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

import numpy as np
from report_tools import positive_floats, positive_int

from liqsim.analysis import AnalysisOptions, fit_front
from liqsim.analysis.front_fit import trajectory_noise

DZ = 0.02  # sub-layer height (m), as in scenes A and B
VELOCITY = 0.05  # m/s
T_START, Z_START = 3.0, 0.3
T_STALL, T_KINK = 15.0, 11.0
DT, DURATION = 0.01, 20.0
SHAPES = ("steady", "stall", "kink")


OLD_CAP = 0.5  # sub-layers: where the rule before 2026-12-25 clipped the tolerance


def old_rule_options(
    noise: float, dz: float, options: AnalysisOptions | None = None
) -> AnalysisOptions:
    """Options under which the default rule gives a trajectory of this noise the tolerance
    of the rule before 2026-12-25, clip(factor x noise, 0.1, 0.5) sub-layers: the noise
    factor lowered to 0.5 dz / noise where the old clip bound (exact, since the default
    rule then never reaches its `fit_tolerance` limit)."""
    options = options or AnalysisOptions()
    if not noise > 0:  # both rules give the 0.1 sub-layer floor
        return options
    factor = min(options.fit_noise_factor, OLD_CAP * dz / noise)
    return replace(options, fit_noise_factor=factor)


def old_rule(t: np.ndarray, h: np.ndarray):
    """The fit of one synthetic trajectory under the rule before 2026-12-25."""
    ok = np.isfinite(h)
    noise = trajectory_noise(t[ok], h[ok], AnalysisOptions().time_window)
    return fit_front(t, h, DZ, old_rule_options(noise, DZ))


def trajectory(shape: str, noise: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Time and height (m) of a synthetic front of `shape` with `noise` sub-layers of noise.

    NaN before the front starts; the noise is scaled so that `trajectory_noise` measures
    `noise` x DZ on the noisy trajectory."""
    if shape not in SHAPES:
        raise ValueError(f"shape must be one of {SHAPES}, got {shape!r}")
    t = np.arange(0.0, DURATION, DT)
    rise = np.clip(t, T_START, None) - T_START
    if shape == "stall":
        rise = np.minimum(rise, T_STALL - T_START)
    elif shape == "kink":
        rise = np.minimum(rise, T_KINK - T_START) + 0.5 * np.clip(t - T_KINK, 0.0, None)
    clean = np.where(t < T_START, np.nan, Z_START + VELOCITY * rise)
    window = int(round(AnalysisOptions().time_window / DT))
    rng = np.random.default_rng(seed)
    white = rng.standard_normal(t.size + window - 1)
    smooth = np.convolve(white, np.ones(window) / window, mode="valid")
    ok = np.isfinite(clean)
    measured = trajectory_noise(t[ok], clean[ok] + smooth[ok], AnalysisOptions().time_window)
    return t, clean + smooth * noise * DZ / measured


def cell(fits: list) -> str:
    """`found fraction, mean error ± spread, [t_i, t_f]` of a list of FrontFit."""
    found = [f for f in fits if f.found]
    if not found:
        return "no fit"
    err = np.array([f.velocity / VELOCITY - 1.0 for f in found])
    t_i = np.median([f.t_i for f in found])
    t_f = np.median([f.t_f for f in found])
    return (
        f"{len(found)}/{len(fits)}, {100 * err.mean():+.1f} ± {100 * err.std():.1f} %, "
        f"[{t_i:.1f}, {t_f:.1f}] s"
    )


def study(levels: list[float], seeds: int) -> list[list[str]]:
    """Rows: shape, noise level, the old rule's cell and the default rule's cell."""
    options = AnalysisOptions()
    rows = []
    for shape in SHAPES:
        for level in levels:
            runs = [trajectory(shape, level, 1000 + s) for s in range(seeds)]
            rows.append(
                [
                    shape,
                    f"{level:g}",
                    cell([old_rule(t, h) for t, h in runs]),
                    cell([fit_front(t, h, DZ, options) for t, h in runs]),
                ]
            )
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=positive_int, default=20)
    parser.add_argument("--levels", type=positive_floats, default="0.25,0.5,1,1.5,2",
                        help="noise levels, in sub-layers, comma-separated")  # fmt: skip
    args = parser.parse_args(argv)
    print(
        "| shape | noise (sub-layers) | old rule (tolerance clipped at 0.5 sub-layers) "
        "| default rule |"
    )
    print("| --- | --- | --- | --- |")
    for r in study(args.levels, args.seeds):
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
