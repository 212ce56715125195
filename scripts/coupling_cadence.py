"""Measure the error of the fluid coupling cadence (`fluid.update_interval`) on a dpp column.

The coupled column of tests/verification/test_coupled_column.py (Γ = 0.25, κ0 = 6.1e-11)
is run with the pressure updated every k DEM steps, k from a quarter of `auto` to 8×;
reported: wall time, fluid share, settlement after 2 s, mean P'/σ0 and the drained-relation
slope, against the finest cadence. Writes docs/coupling.md's table to stdout.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from conftest import tiny_spec_dict  # noqa: E402

from liqsim.config import build_spec  # noqa: E402
from liqsim.config.derived import time_step  # noqa: E402
from liqsim.errors import LiqsimError  # noqa: E402
from liqsim.model import coupling_interval  # noqa: E402
from liqsim.simulation import Simulation  # noqa: E402

A, GAMMA = 4.31e-4, 0.25


def spec_for(k: int | str, out: Path):
    f = math.sqrt(GAMMA * 9.81 / A) / (2 * math.pi)
    return build_spec(tiny_spec_dict(
        layer={"width": 0.2, "height": 0.1, "preparation": {"gamma": 0.12}},
        fluid={"mode": "dpp", "permeability": 6.1e-11, "update_interval": k},
        shaking=[{"waveform": "one_minus_cos", "amplitude": A, "frequency": f, "duration": 2.0}],
        output={"path": str(out), "interval": 0.01},
    ))  # fmt: skip


def main() -> None:
    out = Path("runs/cadence")
    out.mkdir(parents=True, exist_ok=True)
    base = spec_for("auto", out / "auto.nc")
    auto = coupling_interval(base, time_step(base), 6.1e-11, 0.446)
    rows = []
    for k in sorted({max(1, auto // 4), max(1, auto // 2), auto, 2 * auto, 4 * auto, 8 * auto}):
        spec = spec_for(k, out / f"k{k}.nc")
        sim = Simulation(spec, quiet=True)
        t0 = time.perf_counter()
        try:
            sim.run()
        except LiqsimError as exc:  # an unstable cadence is a result too
            print(f"| {k} | unstable: {str(exc)[:80]}... |")
            continue
        wall = time.perf_counter() - t0
        ds = xr.open_dataset(out / f"k{k}.nc")
        w = ds.rolling(time=30, center=True).mean().sel(time=slice(0.5, 1.85))
        inside = (ds.z > ds.z[0]) & (ds.z + 0.01 < ds.attrs["layer_height"])
        u = w.u_sz.values[:, inside.values].ravel()
        p = (ds.attrs["kappa0"] / 1e-3 * w.pressure_gradient).values[:, inside.values].ravel()
        ratio = float((w.pressure / ds.sigma0).values[:, inside.values].mean())
        rows.append((k, wall, sim.model.fluid_seconds / wall, float(ds.settlement[-1]), ratio,
                     float((u * p).sum() / (p * p).sum())))  # fmt: skip
    ref = rows[0]
    print(f"auto = {auto} steps (dt = {time_step(base):.3g} s)")
    print("| interval (steps) | wall (s) | fluid share | settlement (mm) | error vs finest | "
          "mean P'/σ0 | drained slope |")  # fmt: skip
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for k, wall, share, settle, ratio, slope in rows:
        err = abs(settle / ref[3] - 1)
        print(f"| {k} | {wall:.1f} | {100 * share:.0f}% | {1e3 * settle:.3f} | {100 * err:.1f}% | "
              f"{ratio:.3f} | {slope:.3f} |")  # fmt: skip
    np.save(out / "rows.npy", np.array(rows))


if __name__ == "__main__":
    main()
