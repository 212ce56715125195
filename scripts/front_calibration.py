"""Calibrate `model: front` on the scene B DEM cases and check it reproduces them.

Reads the scene B summary (docs/reproduction/scene_b_summary.csv, written by
scripts/reproduce_scene_b.py from the result files), fits

- Δφ(Sp) = c Sp^n, the front model's own `front.calibration` law (liqsim/front/calibration.py),
- z0(f) = a + b f, the front's start height (the DEM analysis' fitted front at t_i) against
  the shaking frequency, least squares,
- t_i, the delay from the start of shaking to the front rising steadily: the cases' mean,

then runs `model: front` for every DEM case with a front (its A, f and φ0, the fitted Δφ at
its Sp, z0 at its f and the mean t_i), analyses the front run with `liqsim analyze` (the
same estimators as the DEM's) and compares front velocity and t_e case by case, within the
issue's 15%. Writes the table into docs/front_model.md between the calibration markers.

    python scripts/front_calibration.py [--summary CSV] [--doc docs/front_model.md]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import tempfile
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import report_tools

from liqsim.analysis import analyze_dataset
from liqsim.analysis.record import open_result
from liqsim.config import build_spec, load_spec
from liqsim.front import run_front
from liqsim.front.calibration import load_calibration

REPO = report_tools.REPO
SUMMARY = REPO / "docs" / "reproduction" / "scene_b_summary.csv"
DOC = REPO / "docs" / "front_model.md"
BASE = REPO / "configs" / "scene_b.yaml"
TOLERANCE = 0.15  # model against DEM, front velocity and t_e (issue: within 15%)
START, END = "<!-- scene-b-calibration:start -->", "<!-- scene-b-calibration:end -->"


@dataclass
class DemCase:
    id: str
    amplitude: float
    frequency: float
    seismic_power: float
    phi0: float
    delta_phi: float
    front_velocity: float
    t_i: float
    z0: float
    t_e: float | None
    duration: float


def _num(row: dict, key: str) -> float | None:
    try:
        v = float(row.get(key) or "nan")
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def read_cases(path: Path, duration: float) -> list[DemCase]:
    """The cases with a measured front, Δφ, t_i and z0."""
    out = []
    with path.open(newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            need = ("seismic_power", "phi0", "delta_phi", "front_velocity", "t_i", "z0")
            vals = {k: _num(row, k) for k in need}
            if row.get("status") != "ok" or any(v is None for v in vals.values()):
                continue
            if row.get("delta_phi_status", "ok") not in ("", "ok"):
                continue
            out.append(
                DemCase(
                    row["id"],
                    float(row["amplitude"]),
                    float(row["frequency"]),
                    vals["seismic_power"],
                    vals["phi0"],
                    vals["delta_phi"],
                    vals["front_velocity"],
                    vals["t_i"],
                    vals["z0"],
                    _num(row, "t_e"),
                    duration,
                )  # fmt: skip
            )
    return out


def fit_start(cases: list[DemCase]) -> tuple[float, float, float]:
    """z0 = a + b f by least squares (b = 0 with one frequency); returns (a, b, rms)."""
    f = np.array([c.frequency for c in cases])
    z = np.array([c.z0 for c in cases])
    if np.ptp(f) > 0 and len(cases) >= 2:
        b, a = np.polyfit(f, z, 1)
    else:
        a, b = float(z.mean()), 0.0
    rms = float(np.sqrt(np.mean((z - (a + b * f)) ** 2)))
    return float(a), float(b), rms


def front_spec(case: DemCase, base, calibration: Path, z0: float, t_i: float, out: Path):
    """The `model: front` spec of one DEM case (the scene B layer, fluid and grains)."""
    fl = base.fluid
    return build_spec(
        {
            "name": f"front-{case.id}",
            "model": "front",
            "grains": {
                "diameter": {"distribution": "constant", "mean": base.grains.diameter.mean},
                "density": base.grains.density,
            },
            "layer": {"width": base.layer.width, "height": base.layer.height},
            "fluid": {
                "mode": "dpp",
                "density": fl.density,
                "viscosity": fl.viscosity,
                "permeability": fl.permeability,
                "water_level": "top",
            },
            "front": {
                "phi0": case.phi0,
                "delta_phi": None,
                "calibration": str(calibration),
                "z0": max(0.0, z0),
                "t_i": max(0.0, t_i),
            },
            "shaking": [
                {
                    "waveform": "one_minus_cos",
                    "amplitude": case.amplitude,
                    "frequency": case.frequency,
                    "duration": case.duration,
                }
            ],
            "output": {"path": str(out), "interval": base.output.interval, "bin_height": 2.0},
        }
    )


def compare(summary: Path, workdir: Path) -> tuple[list[str], dict]:
    """Fit, run the front model per case, and the Markdown lines of the comparison."""
    base = load_spec(BASE)
    duration = float(base.shaking[0].duration)
    cases = read_cases(summary, duration)
    if len(cases) < 3:
        return [
            f"Calibration not done: {len(cases)} scene B case(s) with a measured front in "
            f"`{report_tools.rel(summary)}`; the Δφ(Sp) fit needs at least 3."
        ], {}
    law = load_calibration(summary)
    a, b, z_rms = fit_start(cases)
    t_i = float(np.mean([c.t_i for c in cases]))
    rows, ok_v, ok_t, n_t = [], 0, 0, 0
    for c in cases:
        out = workdir / f"front_{c.id}.nc"
        run_front(front_spec(c, base, summary, a + b * c.frequency, t_i, out), out)
        s = analyze_dataset(open_result(out))
        v = s.get("front_velocity")
        te = s.get("t_e")
        rv = v / c.front_velocity if v else None
        rt = te / c.t_e if (te and c.t_e) else None
        ok_v += rv is not None and abs(rv - 1) <= TOLERANCE
        if c.t_e is not None:
            n_t += 1
            ok_t += rt is not None and abs(rt - 1) <= TOLERANCE
        rows.append([
            c.id, f"{c.seismic_power:.3g}", f"{c.delta_phi:.4f}", f"{law(c.seismic_power):.4f}",
            f"{c.front_velocity * 1e3:.1f}", report_tools.fmt(v, ".1f", 1e3),
            report_tools.fmt(rv, ".2f"), report_tools.fmt(c.t_e, ".1f"),
            report_tools.fmt(te, ".1f"), report_tools.fmt(rt, ".2f"),
        ])  # fmt: skip
    when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    lines = [
        f"Generated by `python scripts/front_calibration.py` on {when} from "
        f"`{report_tools.rel(summary)}` ({len(cases)} DEM cases with a front). Fits: "
        f"Δφ = {law.prefactor:.3g} Sp^{law.exponent:.3f} (R² {law.r2:.2f}); "
        f"z0 = {a:.3f} + {b:.4f} f m (f in Hz; rms {z_rms:.3f} m); t_i = {t_i:.2f} s (mean). "
        "Front velocities in mm/s, t_e in s; ratio = model / DEM.",
        "",
        *report_tools.table(
            [
                "case",
                "Sp",
                "Δφ DEM",
                "Δφ fit",
                "u_front DEM",
                "u_front model",
                "ratio",
                "t_e DEM",
                "t_e model",
                "ratio",
            ],
            rows,
        ),  # fmt: skip
        "",
        f"Within {TOLERANCE:.0%}: front velocity in {ok_v} of {len(cases)} cases, t_e in "
        f"{ok_t} of {n_t} (cases whose DEM front reached the surface within the shaking).",
    ]
    return lines, {"velocity_ok": ok_v, "t_e_ok": ok_t, "cases": len(cases), "t_e_cases": n_t}


def write_doc(doc: Path, lines: list[str]) -> None:
    """Replace the text between the calibration markers of `doc` (appending them if absent)."""
    text = doc.read_text(encoding="utf-8")
    block = "\n".join([START, *lines, END])
    if START in text and END in text:
        head, rest = text.split(START, 1)
        text = head + block + rest.split(END, 1)[1]
    else:
        text = text.rstrip("\n") + "\n\n## Calibrated on scene B\n\n" + block + "\n"
    doc.write_text(text, encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--summary", type=Path, default=SUMMARY)
    parser.add_argument("--doc", type=Path, default=DOC)
    args = parser.parse_args(argv)
    if not args.summary.is_file():
        print(f"no summary at {args.summary}; run scripts/reproduce_scene_b.py", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        lines, _ = compare(args.summary, Path(tmp))
    write_doc(args.doc, lines)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
