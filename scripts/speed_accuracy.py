"""Speed against accuracy: scene A, dpp, Γ = 0.25, on a ladder of fidelity settings.

Every setting runs from one shared packing (prepared soft, relaxed at the papers'
stiffness) and is compared with the finest affordable reference (k_n × 1, dt_factor 0.1,
auto coupling, backward Euler). Errors: front velocity, linear compaction rate (settlement
slope before t_e), Δφ, and the relative L2 error of the time-averaged P' profile. The front
model is compared too. Writes docs/speed_accuracy.{csv,png,md}.

Usage: python scripts/speed_accuracy.py [--duration 2.0] [--width 0.8] [--reuse]

The linear compaction rate is the slope of the settlement over the second half of the run,
Δφ the interior porosity drop over the run (a front velocity needs a longer run than the
ladder affords on this machine; it is reported where `analyze` finds one).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import time
from pathlib import Path

import numpy as np
import xarray as xr

from liqsim.analysis import analyze_file
from liqsim.bench import prepared_state
from liqsim.config import build_spec
from liqsim.config.derived import time_step
from liqsim.errors import LiqsimError
from liqsim.front import run_front
from liqsim.output.packing_io import write_packing
from liqsim.simulation import run

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
A = 4.31e-4  # m (the papers' smaller amplitude)
GAMMA = 0.25


def base_spec(width: float, duration: float, packing: Path | None) -> dict:
    freq = math.sqrt(GAMMA * 9.81 / A) / (2 * math.pi)
    return {
        "name": "speed-accuracy",
        "layer": {"width": width, "height": 0.28, "packing": str(packing) if packing else None},
        "fluid": {"mode": "dpp", "permeability": 6.1e-11},
        "shaking": [{"waveform": "sine", "amplitude": A, "frequency": freq, "duration": duration}],
        "output": {"interval": 0.01},
    }


LADDER = [
    # (setting, overrides)
    ("reference", []),
    ("kn_x1e-1", ["contact.softening=1e-1"]),
    ("kn_x1e-2", ["contact.softening=1e-2"]),
    ("kn_x1e-3", ["contact.softening=1e-3"]),
    ("kn_x1e-4", ["contact.softening=1e-4"]),
    # past the coupling bound: refused unless allowed, to show what happens there
    (
        "kn_x1e-2_update_x4",
        ["contact.softening=1e-2", "fluid.allow_unstable=true", "fluid.update_interval=UPDATE4"],
    ),
    (
        "kn_x1e-2_update_x16",
        ["contact.softening=1e-2", "fluid.allow_unstable=true", "fluid.update_interval=UPDATE16"],
    ),
    ("kn_x1e-2_quasi_static", ["contact.softening=1e-2", "fluid.scheme=quasi_static"]),
    ("kn_x1e-2_dt_factor_0.2", ["contact.softening=1e-2", "time.dt_factor=0.2"]),
]


def mean_profile(ds: xr.Dataset, t0: float, t1: float) -> np.ndarray:
    return ds.pressure.sel(time=slice(t0, t1)).mean("time").values


def settlement_rate(ds: xr.Dataset) -> float:
    """Linear compaction rate: slope of the settlement over the second half of the run (m/s)."""
    t = ds.time.values
    keep = t >= 0.5 * t[-1]
    return float(np.polyfit(t[keep], ds.settlement.values[keep], 1)[0])


def porosity_drop(ds: xr.Dataset) -> float:
    """Δφ of the interior sub-layers between the start and the last 0.1 s of the run."""
    H = ds.attrs["layer_height"]
    half = 0.5 * float(ds.z[1] - ds.z[0])
    inside = ((ds.z > ds.z[0]) & (ds.z + half < H)).values
    phi = ds.porosity.values[:, inside].mean(axis=1)
    late = ds.time.values >= ds.time.values[-1] - 0.1
    return float(phi[0] - phi[late].mean())


def rel(a, b):
    if a is None or b is None or not np.isfinite(a) or not np.isfinite(b) or b == 0:
        return math.nan
    return abs(a / b - 1.0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--width", type=float, default=0.8)
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "speed_accuracy")
    ap.add_argument("--skip", nargs="*", default=[])
    ap.add_argument("--reuse", action="store_true", help="keep finished result files")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    # one packing for all settings
    spec0 = build_spec(base_spec(args.width, args.duration, None))
    state = prepared_state(spec0)
    packing = args.out / "packing.h5"
    write_packing(packing, state, {"n_grains": state.n_mobile}, spec0)

    from liqsim.model import coupling_interval

    rows = []
    unstable: list[tuple[str, float, str]] = []
    ref = None
    for setting, overrides in LADDER:
        if setting in args.skip:
            continue
        spec = build_spec(base_spec(args.width, args.duration, packing), [
            o for o in overrides if "UPDATE" not in o
        ])  # fmt: skip
        if any("UPDATE" in o for o in overrides):
            auto = coupling_interval(spec, time_step(spec), 6.1e-11, 0.44)
            mult = 4 if any("UPDATE4" in o for o in overrides) else 16
            spec = build_spec(spec.model_dump(mode="json"),
                              [f"fluid.update_interval={auto * mult}"])  # fmt: skip
        path = args.out / f"{setting}.nc"
        if args.reuse and path.is_file() and int(xr.open_dataset(path).attrs["completed"]) == 1:
            wall = float(xr.open_dataset(path).attrs["wall_seconds"])
        else:
            t0 = time.perf_counter()
            try:
                run(spec, path, quiet=True)
            except LiqsimError as exc:  # a setting past its stability limit is a result too
                print(json.dumps({"setting": setting, "unstable": str(exc)[:200]}))
                unstable.append((setting, time.perf_counter() - t0, str(exc).split(".")[0]))
                continue
            wall = time.perf_counter() - t0
        summary = analyze_file(path)
        ds = xr.open_dataset(path)
        t_end = float(ds.time[-1])
        prof = mean_profile(ds, 0.25 * t_end, 0.75 * t_end)
        row = {
            "setting": setting,
            "wall_seconds": wall,
            "front_velocity": summary.get("front_velocity"),
            "compaction_rate": settlement_rate(ds),
            "delta_phi": porosity_drop(ds),
            "classification": summary.get("classification"),
            "profile": prof,
            "z": ds.z.values,
        }
        ds.close()
        if ref is None:
            ref = row
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k not in ("profile", "z")}))

    # the front model with the reference's measured porosities
    with xr.open_dataset(args.out / "reference.nc") as rds:
        phi0_ref = float(rds.attrs["phi0"])
    fspec = base_spec(args.width, args.duration, None)
    fspec["model"] = "front"
    fspec["front"] = {"phi0": phi0_ref, "delta_phi": max(ref["delta_phi"], 1e-4), "t_i": 0.0}
    fspec["layer"].pop("packing")
    fspec["fluid"] = {"permeability": 6.1e-11}
    t0 = time.perf_counter()
    fpath = run_front(build_spec(fspec), args.out / "front_model.nc")
    fwall = time.perf_counter() - t0
    fsum = analyze_file(fpath)
    fds = xr.open_dataset(fpath)
    window = slice(0.25 * args.duration, 0.75 * args.duration)
    front_profile = fds.pressure.sel(time=window).mean("time").values
    rows.append(
        {
            "setting": "front_model",
            "wall_seconds": fwall,
            "front_velocity": fsum.get("front_velocity"),
            "compaction_rate": settlement_rate(fds),
            "delta_phi": porosity_drop(fds),
            "classification": fsum.get("classification"),
            "profile": np.interp(ref["z"], fds.z.values, front_profile),
            "z": ref["z"],
        }
    )

    table = []
    for r in rows:
        p_ref = ref["profile"]
        prof = np.interp(ref["z"], r["z"], r["profile"])  # a blown-up layer has more bins
        l2 = float(np.linalg.norm(prof - p_ref) / max(np.linalg.norm(p_ref), 1e-30))
        table.append({
            "setting": r["setting"],
            "wall_seconds": round(r["wall_seconds"], 2),
            "speedup": round(ref["wall_seconds"] / r["wall_seconds"], 1),
            "error_front_velocity": rel(r["front_velocity"], ref["front_velocity"]),
            "error_compaction_rate": rel(r["compaction_rate"], ref["compaction_rate"]),
            "error_delta_phi": rel(r["delta_phi"], ref["delta_phi"]),
            "error_pressure_profile": l2,
            "front_velocity": r["front_velocity"],
            "compaction_rate": r["compaction_rate"],
            "delta_phi": r["delta_phi"],
            "classification": r["classification"],
        })  # fmt: skip
    for setting, wall, why in unstable:
        table.append({**{k: math.nan for k in table[0]}, "setting": setting,
                      "wall_seconds": round(wall, 2), "speedup": math.nan,
                      "classification": f"unstable: {why}"})  # fmt: skip
    DOCS.mkdir(exist_ok=True)
    with open(DOCS / "speed_accuracy.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    chart(table)
    print(f"wrote {DOCS / 'speed_accuracy.csv'} and .png")


def chart(table: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    pts = []
    for r in table[1:]:
        if str(r["classification"]).startswith("unstable"):
            continue
        errs = [r[k] for k in r if k.startswith("error_") and np.isfinite(r[k])]
        e = max(errs) if errs else math.nan
        pts.append((r["wall_seconds"], e, r["setting"]))
        ax.scatter(r["wall_seconds"], e, color="k" if r["setting"] != "front_model" else "r")
        ax.annotate(r["setting"], (r["wall_seconds"], e), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")  # fmt: skip
    finite = sorted((p for p in pts if np.isfinite(p[1])), key=lambda p: p[0])
    front, best = [], math.inf
    for p in finite:
        if p[1] < best:
            front.append(p)
            best = p[1]
    if front:
        ax.plot([p[0] for p in front], [p[1] for p in front], "b--", label="Pareto front")
    ax.axvline(table[0]["wall_seconds"], color="g", lw=0.8, label="reference wall time")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("largest relative error vs reference (-)")
    ax.set_title("scene A, dpp, Γ = 0.25: speed against accuracy")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "speed_accuracy.png", dpi=120)


if __name__ == "__main__":
    main()
