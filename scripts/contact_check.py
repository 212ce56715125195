"""Does a contact detail the papers do not state make scene A's packing give way faster?

(docs/packing.md, "Friction and rolling resistance move the compaction the wrong way";
issue 11.) The full-width scene A packings of seeds 1-3 (`configs/scene_a_threshold.yaml`,
the threshold study's, from the packing cache; prepared when missing, ~3 min each) are
pinned with `layer.packing`, so that only the run's contact law changes: the friction μ
(`contact.friction`, the papers' 0.5) or the rolling resistance μ_r
(`contact.rolling_friction`, none in the papers). hpp at Γ = 0.25 (A = 0.0431 cm, 12.0 Hz)
for 3 s at softening 1e-2, and dpp at the two lowest frictions. The script writes the sweep
spec into the runs folder (the packing paths are this machine's), runs it with `liqsim
sweep --resume` and prints a markdown table of the scene A report's measures, mean ± seed
spread (sample standard deviation) per contact law, then the two findings at the papers'
stiffness (seed 1). Cost: 27 cases of 1.5-3 min on two threads and two of 13-15 min.

    python scripts/contact_check.py [--report-only] [--runs-dir runs] [--packing-dir DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import report_tools
import reproduce_scene_a as scene_a
import yaml

from liqsim.analysis.study import seed_stats
from liqsim.config import load_spec
from liqsim.preparation import cached_packing_path, load_or_prepare, packing_key
from liqsim.sweep.results import is_complete

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "configs" / "scene_a_threshold.yaml"
SEEDS = (1, 2, 3)
COMMON = {"shaking.0.frequency": 12.0057, "contact.softening": 0.01}
# contact laws in the run: label, mode, overrides
LAWS = [
    ("μ = 0.1", "hpp", {"contact.friction": 0.1}),
    ("μ = 0.2", "hpp", {"contact.friction": 0.2}),
    ("μ = 0.3", "hpp", {"contact.friction": 0.3}),
    ("μ = 0.5 (the papers')", "hpp", {"contact.friction": 0.5}),
    ("μ = 0.7", "hpp", {"contact.friction": 0.7}),
    ("μ = 0.5, μ_r = 0.02", "hpp", {"contact.rolling_friction": 0.02}),
    ("μ = 0.5, μ_r = 0.1", "hpp", {"contact.rolling_friction": 0.1}),
    ("μ = 0.1", "dpp", {"contact.friction": 0.1}),
    ("μ = 0.2", "dpp", {"contact.friction": 0.2}),
]
# the two findings at the papers' stiffness, seed 1 (~12 min a case on two threads)
STIFF = [
    ("μ = 0.5, μ_r = 0.1", "hpp", {"contact.rolling_friction": 0.1}),
    ("μ = 0.1", "dpp", {"contact.friction": 0.1}),
]
STIFF_SEED = 1
# the case groups: title, contact laws, seeds, at the papers' stiffness
GROUPS = [
    ("Softening 1e-2, seeds " + ", ".join(map(str, SEEDS)), LAWS, SEEDS, False),
    (f"The papers' stiffness (softening 1), seed {STIFF_SEED}", STIFF, (STIFF_SEED,), True),
]


def case_id(mode: str, overrides: dict, seed: int, stiff: bool = False) -> str:
    if "contact.rolling_friction" in overrides:
        tag = f"mur{round(100 * overrides['contact.rolling_friction']):03d}"
    else:
        tag = f"mu{round(10 * overrides['contact.friction']):02d}"
    return f"{mode}_{tag}_s{seed}" + ("_kn1" if stiff else "")


def packing_file(seed: int, packing_dir: Path | None) -> Path:
    """The seed's packing: `packing_dir`/sN.h5 if given, else the threshold study's cached
    one, prepared if the cache lacks it."""
    if packing_dir is not None:
        return (packing_dir / f"s{seed}.h5").resolve()
    spec = load_spec(BASE, [f"seed={seed}"])
    path = cached_packing_path(packing_key(spec))
    if not path.exists():
        load_or_prepare(spec)
    return path


def write_sweep(out_dir: Path, packing_dir: Path | None) -> Path:
    packings = {seed: str(packing_file(seed, packing_dir)) for seed in SEEDS}
    cases = {}
    for seed in SEEDS:
        for _, laws, seeds, stiff in GROUPS:
            if seed not in seeds:
                continue
            for _, mode, overrides in laws:
                cases[case_id(mode, overrides, seed, stiff)] = {
                    "fluid.mode": mode, "seed": seed, "layer.packing": packings[seed], **COMMON,
                    **({"contact.softening": 1.0} if stiff else {}), **overrides,
                }  # fmt: skip
    sweep = {"base": str(BASE), "out_dir": str(out_dir.resolve()), "cases": cases}
    path = out_dir / "sweep.yaml"
    out_dir.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(sweep, sort_keys=False, allow_unicode=True))
    return path


def _row(out_dir: Path, label: str, mode: str, ids: list[str]) -> list[str]:
    got = []
    for cid in ids:
        path = out_dir / f"{cid}.nc"
        if is_complete(path):  # a case still running is left out
            metrics, _, ds = scene_a.measure(path)
            ds.close()
            got.append(metrics)

    def cell(key: str, spec: str, scale: float = 1.0) -> str:
        if not got:
            return scene_a.NOT_RUN
        return scene_a.fmt_stats(seed_stats([m[key] for m in got]), spec, scale, len(ids))

    return [
        mode, label, str(len(got)), cell("relative", ".2f", 100.0), cell("column_ratio", ".2f"),
        cell("transmission", ".2f"), cell("p_mid", ".2f") if mode == "dpp" else "–",
        cell("wall_seconds", ".0f"),
    ]  # fmt: skip


def table(out_dir: Path) -> list[str]:
    """Markdown tables, one per case group: each contact law, mean ± seed spread."""
    header = ["mode", "contact law in the run", "seeds", "Δ⟨φ⟩/φ0 after 3 s (%)",
              "column rate / u_szC", "transmission", "mid-depth P'/σ0", "wall (s)"]  # fmt: skip
    lines: list[str] = []
    for title, laws, seeds, stiff in GROUPS:
        rows = [
            _row(out_dir, label, mode, [case_id(mode, overrides, s, stiff) for s in seeds])
            for label, mode, overrides in laws
        ]
        lines += ([""] if lines else []) + [f"{title}:", "", *report_tools.table(header, rows)]
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report-only", action="store_true", help="do not run the sweep")
    parser.add_argument("--runs-dir", type=Path, default=ROOT / "runs")
    parser.add_argument("--packing-dir", type=Path, default=None, help="packings DIR/sN.h5")
    args = parser.parse_args(argv)
    out_dir = args.runs_dir / "contact_check"
    if not args.report_only:
        report_tools.run_sweeps([str(write_sweep(out_dir, args.packing_dir))], workers=1)
    print("\n".join(table(out_dir)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
