"""How much of the compaction source in the bottom fluid rows comes from the wall's motion.

The wall's half-grains sit in grid row 0 and move rigidly with the wall. Before the
wall-row fix ("old") they were averaged into each row-0 node's solid velocity with the
node's own wall share f_n, so a slip between wall and grains became (u_wall − ū) ∂f_n/∂x,
a source −(1/(βφ))∇·u_s of alternating sign in rows 0–1. The fix ("fix") uses the row-mean
share f̄ (liqsim/fluid/transfer.py); "x-only" is the naive alternative of leaving the wall
out of u_sx only.

A dpp column (0.2 m wide, 0.1 m high, 186 grains, k_n = 1e5 N/m, κ0 = 6.1e-11 m², the
column of tests/verification/test_coupled_column.py) is shaken at Γ = 0.25 with
A = 0.431 mm (f ≈ 12.0 Hz) and A = 4.31 mm (f ≈ 3.8 Hz), 2 s each, once driven by the old
transfer (`FluidCoupling.wall_velocity_in_average = True`) and once by the fix. At every
pressure update after the first 0.25 s the three sources are computed from the same grain
state, ∇·u_s = S_n/A_n per node (1/s). Table 1, over updates and nodes of rows 0–1: rms of
each, rms of old − fix (the wall-slip share: pure ∂u_sx/∂x, zero on every row mean), the
interior rows' rms, the row-mean ∇·u_s (the compaction there) and the rms slip between the
wall and the mobile grains of row 0. Table 2, pressures over σ0 at the wall: the
quasi-static P' (K P' = −S, the grid's own transmissibilities) that block means over 100
updates (≈ 4 ms: they average out the contact rattling, not the slip, which follows the
shaking) would hold in rows 0–1, from the wall-slip share alone and from each whole source
less its row means; and the run's own P' less its row mean in rows 0–1.

    NUMBA_NUM_THREADS=1 python scripts/wall_row_source.py [--duration 2] [--width 0.2]

Prints two markdown tables (docs/coupling.md quotes them). Cost: ≈ 3 min on 2 idle cores.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.sparse.linalg import spsolve

from liqsim.config import build_spec
from liqsim.fluid import transfer
from liqsim.fluid.coupling import FluidCoupling, _wall_in_average
from liqsim.fluid.pressure import MatrixPattern, face_transmissibilities, solid_flux_source
from liqsim.scales import frequency_for_gamma
from liqsim.simulation import run

GAMMA = 0.25
SKIP = 0.25  # s of shaking left out (start-up)
BLOCK = 100  # updates per block mean (≈ 4 ms: averages out the contact rattling, not the
# slip, which follows the shaking period of 83–260 ms)


def frequency(amplitude: float) -> float:
    """f such that Γ = A (2πf)²/g."""
    return frequency_for_gamma(GAMMA, amplitude)


VARIANTS = ("old", "fix", "x-only")


class Recorder:
    """Wraps `FluidCoupling.update`; accumulates the three sources of every update."""

    def __init__(self) -> None:
        keys = (*VARIANTS, "share", "interior", "slip", "p_run", "x_part", "z_part", "rows_12")
        self.square = {k: 0.0 for k in keys}
        self.mean_bottom = 0.0
        self.n = 0
        self.block = {k: 0.0 for k in VARIANTS}
        self.blocks: dict[str, list[np.ndarray]] = {k: [] for k in VARIANTS}
        self.permeability: list[np.ndarray] = []
        self.grid = None
        self.viscosity = 1.0e-3
        self._orig = FluidCoupling.update

    def install(self) -> None:
        orig = self._orig
        rec = self

        def update(self, interval, x, z, r, disp_x, disp_z, vx, vz, n_mobile):
            orig(self, interval, x, z, r, disp_x, disp_z, vx, vz, n_mobile)
            if disp_x is None or self.time < SKIP + 1e-12:
                return
            g = self.grid
            rec.grid, rec.viscosity = g, self.viscosity
            wall_ux = float(disp_x[n_mobile]) / interval if len(disp_x) > n_mobile else 0.0
            shape, sums, cv = g.shape, self._sums, self._cv
            ux_old, uz_old = (u.reshape(shape) for u in _wall_in_average(sums, wall_ux, cv))
            # the fix's velocities from the same sums (the run may be driven by the old ones)
            fields = np.zeros((4, sums.shape[1]))
            transfer.nodal_fields(
                sums[0], sums[1], sums[2], sums[3], sums[4], cv, 1.0, wall_ux, g.nx,
                self.porosity_min, self.porosity_max, transfer.EMPTY_SOLID_FRACTION,
                fields[0], fields[1], fields[2], fields[3],
            )  # fmt: skip
            ux_fix, uz_fix = fields[1].reshape(shape), fields[2].reshape(shape)
            mobile = sums[4] > 1e-12 * cv
            ux_x = np.full(sums.shape[1], wall_ux)
            ux_x[mobile] = sums[1][mobile] / sums[4][mobile]
            area = g.node_area
            src = {
                "old": solid_flux_source(g, ux_old, uz_old) / area,
                "fix": solid_flux_source(g, ux_fix, uz_fix) / area,
                "x-only": solid_flux_source(g, ux_x.reshape(shape), uz_old) / area,
            }
            sq = rec.square
            for k in VARIANTS:
                sq[k] += float(np.mean(src[k][:2] ** 2))
                rec.block[k] = rec.block[k] + src[k]
            sq["share"] += float(np.mean((src["old"] - src["fix"])[:2] ** 2))
            zero = np.zeros(shape)
            sq["x_part"] += float(np.mean((solid_flux_source(g, ux_fix, zero) / area)[1:3] ** 2))
            sq["z_part"] += float(np.mean((solid_flux_source(g, zero, uz_fix) / area)[1:3] ** 2))
            sq["rows_12"] += float(np.mean(src["fix"][1:3] ** 2))
            sq["interior"] += float(np.mean(src["fix"][2:-1] ** 2))
            sq["slip"] += float(np.mean((ux_x[: g.nx] - wall_ux) ** 2))
            p = self.pressure[:2]
            sq["p_run"] += float(np.mean((p - p.mean(axis=1, keepdims=True)) ** 2))
            rec.mean_bottom += float(np.mean(src["fix"][:2]))
            rec.n += 1
            if rec.n % BLOCK == 0:
                for k in VARIANTS:
                    rec.blocks[k].append(rec.block[k] / BLOCK)
                    rec.block[k] = 0.0
                rec.permeability.append(self.permeability.copy())

        FluidCoupling.update = update

    def uninstall(self) -> None:
        FluidCoupling.update = self._orig

    def quasi_static_rms(self, sources: list[np.ndarray]) -> float:
        """rms over blocks and rows 0–1 of the P' that each block-mean source (less its row
        means) alone would hold: K P' = −S, K the grid's operator at that block's κ."""
        g = self.grid
        pattern = MatrixPattern(g)
        total, count = 0.0, 0
        for src, kappa in zip(sources, self.permeability, strict=True):
            tx, tz = face_transmissibilities(g, kappa, self.viscosity)
            k = pattern.matrix(np.zeros(pattern.n), 1.0, tx, tz)
            fluct = (src - src.mean(axis=1, keepdims=True)) * g.node_area
            p = spsolve(k.tocsc(), -fluct[: g.nz_cells].ravel()).reshape(g.nz_cells, -1)
            total += float(np.sum(p[:2] ** 2))
            count += p[:2].size
        return math.sqrt(total / count)


def column_spec(amplitude: float, width: float, duration: float, out: Path):
    return build_spec({
        "name": "wall-row-source",
        "seed": 1,
        "layer": {"width": width, "height": 0.1, "preparation": {"gamma": 0.12}},
        "contact": {"kn": 1.0e5, "kt": 2.64e5, "restitution": 0.5, "friction": 0.5},
        "fluid": {"mode": "dpp", "permeability": 6.1e-11},
        "shaking": [{"waveform": "one_minus_cos", "amplitude": amplitude,
                     "frequency": frequency(amplitude), "duration": duration}],
        "output": {"path": str(out), "interval": 0.01},
    })  # fmt: skip


def rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a))))


def measure(amplitude: float, old_dynamics: bool, width: float, duration: float, out: Path):
    rec = Recorder()
    rec.install()
    FluidCoupling.wall_velocity_in_average = old_dynamics
    path = out / f"source_A{amplitude:g}_{'old' if old_dynamics else 'fix'}.nc"
    t0 = time.perf_counter()
    try:
        run(column_spec(amplitude, width, duration, path), quiet=True)
    finally:
        rec.uninstall()
        FluidCoupling.wall_velocity_in_average = False
    wall = time.perf_counter() - t0
    with xr.open_dataset(path) as ds:
        sigma_bottom = float(ds.sigma0[0])
    n = rec.n
    m = {k: math.sqrt(v / n) for k, v in rec.square.items()}
    m["p_run"] /= sigma_bottom
    share = [a - b for a, b in zip(rec.blocks["old"], rec.blocks["fix"], strict=True)]
    m["qs_share"] = rec.quasi_static_rms(share) / sigma_bottom
    for k in VARIANTS:
        m[f"qs_{k}"] = rec.quasi_static_rms(rec.blocks[k]) / sigma_bottom
    m["row_mean"] = rec.mean_bottom / n
    m["wall"] = wall
    return m


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--width", type=float, default=0.2)
    ap.add_argument("--out", type=Path, default=Path("runs/wall_row"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = []
    for a in (4.31e-4, 4.31e-3):
        for old in (True, False):
            results.append((a, old, measure(a, old, args.width, args.duration, args.out)))
    print(
        f"Table 1: ∇·u_s in grid rows 0–1 (1/s), rms over nodes and pressure updates after "
        f"{SKIP} s; {args.width} × 0.1 m column, Γ = {GAMMA}, {args.duration} s each.\n"
    )
    print(
        "| A (mm) | PGV (m/s) | run driven by | old | fix | x-only | old − fix (wall slip) "
        "| interior rows, fix | row-mean ∇·u_s, fix | slip, row 0 (m/s) | wall (s) |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for a, old, m in results:
        pgv = a * 2 * math.pi * frequency(a)
        print(f"| {1e3 * a:.3g} | {pgv:.3f} | {'old' if old else 'fix'} | {m['old']:.3f} | "
              f"{m['fix']:.3f} | {m['x-only']:.3f} | {m['share']:.4f} | {m['interior']:.3f} | "
              f"{m['row_mean']:.4f} | {m['slip']:.4f} | {m['wall']:.0f} |")  # fmt: skip
    print("\nThe fix's source in rows 1–2 split into its ∂u_sx/∂x and ∂u_sz/∂z parts (rms, 1/s):"
          "\n")  # fmt: skip
    print("| A (mm) | run driven by | ∂u_sx/∂x | ∂u_sz/∂z | sum |")
    print("| --- | --- | --- | --- | --- |")
    for a, old, m in results:
        print(f"| {1e3 * a:.3g} | {'old' if old else 'fix'} | {m['x_part']:.3f} | "
              f"{m['z_part']:.3f} | {m['rows_12']:.3f} |")  # fmt: skip
    print(f"\nTable 2: P' in rows 0–1 over σ0 at the wall, rms; quasi-static from {BLOCK}-update "
          "block means.\n")  # fmt: skip
    print("| A (mm) | run driven by | from old − fix | from old | from fix | from x-only | "
          "the run's P' − row mean |")  # fmt: skip
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for a, old, m in results:
        print(f"| {1e3 * a:.3g} | {'old' if old else 'fix'} | {m['qs_share']:.4f} | "
              f"{m['qs_old']:.3f} | {m['qs_fix']:.3f} | {m['qs_x-only']:.3f} | "
              f"{m['p_run']:.3f} |")  # fmt: skip


if __name__ == "__main__":
    main()
