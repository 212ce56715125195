"""dpp columns at Γ = 0.25, small and large amplitude: does the large one liquefy too?

The papers (docs/physics.md §5 A) find the dpp compaction rate independent of A and f at
fixed Γ. Two columns, identical but for the shaking, A = 0.431 mm (f ≈ 12.0 Hz) and
A = 4.31 mm (f ≈ 3.8 Hz), f from Γ = A ω²/g: 0.1 m wide, 0.3 m high (tall enough for a
front), soft contacts k_n = 1e5 N/m as configs/front_demo_dpp.yaml, κ0 = 6.1e-11 m², 6 s.
Reported per amplitude: max P'/σ0 (0.3 s running mean over the interior sub-layers) and
when mid-depth first reaches 0.9, the initial dilation (largest rise of the surface), the
settlement rate fitted after 1.5 s (both liquefied) and over the whole run, the drop of the
mean porosity, the settling velocity where the layer is liquefied (P'/σ0 ≥ 0.9) against
u_terminal, and the wall cost.

    NUMBA_NUM_THREADS=1 python scripts/wall_row_column.py [--width 0.1] [--duration 6]
        [--out runs/wall_row] [--tag TAG] [--seed 1] [--old] [--amplitudes 4.31e-4 4.31e-3]

`--old` drives the run with the transfer before the wall-row fix
(`FluidCoupling.wall_velocity_in_average`).

Output: one markdown table row per amplitude on stdout (docs/coupling.md quotes it).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from liqsim.config import build_spec
from liqsim.fluid.coupling import FluidCoupling
from liqsim.scales import frequency_for_gamma
from liqsim.simulation import run

GAMMA = 0.25
LATE = 1.5  # s of shaking after which both columns are liquefied (rates fitted after it)


def frequency(amplitude: float) -> float:
    """f such that Γ = A (2πf)²/g."""
    return frequency_for_gamma(GAMMA, amplitude)


def column_spec(
    amplitude: float, width: float, height: float, duration: float, out: Path, seed: int = 1
):
    """The column's run spec (same packing for every amplitude: same seed and layer)."""
    return build_spec({
        "name": f"wall-row-A{amplitude:g}",
        "seed": seed,
        "layer": {
            "width": width,
            "height": height,
            "preparation": {"shake_time": 0.53, "gamma": 0.12, "frequency": 12.0,
                            "relax_time": 0.13},
        },
        "contact": {"kn": 1.0e5, "kt": 2.64e5, "restitution": 0.5, "friction": 0.5},
        "fluid": {"mode": "dpp", "permeability": 6.1e-11},
        "shaking": [{"waveform": "one_minus_cos", "amplitude": amplitude,
                     "frequency": frequency(amplitude), "duration": duration}],
        "output": {"path": str(out), "interval": 0.01},
    })  # fmt: skip


def summarise(path: Path) -> dict[str, float]:
    """max P'/σ0, when mid-depth liquefies, settlement rates and settling where liquefied."""
    ds = xr.open_dataset(path)
    height = ds.attrs["layer_height"]
    half = 0.5 * float(ds.z[1] - ds.z[0])
    inside = ((ds.z > ds.z[0]) & (ds.z + half < height)).values
    w = ds.rolling(time=30, center=True).mean()
    ratio = (w.pressure / ds.sigma0).values[:, inside]
    t = ds.time.values - float(ds.time[0])
    settle = ds.settlement.values
    mid = ratio[:, inside.sum() // 2]
    late = t >= LATE
    liquefied = ratio >= 0.9
    u = w.u_sz.values[:, inside]
    out = {
        "max_ratio": float(np.nanmax(ratio)),
        "mid_ratio": float(np.nanmax(mid)),
        "t_liquefied": float(t[np.argmax(mid >= 0.9)]) if (mid >= 0.9).any() else float("nan"),
        "dilation": float(-settle.min()),
        "rate_late": float(np.polyfit(t[late], settle[late], 1)[0]),
        "rate_all": float(settle[-1] / t[-1]),
        "phi_drop": float(ds.mean_porosity[0] - ds.mean_porosity[-1]),
        "liquefied": int(liquefied.sum()),
        "settling_over_ut": float(-np.nanmean(u[liquefied]) / ds.attrs["u_terminal"])
        if liquefied.any()
        else float("nan"),
        "u_terminal": float(ds.attrs["u_terminal"]),
        "n_grains": int(ds.attrs["n_grains"]),
        "wall": float(ds.attrs["wall_seconds"]),
    }
    ds.close()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.1)
    ap.add_argument("--height", type=float, default=0.3)
    ap.add_argument("--duration", type=float, default=6.0)
    ap.add_argument("--out", type=Path, default=Path("runs/wall_row"))
    ap.add_argument("--tag", default="")
    ap.add_argument("--amplitudes", type=float, nargs="+", default=[4.31e-4, 4.31e-3])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--old", action="store_true", help="drive the run with the transfer before the wall-row fix"
    )
    ap.add_argument("--summarise-only", action="store_true")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print("| A (mm) | f (Hz) | grains | max P'/σ0 | mid-depth max P'/σ0 (first ≥ 0.9 at) | "
          "initial dilation (mm) | settlement rate after 1.5 s (mm/s) | mean rate (mm/s) | "
          "Δ⟨φ⟩ | settling / u_terminal where P'/σ0 ≥ 0.9 | wall (s) |")  # fmt: skip
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for a in args.amplitudes:
        path = args.out / f"column_A{a:g}_s{args.seed}{args.tag}.nc"
        if not args.summarise_only:
            FluidCoupling.wall_velocity_in_average = args.old
            spec = column_spec(a, args.width, args.height, args.duration, path, args.seed)
            run(spec, quiet=True)
        s = summarise(path)
        print(f"| {1e3 * a:.3g} | {frequency(a):.2f} | {s['n_grains']} | {s['max_ratio']:.2f} | "
              f"{s['mid_ratio']:.2f} ({s['t_liquefied']:.2f} s) | {1e3 * s['dilation']:.2f} | "
              f"{1e3 * s['rate_late']:.3f} | {1e3 * s['rate_all']:.3f} | {s['phi_drop']:.4f} | "
              f"{s['settling_over_ut']:.2f} ({s['liquefied']} samples) | {s['wall']:.0f} |",
              flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
