"""What sets scene A's compaction reserve: preparation route or density? (docs/packing.md)

Runs `configs/sweep_scene_a_packing_check.yaml` with --resume (a 0.2 m wide scene A layer
prepared in twenty ways, by sedimentation at several frictions and row pitches, with
variants of the contact law, size distribution and height, or densified by dry shaking;
shaken in dpp or hpp at Γ = 0.25 for 4 s, the first twelve dpp cases at both amplitudes),
then prints one markdown table row per case: the packing's interior φ0 (the `liqsim
prepare` statistic), the layer-mean porosity at the start and over the last 0.25 s, the
settlement, the column rate, the largest P'/σ0, the classification, the front velocity
and the analysis' Δφ where a front was found, and the wall time.

    python scripts/packing_check.py [--report-only] [--runs-dir runs]

The column rate is the mean settlement rate from 0.1 s to 3 s into the shaking over the
layer's u_szC (`liqsim.analysis.study.column_rate_ratio`, the scene A report's measure;
docs/packing.md says what it shows).
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import report_tools
import xarray as xr

from liqsim.analysis import study
from liqsim.output.packing_io import read_packing
from liqsim.preparation import cached_packing_path, packing_key, preparation_spec
from liqsim.sweep import load_sweep
from liqsim.sweep.summary import read_summary

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "configs" / "sweep_scene_a_packing_check.yaml"


def _num(row: dict, key: str, fmt: str, scale: float = 1.0) -> str:
    value = row.get(key, "")
    return format(float(value) * scale, fmt) if value not in ("", None) else "—"


def table(out_dir: Path) -> list[str]:
    """Markdown rows for every case of the sweep (missing results say so)."""
    rows = read_summary(out_dir / "summary.csv")
    lines = [
        "| case | mode | H (m) | σ(d) (mm) | deposition μ | row pitch | prep. shaking Γ, s "
        "| prep. softening | softening | γ (1/s) | γ_t/γ | k_t/k_n | A (mm) "
        "| interior φ0 | ⟨φ⟩ start → end | settlement (mm) | column rate / u_szC | max P'/σ0 "
        "| classification | front velocity (m/s) | Δφ | wall (s) |",
        "|" + " --- |" * 22,
    ]
    for case in load_sweep(SWEEP).cases:
        spec, row = case.spec, rows.get(case.id, {})
        prep = spec.layer.preparation
        head = (
            f"| {case.id} | {spec.fluid.mode} | {spec.layer.height:g} | "
            f"{1e3 * spec.grains.diameter.std:g} | {prep.deposition_friction:g} | "
            f"{prep.row_pitch:g} | {prep.gamma:g}, {prep.shake_time:g} | "
            f"{preparation_spec(spec).contact.softening:g} | "
            f"{spec.contact.softening:g} | {spec.contact.damping:.3g} | "
            f"{spec.contact.tangential_damping_ratio:g} | "
            f"{spec.contact.kt / spec.contact.kn:.3g} | "
            f"{1e3 * spec.shaking[0].amplitude:.3g} | "
        )
        result = out_dir / f"{case.id}.nc"
        if row.get("status") != "ok" or not result.is_file():
            lines.append(head + "not run | | | | | | | | |")
            continue
        packing = cached_packing_path(packing_key(spec))
        phi0 = read_packing(packing)[1]["phi0_interior_mean"] if packing.is_file() else None
        with xr.open_dataset(result) as ds:
            t = ds.time.values
            mean = ds.mean_porosity.values
            late = t >= t[-1] - 0.25
            start, end = float(mean[0]), float(np.mean(mean[late]))
            t0, t1 = report_tools.shaking_span(ds)
            u_c = float(ds.attrs.get("u_terminal", math.nan))
            ratio = study.column_rate_ratio(t, ds.settlement.values, t0, t1, u_c)
        lines.append(
            head
            + (f"{phi0:.4f}" if phi0 is not None else "—")
            + f" | {start:.4f} → {end:.4f} | {_num(row, 'settlement', '.2f', 1e3)} | "
            + ("—" if ratio is None else f"{ratio:.2f}")
            + " | "
            f"{_num(row, 'max_pressure_ratio', '.2f')} | {row['classification']} | "
            f"{_num(row, 'front_velocity', '.3f')} | {_num(row, 'delta_phi', '.4f')} | "
            f"{_num(row, 'wall_seconds', '.0f')} |"
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report-only", action="store_true", help="do not run the sweep")
    parser.add_argument("--runs-dir", type=Path, default=ROOT / "runs")
    args = parser.parse_args(argv)
    out_dir = args.runs_dir / "scene_a_packing_check"
    if not args.report_only:
        cmd = [sys.executable, "-m", "liqsim", "sweep", str(SWEEP), "--resume"]
        subprocess.run(cmd, check=True)
    print("\n".join(table(out_dir)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
