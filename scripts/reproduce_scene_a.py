"""Reproduce scene A of Ben-Zeev et al. 2020 and write docs/reproduction/scene_a.md.

By default runs the four scene A sweeps with `liqsim sweep FILE --resume --workers N`
(configs/sweep_scene_a_threshold.yaml, _stiffness.yaml, _reserve.yaml and the ~8 h
_threshold_kn1.yaml at the papers' stiffness; the packings are prepared and cached by the
sweep), then builds the report from the result files:

    python scripts/reproduce_scene_a.py [--workers N]      (or: make reproduce-scene-a)
    python scripts/reproduce_scene_a.py --report-only [--runs-dir DIR]

Every number of the report is computed here from the result files it names (the metric
definitions are in liqsim/analysis/study.py and repeated in the report). Figures go beside
the report as PNG. Result files are not in git and need not survive from one checkout to
the next, so every measured case is also written to docs/reproduction/scene_a_cases.json
(its settings, numbers and the curves the figures draw, thinned); a case whose file is
missing or incomplete keeps its entry there (marked "kept") and shows as "not run" only
where it has none. The front run's maps need its file.
"""

from __future__ import annotations

import csv
import json
import math
import sys
import time
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import report_tools
import scene_a_long
from matplotlib.figure import Figure

from liqsim import __version__
from liqsim.analysis import analyze, study
from liqsim.analysis.figures import pressure_ratio_map, settling_map
from liqsim.analysis.record import open_result, parse_config, record_from_dataset
from liqsim.analysis.study import seed_stats
from liqsim.config import build_spec
from liqsim.errors import LiqsimError
from liqsim.grains.deposition import SURFACE_SUBLAYERS, WALL_SUBLAYERS
from liqsim.output.packing_io import NOT_RECORDED
from liqsim.scales import GRAVITY
from liqsim.sweep.results import is_complete
from liqsim.sweep.spec import load_sweep

REPO = report_tools.REPO
SWEEPS = {  # in the order the full command runs them: the ~8 h full-stiffness study last
    "threshold": "configs/sweep_scene_a_threshold.yaml",
    "stiffness": "configs/sweep_scene_a_stiffness.yaml",
    "reserve": "configs/sweep_scene_a_reserve.yaml",
    "springfix": "configs/sweep_scene_a_springfix.yaml",
    "long": "configs/sweep_scene_a_long.yaml",
    "threshold_kn1": "configs/sweep_scene_a_threshold_kn1.yaml",
}
# read by the report but never run by its command: run by the code before the spring fix
REFERENCE_SWEEPS = {"springfix_prefix": "configs/sweep_scene_a_springfix_prefix.yaml"}
# The full-stiffness cases kept from before result files recorded `source_revision` (a2a2928)
# ran from a worktree at this commit, which has the tangential spring before its fix (0d993af):
# the developers' record, shown as "stated" where the file's own record is missing.
PRE_FIX = "threshold_kn1_prefix"  # those cases, kept apart: the spring-fix check supersedes them
UNRECORDED_REVISION = {
    "threshold_kn1": "5aa5f61",
    PRE_FIX: "5aa5f61",
    "springfix_prefix": "5aa5f61",
}
GAMMAS = (0.06, 0.08, 0.10, 0.125, 0.15, 0.20, 0.25)
MODES = ("hpp", "dpp")
RIGID = 0.01  # Δ⟨φ⟩/φ0 below this: rigid (issue 11, the paper's "no compaction")
# the reserve table's rigid translation also needs the shear through (transmission at least
# this) and, in dpp, no liquefaction (max P'/σ0 at mid-depth below this)
RIGID_TRANSMISSION = 0.9
RIGID_PRESSURE = 0.5
PAPER_DELTA_PHI = 0.005  # 0.434 -> 0.429 (docs/physics.md §5)
PAPER_PHI0 = 0.434
COMPACTION_WINDOW = 0.25  # s, time mean of Δ⟨φ⟩ at the end of shaking
TRANSMISSION_WINDOW = 1.0  # s, last second of shaking
FRONT_CASE = "dpp_g250_s1"  # the reserve sweep's 10 s front run
FRONT_RATIO = (0.8, 1.25)  # front_velocity / front_velocity_theory (issue 11)
BALANCE_TOLERANCE = 0.25  # Δφ against Δφ_balance (issue 11)
DRAINED_TOLERANCE = 0.10  # drained-relation slope within 1 ± this
NOT_RUN = "not run"
# `analyze`'s numbers that the 10 s section shows, kept with a case's metrics
ANALYSIS_KEYS = ("front_velocity_ratio", "max_pressure_ratio")
KEPT_JSON = "scene_a_cases.json"  # the measured cases, beside the report (read_kept)
KEPT = "kept"
# a kept time series is thinned to at most this many samples: 10 s at the study's 0.02 s
# sampling is kept whole, so the 10 s section reads the same numbers from a kept entry as
# from its file (entries written before 2026-12-24 were thinned to 301)
KEPT_POINTS = 601
FIGURES = (
    "scene_a_threshold.png",
    "scene_a_compaction.png",
    "scene_a_front_maps.png",
    "scene_a_drained.png",
    "scene_a_rate.png",
    "scene_a_long.png",
)


@dataclass
class CaseResult:
    """One case of a sweep: its settings (from the sweep spec) and its numbers (from its file)."""

    sweep: str
    id: str
    path: Path
    settings: dict[str, Any]
    status: str = NOT_RUN
    metrics: dict[str, Any] = field(default_factory=dict)
    series: dict[str, np.ndarray] = field(default_factory=dict)
    # `analyze`'s result (reserve sweep only: its table and the front section read it), or
    # why the analysis failed
    analysis: Any = None
    analysis_error: str | None = None
    source: str = "file"  # or KEPT: read back from KEPT_JSON (no file, no analysis)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def kept(self) -> bool:
        return self.ok and self.source == KEPT

    @property
    def classification(self) -> str | None:
        """`analyze`'s classification (reserve sweep), from the analysis or the kept entry."""
        if self.analysis is not None:
            return str(self.analysis.summary.get("classification"))
        value = self.metrics.get("classification")
        return None if value is None else str(value)

    def get(self, key: str) -> float | None:
        value = self.metrics.get(key) if self.ok else None
        return None if value is None or not math.isfinite(value) else float(value)


# --- measuring one file -----------------------------------------------------------------------


def settings_of(spec: Any) -> dict[str, Any]:
    """Mode, Γ, A, f, κ0, softening, seed and duration of a case's run spec."""
    shake = spec.shaking[0]
    omega = 2 * math.pi * shake.frequency
    return {
        "mode": spec.fluid.mode,
        "gamma": round(shake.amplitude * omega**2 / GRAVITY, 3),
        "amplitude": shake.amplitude,
        "frequency": shake.frequency,
        "kappa0": spec.fluid.permeability,
        "softening": spec.contact.softening,
        "seed": spec.seed,
        "duration": shake.duration,
    }


def measure(path: Path) -> tuple[dict[str, Any], dict[str, np.ndarray], Any]:
    """The report's numbers of one complete result file (definitions in the report)."""
    ds = open_result(path)
    rec = record_from_dataset(ds)
    t0, t1 = report_tools.shaking_span(ds)
    layers = {"wall": WALL_SUBLAYERS, "top": SURFACE_SUBLAYERS}
    comp = study.relative_compaction(rec, t1, COMPACTION_WINDOW, **layers)
    rate = study.initial_rate(rec, t0, t1)
    steps = float(ds.attrs.get("steps", math.nan))
    grains = float(ds.attrs.get("n_grains", math.nan))
    metrics = {
        "phi0": comp.phi0,
        "mean_phi0": float(rec.mean_porosity[0]),
        "settlement": comp.settlement,
        "delta_phi": comp.delta_phi,
        "relative": comp.relative,
        "relative_field": comp.relative_field,
        "transmission": study.transmission_ratio(rec, t1, TRANSMISSION_WINDOW),
        "rate": rate.rate,
        "rate_method": rate.method,
        "t_e": rate.t_e,
        "t_from": rate.t_from,
        "u_terminal": rec.u_terminal,
        "rate_ratio": None if rate.rate is None else rate.rate / rec.u_terminal,
        "column_ratio": study.column_rate_ratio(rec.time, rec.settlement, t0, t1, rec.u_terminal),
        "p_mid": study.midlayer_pressure_ratio(rec, t0, t1),
        "wall_seconds": float(ds.attrs.get("wall_seconds", math.nan)),
        "threads": float(ds.attrs.get("threads", math.nan)),
        "steps": steps,
        "n_grains": grains,
        "grain_steps": steps * grains,
        "dt": float(ds.attrs.get("dt", math.nan)),
        "simulated": float(rec.time[-1] - rec.time[0]),
        "version": str(ds.attrs.get("liqsim_version", "?")),
        "source_revision": str(ds.attrs.get("source_revision", NOT_RECORDED)),
        "packing_fingerprint": str(ds.attrs.get("packing_fingerprint", NOT_RECORDED)),
        "h0": float(rec.surface_height[0]),
        "width": float(rec.config.get("layer", {}).get("width", math.nan)),
        "height": float(rec.config.get("layer", {}).get("height", math.nan)),
    }
    balance = study.compaction_series(rec)
    # the file's own mean porosity must give the same Δ⟨φ⟩ (it is the same solid volume)
    metrics["balance_check"] = float(
        np.nanmax(np.abs(balance - (rec.mean_porosity[0] - rec.mean_porosity)))
    )
    phi0 = comp.phi0 or math.nan
    series = {
        "time": rec.time - t0,
        "relative": balance / phi0,
        "z": rec.z,
        "transmission_profile": study.transmission_profile(rec, t1, TRANSMISSION_WINDOW),
    }
    return metrics, series, ds


def failed_cases(summary: Path) -> dict[str, str]:
    """Case id -> error of the cases a sweep's summary.csv lists as failed."""
    if not summary.is_file():
        return {}
    with summary.open(newline="") as f:
        rows = list(csv.DictReader(f))
    return {r["id"]: r.get("error") or "failed" for r in rows if r.get("status") == "failed"}


def _key(res: CaseResult) -> str:
    return f"{res.sweep}/{res.id}"


def _thin(series: dict[str, np.ndarray]) -> dict[str, list[float]]:
    """The figures' curves as JSON lists, the time series thinned to <= KEPT_POINTS."""
    step = max(1, math.ceil(len(series.get("time", [])) / KEPT_POINTS))
    out = {}
    for name, values in series.items():
        v = np.asarray(values, dtype=float)
        v = v[::step] if name in ("time", "relative") else v
        out[name] = [None if not math.isfinite(x) else float(x) for x in v]
    return out


def write_kept(groups: dict[str, list[CaseResult]], path: Path) -> None:
    """KEPT_JSON: every measured case (from a file or kept before), key "sweep/id"."""
    data = {}
    for cases in groups.values():
        for c in cases:
            if not c.ok:
                continue
            metrics = dict(c.metrics)
            if c.classification is not None:
                metrics["classification"] = c.classification
            metrics = {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                       for k, v in metrics.items()}  # fmt: skip
            data[_key(c)] = {"settings": c.settings, "metrics": metrics,
                             "series": _thin(c.series)}  # fmt: skip
    path.write_text(json.dumps(data, indent=0, ensure_ascii=False) + "\n", encoding="utf-8")


def read_kept(path: Path) -> dict[str, dict[str, Any]]:
    """KEPT_JSON's entries ("sweep/id" -> settings, metrics, series); empty without one."""
    if not path.is_file():
        return {}
    return json.loads(path.read_text(encoding="utf-8"))


def kept_result(res: CaseResult, entry: dict[str, Any]) -> CaseResult:
    """`res` filled from its kept entry (its result file is not here)."""
    res.status, res.source = "ok", KEPT
    res.settings = dict(entry.get("settings") or res.settings)
    res.metrics = {k: (math.nan if v is None else v) for k, v in entry["metrics"].items()}
    res.series = {k: np.array([math.nan if x is None else x for x in v], dtype=float)
                  for k, v in (entry.get("series") or {}).items()}  # fmt: skip
    return res


def superseded(metrics: dict[str, Any], sweep: str) -> bool:
    """A full-stiffness case (its file's or its kept entry's metrics) that records no source
    revision: written before a2a2928, so run before the spring fix."""
    revision = metrics.get("source_revision", NOT_RECORDED)
    return sweep == "threshold_kn1" and revision == NOT_RECORDED


def pre_fix_group(kept: dict[str, dict[str, Any]]) -> list[CaseResult]:
    """The full-stiffness cases run before the tangential-spring fix, kept as `PRE_FIX`/id:
    entries already there, and superseded `threshold_kn1` entries (copied on first sight, so
    that a new file for the case does not lose them)."""
    entries = {k.split("/", 1)[1]: v for k, v in kept.items() if k.startswith(PRE_FIX + "/")}
    for key, entry in kept.items():
        sweep, case_id = key.split("/", 1)
        if superseded(entry.get("metrics") or {}, sweep):
            entries.setdefault(case_id, entry)
    return [
        kept_result(CaseResult(PRE_FIX, case_id, Path(f"{PRE_FIX}/{case_id}.nc"), {}), entry)
        for case_id, entry in entries.items()
    ]


def collect(
    runs_dir: Path, kept: dict[str, dict[str, Any]] | None = None
) -> tuple[dict[str, list[CaseResult]], Any]:
    """Every case of the sweeps (`SWEEPS`, `REFERENCE_SWEEPS`), measured where its result
    file is complete, else from its `kept` entry (read_kept) where it has one.

    Returns the cases per sweep and the front run's dataset (the reserve sweep's
    `FRONT_CASE`; None when it is not there).
    """
    kept = kept or {}
    out: dict[str, list[CaseResult]] = {}
    front_ds = None
    for name, rel in {**SWEEPS, **REFERENCE_SWEEPS}.items():
        sweep = load_sweep(REPO / rel)
        failures = failed_cases(runs_dir / sweep.out_dir.name / "summary.csv")
        cases = []
        for case in sweep.cases:
            path = runs_dir / sweep.out_dir.name / f"{case.id}.nc"
            settings = settings_of(case.spec) if case.spec is not None else {}
            res = CaseResult(name, case.id, path, settings)
            if path.is_file() and not is_complete(path):
                res.status = "running (file incomplete)"
            elif path.is_file():
                try:
                    res.metrics, res.series, ds = measure(path)
                    res.status = "ok"
                    if name in ("reserve", "long"):  # in memory: no result file is written
                        try:
                            res.analysis = analyze(ds)
                            summary = res.analysis.summary
                            for key in ANALYSIS_KEYS:
                                res.metrics[key] = summary.get(key)
                        except LiqsimError as exc:
                            res.analysis_error = str(exc)
                        if name == "reserve" and case.id == FRONT_CASE:
                            front_ds = ds
                except (LiqsimError, KeyError, ValueError, OSError) as exc:
                    res.status = f"unreadable ({type(exc).__name__}: {str(exc)[:80]})"
            elif failures.get(case.id):
                res.status = f"failed ({failures[case.id][:80]})"
            if res.ok:  # the settings the file was run with, not those the sweep names now
                try:
                    res.settings = settings_of(build_spec(parse_config(ds.attrs.get("config"))))
                except LiqsimError:  # a spec this version no longer reads: the sweep's
                    pass
                changed = [k for k, v in settings.items() if res.settings.get(k) != v]
                res.metrics["differs"] = ", ".join(changed)
                if superseded(res.metrics, name):
                    res.status = (
                        "superseded (the file records no source revision: written before "
                        "a2a2928, so before the tangential-spring fix)"
                    )
            elif _key(res) in kept and superseded(kept[_key(res)].get("metrics") or {}, name):
                res.status = (
                    f"superseded (ran at {UNRECORDED_REVISION[name]}, before the "
                    f"tangential-spring fix; kept as {PRE_FIX}/{case.id})"
                )
            elif _key(res) in kept:
                res = kept_result(res, kept[_key(res)])
            cases.append(res)
        out[name] = cases
    return out, front_ds


# --- aggregation and formatting ---------------------------------------------------------------


NOT_APPLICABLE = "—"


def fmt(value: float | None, spec: str = ".3g", scale: float = 1.0, empty: str = NOT_RUN) -> str:
    """A number in a table cell; `empty` where there is none."""
    return empty if value is None else format(scale * value, spec)


def gamma_label(g: float) -> str:
    """Γ as the sweep names it: two decimals, three where needed (0.10, 0.125)."""
    return f"{g:.2f}" if math.isclose(g, round(g, 2)) else f"{g:.3f}"


def group_stats(group: list[CaseResult], key: str, spec: str = ".3g", scale: float = 1.0) -> str:
    """Mean ± seed spread of a metric over a group of cases; "not run" when none ran, "—"
    when those that ran do not have it (P' in hpp)."""
    if not any(c.ok for c in group):
        return NOT_RUN
    return fmt_stats(seed_stats([c.get(key) for c in group]), spec, scale, len(group))


def fmt_stats(stats: tuple, spec: str = ".3g", scale: float = 1.0, total: int = 3) -> str:
    mean, std, n = stats
    if mean is None:
        return NOT_APPLICABLE
    text = format(scale * mean, spec)
    if std is not None:
        text += f" ± {format(scale * std, spec)}"
    return text + (f" ({n} of {total})" if n < total else "")


select = report_tools.select
table = report_tools.table


def expected(gamma: float) -> str | None:
    """The paper's state at Γ (issue 11; docs/physics.md §5): rigid, compacts or not stated."""
    if gamma <= 0.10 + 1e-9:
        return "rigid"
    if gamma >= 0.20 - 1e-9:
        return "compacts"
    return None


def state(mean: float | None) -> str | None:
    return None if mean is None else ("rigid" if mean < RIGID else "compacts")


def verdict(measured: str | None, paper: str | None) -> str:
    if measured is None:
        return NOT_RUN
    if paper is None:
        return f"{measured} (paper: transition)"
    return f"{measured} {'✓' if measured == paper else '✗'}"


# --- the report's sections --------------------------------------------------------------------


def main_cases(cases: list[CaseResult]) -> list[CaseResult]:
    """The threshold sweep's Γ series: small amplitude, κ0 = 6.1e-11 m²."""
    return [c for c in cases if c.settings.get("amplitude") == 4.31e-4 and not _low_kappa(c)]


def _low_kappa(c: CaseResult) -> bool:
    return (c.settings.get("kappa0") or 0.0) < 1e-11


def threshold_section(cases: list[CaseResult]) -> list[str]:
    base = main_cases(cases)
    rows = []
    for g in GAMMAS:
        row = [gamma_label(g)]
        for mode in MODES:
            group = select(base, mode=mode, gamma=g)
            rel = seed_stats([c.get("relative") for c in group])
            row += [
                group_stats(group, "relative", ".3g", 100.0),
                group_stats(group, "transmission", ".3f"),
                verdict(state(rel[0]), expected(g)),
            ]
        row.append(expected(g) or "transition (hpp Γc ≈ 0.16, §4)")
        rows.append(row)
    header = ["Γ", "hpp Δ⟨φ⟩/φ0 (%)", "hpp transmission", "hpp verdict"]
    header += ["dpp Δ⟨φ⟩/φ0 (%)", "dpp transmission", "dpp verdict", "paper"]
    return table(header, rows)


def stiff_threshold_lines(kn1: list[CaseResult]) -> list[str]:
    """The threshold table at the papers' stiffness, or how far its sweep has got."""
    done = sum(c.ok for c in kn1)
    sweep = SWEEPS["threshold_kn1"]
    if not done:
        return [
            f"**At the papers' stiffness** (`{sweep}`, the same {len(kn1)} cases with "
            "`contact.softening: 1.0`, ~9–10 min a case on 2 threads): not run yet. The "
            "softening check below accepts no softer setting for these two numbers, so the "
            "table above rests on softened contacts until it has run.",
        ]
    status = (
        "all run: the softening check below accepts no softer setting for these two "
        "numbers, so these are the verdicts issue 11 asks for"
        if done == len(kn1)
        else "the study is incomplete; the softening check below accepts no softer setting "
        "for these two numbers, so these verdicts replace those above once all have run"
    )
    return [
        f"**At the papers' stiffness** (`{sweep}`, {done} of {len(kn1)} cases run; {status}):",
        "",
        *threshold_section(kn1),
    ]


def agreement_lines(cases: list[CaseResult]) -> list[str]:
    """How the porosity field's interior Δφ agrees with the mass balance."""
    done = [
        c for c in cases if c.get("relative") is not None and c.get("relative_field") is not None
    ]
    if not done:
        return ["- Cross-check against the porosity field: no result file yet."]
    checks = [c.get("balance_check") for c in done if c.get("balance_check") is not None]
    lines = []
    if checks:
        lines.append(
            f"- The files' `mean_porosity` gives the same Δ⟨φ⟩ to within {max(checks):.2g} "
            f"(largest difference over every sample of {len(checks)} files)."
        )
    big = [c for c in done if c.get("relative") >= RIGID]
    small = [c for c in done if c.get("relative") < RIGID]
    if big:
        ratio = [c.get("relative_field") / c.get("relative") for c in big]
        lines.append(
            f"- Cross-check, compacting cases (Δ⟨φ⟩/φ0 ≥ {RIGID:.0%}, {len(big)} files): the "
            f"interior field's Δφ over the mass balance's is {np.median(ratio):.3g} (median), "
            f"{min(ratio):.3g}–{max(ratio):.3g} (range)."
        )
    if small:
        diff = [abs(c.get("relative_field") - c.get("relative")) for c in small]
        above = sum(c.get("relative_field") >= RIGID for c in small)
        lines.append(
            f"- Cross-check, cases below {RIGID:.0%} ({len(small)} files): the field's "
            f"Δφ/φ0 and the mass balance's differ by at most {100 * max(diff):.3g} percentage "
            f"points (median {100 * float(np.median(diff)):.3g}); "
            + (
                f"the field also puts every one below {RIGID:.0%}."
                if above == 0
                else f"the field puts {above} of them at {RIGID:.0%} or more."
            )
        )
    return lines


def drained_bound(cases: list[CaseResult]) -> list[float]:
    """Per dpp threshold file: Δ⟨φ⟩/φ0 of a layer whose surface settles at u_szC for the
    whole shaking, (1 − ⟨φ⟩0) u_szC T/(H0 − u_szC T)/φ0 (the most a drained layer compacts)."""
    keys = ("u_terminal", "simulated", "mean_phi0", "h0", "phi0")
    dpp = [c for c in main_cases(cases) if c.ok and c.settings.get("mode") == "dpp"]
    bound = []
    for c in dpp:
        if all(c.get(k) is not None for k in keys):
            s = c.get("u_terminal") * c.get("simulated")
            bound.append((1 - c.get("mean_phi0")) * s / (c.get("h0") - s) / c.get("phi0"))
    return bound


def _bound_text(bound: list[float]) -> str:
    lo, hi = f"{100 * min(bound):.3g}", f"{100 * max(bound):.3g}"
    return f"{lo if lo == hi else f'{lo}–{hi}'}%"


def drained_bound_lines(cases: list[CaseResult]) -> list[str]:
    """The most a drained dpp layer can compact in the shaking time: settling at u_szC."""
    bound = drained_bound(cases)
    if not bound:
        return []
    return [
        "- Bound in dpp: a layer whose surface settles at u_szC for the whole shaking "
        "compacts by Δ⟨φ⟩/φ0 = (1 − ⟨φ⟩0) u_szC T/(H0 − u_szC T)/φ0 = "
        f"{_bound_text(bound)} (the dpp files' u_terminal, H0, φ0 "
        "and shaking time T), so the 1% line can be crossed in dpp only by a faster "
        "settlement than the drained theory allows; the dpp rate table below measures the "
        "compaction against u_szC instead.",
    ]


def _verdict_word(ok: bool | None) -> str:
    return NOT_RUN if ok is None else ("yes" if ok else "no")


def _pass_word(ok: bool | None) -> str:
    return NOT_RUN if ok is None else ("passes" if ok else "fails")


def _all_of(oks: list[bool | None]) -> bool | None:
    """True if every check passed, None if any is missing, else False."""
    return None if None in oks else all(oks)


def check_runs_at_full_stiffness(kn1: list[CaseResult]) -> list[CaseResult]:
    """The softening check's papers'-stiffness runs: seed 1 of the full-stiffness study at
    Γ = 0.10 and 0.25 (the same specs; the stiffness sweep does not run them again)."""
    return [c for c in main_cases(select(kn1, seed=1)) if c.settings.get("gamma") in (0.10, 0.25)]


def revision_of(c: CaseResult) -> str:
    """The source revision a case ran from: its file's record, else the developers' record."""
    if not c.ok:
        return NOT_RUN
    recorded = c.metrics.get("source_revision")
    if isinstance(recorded, str) and recorded != NOT_RECORDED:
        return recorded
    stated = UNRECORDED_REVISION.get(c.sweep)
    return f"{stated} (stated; not in the file)" if stated else NOT_RECORDED


def spring_fix_lines(
    before: list[CaseResult], before_here: list[CaseResult], fix: list[CaseResult]
) -> list[str]:
    """The tangential-spring fix at the papers' stiffness, Γ = 0.25, seed 1: the fixed
    kernel's runs (`SWEEPS["springfix"]`) paired with the pre-fix kernel's runs from the same
    packing on the same host (`REFERENCE_SWEEPS["springfix_prefix"]`). The fix counts as
    below the seed spread when the paired difference is smaller than the pre-fix study's
    spread over its seeds (`PRE_FIX`, run on the earlier host); beside it, how far the
    pre-fix kernel itself moved from the earlier host's seed-1 run to this one (another
    realisation of the seed's packing)."""
    intro = (
        "**The tangential-spring fix.** Runs before the fix (0d993af; CHANGELOG) grew the "
        "contacts' tangential history by the predicted slip velocity, a numerical tangential "
        "dashpot the papers' law does not have. At the papers' stiffness the study's seed-1 "
        "cases at Γ = 0.25 were run again on this round's host CPU from one packing (prepared "
        "by the pre-fix code, 5aa5f61, for seed 1), once by the fixed kernel "
        f"(`{SWEEPS['springfix']}`) and once by the pre-fix kernel "
        f"(`{REFERENCE_SWEEPS['springfix_prefix']}`, run from 5aa5f61). The packing is another "
        "realisation of seed 1 than the study's (numba compiles for the host; round-off "
        "differs), so the pre-fix kernel's two seed-1 runs differ by a realisation:"
    )
    rows: list[list[str]] = []
    oks: list[bool | None] = []
    realisation: list[str] = []
    for mode in MODES:
        seeds = select(main_cases(before), mode=mode, gamma=0.25)
        runs = [select(main_cases(group), mode=mode, gamma=0.25, seed=1)
                for group in (before, before_here, fix)]  # fmt: skip
        for key, spec, scale in (("relative", ".3g", 100.0), ("transmission", ".3f", 1.0)):
            old, here, new = (r[0].get(key) if r else None for r in runs)
            spread = seed_stats([c.get(key) for c in seeds])[1]
            diff = None if here is None or new is None else new - here
            moved = None if old is None or here is None else here - old
            ok = None if diff is None or spread is None else abs(diff) < spread
            oks.append(ok)
            label = "Δ⟨φ⟩/φ0 (%)" if key == "relative" else "transmission"
            if moved is not None and spread is not None and abs(moved) >= spread:
                realisation.append(f"{mode} {label}")
            rows.append(
                [mode, label, fmt(old, spec, scale), fmt(here, spec, scale),
                 fmt(new, spec, scale), fmt(diff, "+" + spec, scale),
                 fmt(moved, "+" + spec, scale), fmt(spread, spec, scale), _verdict_word(ok)]
            )  # fmt: skip
    header = ["mode", "number", "pre-fix, study's seed 1", "pre-fix, this host",
              "with the fix, this host", "fix effect (paired)", "realisation effect",
              "study's seed spread", "|fix effect| < spread"]  # fmt: skip
    overall = _all_of(oks)
    summary = "incomplete (runs missing)" if overall is None else _pass_word(overall)
    consequence = {
        True: "the pre-fix runs could stand beside the fixed ones.",
        False: "the fix moves a number beyond the seed spread, so the table at the papers' "
        "stiffness below uses only runs with the fix; the pre-fix runs are listed as "
        f"`{PRE_FIX}` in the per-case and cost tables.",
        None: "until it is known, the table at the papers' stiffness uses only runs with the fix.",
    }[overall]
    lines = [
        intro,
        "",
        *table(header, rows),
        "",
        f"**Verdict on the fix at the papers' stiffness, paired: {summary}**; " + consequence,
    ]
    if realisation:
        lines += [
            "",
            "A new realisation of the same seed moved "
            + ", ".join(realisation)
            + " by at least the spread of the study's three seeds: that spread understates "
            "how much one realisation can move these numbers, so they need more seeds than "
            "three before a verdict rests on them.",
        ]
    return lines + [
        "",
        "Of the softened study (1e-2), only its Γ = 0.25 cases are known to have been rerun "
        "with the fix (CHANGELOG); its kept entries do not record their revision.",
    ]


def _packing_text(c: CaseResult) -> str:
    grains, phi0 = c.get("n_grains"), c.get("phi0")
    return f"{fmt(grains, '.0f')} grains, φ0 {fmt(phi0, '.5f')}"


def paired_softening_lines(threshold: list[CaseResult], kn1: list[CaseResult]) -> list[str]:
    """1e-2 against the papers' stiffness seed by seed, where a seed's two runs start from
    one packing (report_tools.same_packing): the mean of the paired differences is then the
    softening's effect and their spread its uncertainty; the effect counts as below the
    seed spread when |mean paired difference| < the seed spread at 1e-2 (the softened
    study's own scatter). A seed whose two runs start from two realisations is not paired."""
    rows: list[list[str]] = []
    verdicts: list[tuple[str, bool | None]] = []
    unpaired: dict[str, str] = {}
    for mode in MODES:
        for g in (0.10, 0.25):
            by_seed = [
                {c.settings.get("seed"): c for c in select(main_cases(group), mode=mode, gamma=g)}
                for group in (threshold, kn1)
            ]
            soft, full = by_seed
            shared = []
            for k in sorted(set(soft) & set(full), key=str):
                if not (soft[k].ok and full[k].ok):
                    continue
                if report_tools.same_packing(soft[k].metrics, full[k].metrics):
                    shared.append(k)
                else:
                    unpaired[f"{mode} Γ = {gamma_label(g)} seed {k}"] = (
                        f"{_packing_text(full[k])} against {_packing_text(soft[k])}"
                    )
            oks: list[bool | None] = []
            for key, spec, scale in (("relative", ".3g", 100.0), ("transmission", ".3f", 1.0)):
                pairs = [
                    (full[k].get(key), soft[k].get(key))
                    for k in shared
                    if full[k].get(key) is not None and soft[k].get(key) is not None
                ]
                spread = seed_stats([c.get(key) for c in soft.values()])[1]
                diff, diff_sd, n = seed_stats([b - a for a, b in pairs])
                ok = None if len(pairs) < 2 or spread is None else abs(diff) < spread
                oks.append(ok)
                rows.append(
                    [mode, gamma_label(g), "Δ⟨φ⟩/φ0 (%)" if key == "relative" else "transmission",
                     str(n),
                     fmt(seed_stats([a for a, _ in pairs])[0], spec, scale),
                     fmt(seed_stats([b for _, b in pairs])[0], spec, scale),
                     f"{fmt(diff, '+' + spec, scale)} ± {fmt(diff_sd, spec, scale, '—')}",
                     fmt(spread, spec, scale),
                     "needs ≥ 2 seeds" if ok is None and pairs else _verdict_word(ok)]
                )  # fmt: skip
            verdicts.append((f"{mode} Γ = {gamma_label(g)}", _all_of(oks)))
    header = ["mode", "Γ", "number", "seeds paired", "softening 1 (mean)", "1e-2 (mean)",
              "1e-2 − 1, per seed (mean ± sd)", "seed spread at 1e-2",
              "|mean| < spread"]  # fmt: skip
    overall = _all_of([ok for _, ok in verdicts])
    summary = "incomplete (fewer than two paired seeds)" if overall is None else _pass_word(overall)
    parts = "; ".join(
        f"{label}: {'incomplete' if ok is None else _pass_word(ok)}" for label, ok in verdicts
    )
    lines = [
        "Over the seeds run at both stiffnesses (`configs/sweep_scene_a_threshold_kn1.yaml` "
        "against the study at 1e-2), paired where a seed's two runs start from one packing "
        "(the same `packing_fingerprint`; for files without one, the same grain count and φ0 "
        f"within {report_tools.SAME_PACKING_PHI0:g}):",
        "",
        *table(header, rows),
        "",
        f"**Verdict on softening 1e-2, seed-paired: {summary}** ({parts}).",
    ]
    if unpaired:
        lines += [
            "",
            f"Not paired, {len(unpaired)} seed(s): the two stiffnesses started from two "
            "realisations of the seed (the packing cache key names the seed, not the packing; "
            "another host's round-off prepares another one), so their difference holds a "
            "seed's change besides the softening's: "
            + "; ".join(f"{k} ({v})" for k, v in unpaired.items())
            + ".",
        ]
    return lines


def softening_section(threshold: list[CaseResult], stiffness: list[CaseResult]) -> list[str]:
    """The softening check: seed 1 at softening 1, 1e-1, 1e-2 (the study's) and 1e-3, and,
    for 1e-2 and 1e-1, whether the change from full stiffness stays below the seed spread
    (over seeds 1-3 at 1e-2, the only softening run with three seeds)."""
    rows: list[list[str]] = []
    verdicts: dict[str, list[tuple[str, bool | None]]] = {"1e-2": [], "1e-1": []}
    apart: list[str] = []  # comparisons whose two runs started from two packings
    for mode in MODES:
        for g in (0.10, 0.25):
            seeds = select(main_cases(threshold), mode=mode, gamma=g)
            mid = select(seeds, seed=1)
            full = select(stiffness, mode=mode, gamma=g, softening=1.0)
            tenth = select(stiffness, mode=mode, gamma=g, softening=1.0e-1)
            soft = select(stiffness, mode=mode, gamma=g, softening=1.0e-3)
            passes: dict[str, list[bool | None]] = {"1e-2": [], "1e-1": []}
            for level, runs in (("1e-2", mid), ("1e-1", tenth)):
                if full and runs and full[0].ok and runs[0].ok:
                    if not report_tools.same_packing(full[0].metrics, runs[0].metrics):
                        apart.append(
                            f"{mode} Γ = {gamma_label(g)}, softening 1 ({_packing_text(full[0])}) "
                            f"against {level} ({_packing_text(runs[0])})"
                        )
            for key, spec, scale in (("relative", ".3g", 100.0), ("transmission", ".3f", 1.0)):
                a, t, b, c = (
                    runs[0].get(key) if runs else None for runs in (full, tenth, mid, soft)
                )
                spread = seed_stats([x.get(key) for x in seeds])[1]
                cells = []
                for level, v in (("1e-2", b), ("1e-1", t)):
                    diff = None if a is None or v is None else abs(v - a)
                    ok = None if diff is None or spread is None else diff < spread
                    passes[level].append(ok)
                    cells.append((diff, ok))
                rows.append(
                    [mode, gamma_label(g), "Δ⟨φ⟩/φ0 (%)" if key == "relative" else "transmission"]
                    + [fmt(v, spec, scale) for v in (a, t, b, c)]
                    + [fmt(spread, spec, scale)]
                    + [f"{fmt(d, spec, scale)} ({_verdict_word(ok)})" for d, ok in cells]
                )
            for level, p in passes.items():
                verdicts[level].append((f"{mode} Γ = {gamma_label(g)}", _all_of(p)))
    header = ["mode", "Γ", "number", "softening 1", "1e-1", "1e-2 (seed 1)", "1e-3"]
    header += ["seed spread at 1e-2", "|1e-2 − 1| < spread", "|1e-1 − 1| < spread"]
    lines = [*table(header, rows)]
    for level, cells in verdicts.items():
        overall = _all_of([ok for _, ok in cells])
        summary = "incomplete (some runs missing)" if overall is None else _pass_word(overall)
        parts = "; ".join(f"{label}: {_pass_word(ok)}" for label, ok in cells)
        lines += ["", f"**Verdict on softening {level}: {summary}** ({parts})."]
    if apart:
        lines += [
            "",
            "Not one packing, so these comparisons hold a seed's change besides the "
            "softening's (report_tools.same_packing; a realisation alone moves a number by "
            "about the seed spread, so a failure there is not shown to be the softening's): "
            + "; ".join(apart)
            + ".",
        ]
    return lines


RATE_ROWS = (
    ("Γ = 0.20, A = 0.431 mm, κ0 = 6.1e-11 m²", {"gamma": 0.2, "amplitude": 4.31e-4}, False),
    ("Γ = 0.25, A = 0.431 mm, κ0 = 6.1e-11 m²", {"gamma": 0.25, "amplitude": 4.31e-4}, False),
    ("Γ = 0.25, A = 4.31 mm, κ0 = 6.1e-11 m²", {"gamma": 0.25, "amplitude": 4.31e-3}, False),
    ("Γ = 0.25, A = 0.431 mm, κ0 = 3.1e-12 m²", {"gamma": 0.25, "amplitude": 4.31e-4}, True),
)


def _same_within_spread(a: tuple, b: tuple) -> str:
    if a[0] is None or b[0] is None:
        return NOT_RUN
    ratio = a[0] / b[0] if b[0] else math.nan
    if a[1] is None or b[1] is None:
        return f"ratio {ratio:.3g} (spread needs ≥ 2 seeds each)"
    combined = math.hypot(a[1], b[1])
    same = abs(a[0] - b[0]) <= 2 * combined
    text = f"ratio {ratio:.3g}; |difference| {'≤' if same else '>'} 2 × combined seed spread: "
    if same and min(abs(a[0]) - 2 * a[1], abs(b[0]) - 2 * b[1]) <= 0:
        # a rate within two spreads of zero would pass against any rate of that spread
        return text + "inconclusive (a rate within 2 seed spreads of zero; more seeds needed)"
    return text + ("independent ✓" if same else "differs ✗")


def rate_section(threshold: list[CaseResult]) -> list[str]:
    dpp = select(threshold, mode="dpp")
    stats, rows = [], []
    for label, match, low in RATE_ROWS:
        group = [c for c in select(dpp, **match) if _low_kappa(c) == low]
        rate = seed_stats([c.get("rate") for c in group])
        stats.append(rate)
        fits = sum(c.metrics.get("rate_method") == "two-segment fit" for c in group if c.ok)
        ran = sum(c.ok for c in group)
        rows.append(
            [
                label,
                group_stats(group, "rate", ".3g", 1e6),
                group_stats(group, "rate_ratio", ".3g"),
                group_stats(group, "u_terminal", ".3g", 1e6),
                group_stats(group, "p_mid", ".3g"),
                group_stats(group, "settlement", ".3g", 1e6),
                f"{fits} of {ran}" if ran else NOT_RUN,
            ]
        )
    header = ["dpp case", "initial rate (µm/s)", "rate / u_terminal", "u_terminal (µm/s)"]
    header += ["max P'/σ0 at mid-depth", "settlement, last 0.25 s (µm)", "with a break t_e"]
    kappa = ""
    if stats[1][0] is not None and stats[3][0] is not None and stats[3][0] > 0:
        ratio = stats[1][0] / stats[3][0]
        rises = ratio > 1 and (stats[1][1] is None or stats[1][0] - 2 * stats[1][1] > stats[3][0])
        kappa = f"rate(6.1e-11)/rate(3.1e-12) = {ratio:.3g} (κ0 ratio 19.7; u_szC ∝ κ0): " + (
            "rises with κ0 ✓" if rises else "does not rise beyond the spread ✗"
        )
    else:
        kappa = NOT_RUN
    return [
        *table(header, rows),
        "",
        f"- Independent of Γ (0.20 against 0.25): {_same_within_spread(stats[0], stats[1])}.",
        f"- Independent of A (4.31 mm against 0.431 mm): "
        f"{_same_within_spread(stats[2], stats[1])}.",
        f"- Rising with κ0: {kappa}.",
    ]


COLUMN_GAMMAS = (0.125, 0.15, 0.20, 0.25)
COLUMN_KEYS = ("column_ratio", "rate_ratio", "column_ratio", "p_mid")  # hpp, hpp, dpp, dpp


def _column_row(label: str, phi0: str, hpp: list, dpp: list) -> list[str]:
    keys = zip(COLUMN_KEYS, (hpp, hpp, dpp, dpp), strict=True)
    return [label, phi0, *(group_stats(group, key, ".2f") for key, group in keys)]


SINGLE_RUN_MARGIN = 0.25  # without seed spreads, a difference counts beyond 25%


def _limited_by(hpp: tuple, dpp: tuple) -> str | None:
    """What limits the dpp compaction: the packing (dpp within 2 × the combined seed spread
    of hpp; for single runs, within SINGLE_RUN_MARGIN of it), the drainage (hpp faster) or
    neither (the pore pressure speeds it up); None without numbers."""
    if hpp[0] is None or dpp[0] is None:
        return None
    if hpp[1] is None or dpp[1] is None:
        margin = SINGLE_RUN_MARGIN * max(abs(hpp[0]), abs(dpp[0]))
    else:
        margin = 2 * math.hypot(hpp[1], dpp[1])
    if hpp[0] - dpp[0] > margin:
        return "drainage"
    if dpp[0] - hpp[0] > margin:
        return "pore pressure"
    return "packing"


def column_section(threshold: list[CaseResult], reserve: list[CaseResult]) -> list[str]:
    """The column's compaction rate over u_szC, hpp beside dpp: what limits it? `reserve`
    adds the looser packing's rows (none when empty)."""
    main = main_cases(threshold)
    rows = []
    for g in COLUMN_GAMMAS:
        hpp, dpp = select(main, mode="hpp", gamma=g), select(main, mode="dpp", gamma=g)
        rows.append(_column_row(gamma_label(g), "0.434 (seeds 1–3)", hpp, dpp))
    small = [c for c in reserve if c.settings.get("amplitude") == 4.31e-4]
    for g in (0.10, 0.25) if small else ():
        hpp, dpp = select(small, mode="hpp", gamma=g), select(small, mode="dpp", gamma=g)
        phi0 = seed_stats([c.get("phi0") for c in hpp + dpp])[0]
        rows.append(_column_row(gamma_label(g), f"{fmt(phi0, '.3f')} (seed 1)", hpp, dpp))
    header = ["Γ", "φ0", "hpp column rate / u_szC", "hpp initial rate / u_szC",
              "dpp column rate / u_szC", "dpp max P'/σ0 mid"]  # fmt: skip
    lines = [*table(header, rows), ""]

    def stats(cases: list, mode: str, key: str, gamma: float = 0.25) -> tuple:
        return seed_stats([c.get(key) for c in select(cases, mode=mode, gamma=gamma)])

    dense_h, dense_d = stats(main, "hpp", "column_ratio"), stats(main, "dpp", "column_ratio")
    dense_p = stats(main, "dpp", "p_mid")
    dense = _limited_by(dense_h, dense_d)
    says = {
        "packing": "the dpp compaction is limited by the packing, not by the drainage: it "
        "compacts as it does with no pore pressure at all",
        "drainage": "the dpp compaction is limited by the drainage: the packing alone "
        "compacts faster than the fluid lets it",
        "pore pressure": "the pore pressure speeds the compaction beyond the packing's own",
    }
    if dense is not None:
        seeds = dense_h[1] is not None and dense_d[1] is not None
        rule = "2 × the combined seed spread" if seeds else f"{SINGLE_RUN_MARGIN:.0%}"
        same = "yes" if dense == "packing" else "no"
        carry = (
            f" The dpp layers carry P'/σ0 {dense_p[0]:.2f} at mid-depth."
            if dense_p[0] is not None
            else ""
        )
        lines.append(
            f"- Γ = 0.25, φ0 = 0.434: dpp {dense_d[0]:.2f}, hpp {dense_h[0]:.2f} u_szC "
            f"(the same within {rule}: {same}): {says[dense]}.{carry}"
        )
    for g in (0.10, 0.25):
        loose_h = stats(small, "hpp", "column_ratio", g)
        loose_d = stats(small, "dpp", "column_ratio", g)
        loose_p = stats(small, "dpp", "p_mid", g)[0]
        loose = _limited_by(loose_h, loose_d)
        if loose is not None and loose_p is not None:
            lines.append(
                f"- Γ = {gamma_label(g)}, the looser packing: hpp {loose_h[0]:.2f}, dpp "
                f"{loose_d[0]:.2f} u_szC (single runs, compared within "
                f"{SINGLE_RUN_MARGIN:.0%}): {says[loose]}; P'/σ0 reaches {loose_p:.2f}."
            )
    bound = drained_bound(threshold)
    have = stats(main, "hpp", "relative")[0]
    dpp_rel = stats(main, "dpp", "relative")[0]
    if bound and have is not None and dpp_rel is not None:
        lines.append(
            "- A layer that liquefies settles at u_szC and so compacts by "
            f"{_bound_text(bound)} of φ0 in the 3 s (the bound under the Γ threshold table), "
            'below the papers\' 1% line for "compacts"; here, at Γ = 0.25, hpp compacts by '
            f"{100 * have:.2f}% ({have / min(bound):.2f} of the bound) and dpp by "
            f"{100 * dpp_rel:.2f}% ({dpp_rel / min(bound):.2f})."
        )
    return lines


PROFILE_HEIGHTS = (0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25)  # sub-layer centres (m)
SLIP_TRANSMISSION = 0.9  # the lowest sub-layer at least this: the layer does not slip


def profile_section(stiffness: list[CaseResult]) -> list[str]:
    """Transmission sub-layer by sub-layer in the full-stiffness seed-1 runs: slip on the
    wall or yielding inside the layer?"""
    runs = [c for c in select(stiffness, softening=1.0) if c.ok]
    if not runs:
        return [f"The seed-1 runs at Γ = 0.10 and 0.25 of `{SWEEPS['threshold_kn1']}`: {NOT_RUN}."]
    rows, lowest = [], {}
    for c in sorted(runs, key=lambda c: (c.settings.get("mode"), c.settings.get("gamma"))):
        z, prof = c.series["z"], c.series["transmission_profile"]
        cells = []
        for h in PROFILE_HEIGHTS:
            k = int(np.argmin(np.abs(z - h)))
            ok = abs(z[k] - h) < 1e-6 and np.isfinite(prof[k])
            cells.append(f"{prof[k]:.3f}" if ok else NOT_APPLICABLE)
        first = prof[np.isfinite(prof)]
        lowest[c.id] = float(first[0]) if first.size else None
        rows.append([c.id, str(c.settings.get("mode")), gamma_label(c.settings["gamma"]), *cells])
    header = ["case", "mode", "Γ", *(f"z = {h:g} m" for h in PROFILE_HEIGHTS)]
    lines = [*table(header, rows), ""]
    strong = [c for c in runs if (c.settings.get("gamma") or 0) >= 0.2]
    if strong and all(lowest.get(c.id) is not None for c in strong):
        low = [lowest[c.id] for c in strong]
        no_slip = all(v >= SLIP_TRANSMISSION for v in low)
        lines.append(
            f"- At Γ = 0.25 the lowest sub-layer moves with the wall ({min(low):.2f}–"
            f"{max(low):.2f} of its oscillation): "
            + (
                "the layer does not slip on the wall, and the shaking is lost inside the "
                "layer, where it yields; a rougher wall could not pass more of it into the "
                "layer."
                if no_slip
                else f"below {SLIP_TRANSMISSION} in some run: part of the loss is slip on the wall."
            )
        )
    return lines


def reserve_section(cases: list[CaseResult]) -> list[str]:
    """The looser packing's cases beside the paper's state at their Γ."""
    rows = []
    for c in cases:
        st = c.settings
        g = st.get("gamma")
        paper = expected(g) if g is not None else None
        dpp = st.get("mode") == "dpp"
        if paper == "compacts" and dpp:
            paper_text = "compacts, liquefies (P'/σ0 ≈ 1)"
        else:
            paper_text = {"rigid": "rigid, transmission ≈ 1", "compacts": "compacts"}.get(
                paper or "", "—"
            )
        head = [c.id, str(st.get("mode")), fmt(g, "g"), fmt(st.get("amplitude"), ".3g", 1e3),
                fmt(st.get("duration"), "g"), fmt(st.get("softening"), "g")]  # fmt: skip
        if not c.ok:
            rows.append(head + [c.status, "", "", "", "", paper_text, ""])
            continue
        classification = c.classification
        if classification is None:
            classification = f"analysis failed ({(c.analysis_error or '')[:60]})"
        elif c.kept:
            classification += f" ({KEPT})"
        measured = state(c.get("relative"))
        p_mid = c.get("p_mid")
        transmission = c.get("transmission")
        mark = verdict(measured, paper)
        if paper == "compacts" and dpp and p_mid is not None:
            mark += " / " + ("liquefied ✓" if p_mid >= 0.9 else "not liquefied ✗")
        if paper == "rigid" and measured == "rigid":
            # rigid translation also means the shear passes and, in dpp, no pore pressure
            why = []
            if transmission is not None and transmission < RIGID_TRANSMISSION:
                why.append(f"transmission {transmission:.2f}")
            if dpp and p_mid is not None and p_mid >= RIGID_PRESSURE:
                why.append(f"P'/σ0 {p_mid:.2f}")
            if why:
                mark = f"yields ✗ ({', '.join(why)})"
        na = NOT_APPLICABLE
        rows.append(
            head
            + [
                fmt(c.get("phi0"), ".4f", empty=na),
                fmt(c.get("relative"), ".3g", 100, empty=na),
                fmt(c.get("transmission"), ".3f", empty=na),
                fmt(p_mid, ".3g", empty=na) if dpp else na,
                classification,
                paper_text,
                mark,
            ]
        )
    header = ["case", "mode", "Γ", "A (mm)", "shaken (s)", "softening", "φ0",
              "Δ⟨φ⟩/φ0 (%)", "transmission", "max P'/σ0 mid", "classification",
              "paper", "verdict"]  # fmt: skip
    return table(header, rows)


def front_section(front: list[CaseResult], ds: Any, out_dir: Path) -> list[str]:
    """Maps, drained relation, front velocity and Δφ of the 10 s dpp run (its figures too)."""
    case = next((c for c in front if c.id == FRONT_CASE), None)
    if case is not None and case.kept:
        return [
            f"The front run `{FRONT_CASE}`: its result file is not here (its numbers in the "
            f"tables are its kept entry in `{KEPT_JSON}`); the maps, the drained relation and "
            "the front's numbers need the file: rerun the reserve sweep."
        ]
    if case is None or not case.ok or ds is None:
        status = case.status if case is not None else NOT_RUN
        return [f"The front run `{FRONT_CASE}`: **{status}** (no maps)."]
    if case.analysis is None:
        return [f"The front run `{case.id}`: **analysis failed** ({case.analysis_error})."]
    analysis = case.analysis
    s = analysis.summary
    rec = analysis.record
    t0, t1 = report_tools.shaking_span(ds)
    viscosity = float(rec.config.get("fluid", {}).get("viscosity", 1e-3))
    kappa0 = float(ds.attrs["kappa0"])
    darcy = kappa0 / viscosity * ds["pressure_gradient"].transpose("time", "z").values
    rel = study.drained_relation(rec.time, rec.z, rec.surface_height, rec.u_sz, darcy, t0 + 0.5, t1)
    grid = None
    if "drained_velocity" in ds.variables:
        grid = study.drained_relation(
            rec.time,
            rec.z,
            rec.surface_height,
            rec.u_sz,
            ds["drained_velocity"].transpose("time", "z").values,
            t0 + 0.5,
            t1,
        )
    fig, axes = _figure(2, 3.6)
    settling_map(analysis, axes[0])
    pressure_ratio_map(analysis, axes[1])
    _save(fig, out_dir / FIGURES[2])
    fig, axes = _figure(1, 4.5, width=5.5)
    ax = axes[0]
    ax.plot(1e3 * rel.predicted, 1e3 * rel.measured, ".", ms=1.5, alpha=0.3, rasterized=True)
    lim = 1e3 * float(np.nanmax(np.abs(np.concatenate([rel.predicted, rel.measured]))))
    ax.plot([-lim, lim], [-lim, lim], "k--", lw=1, label="slope 1")
    if rel.slope is not None:
        ax.plot([-lim, lim], [-lim * rel.slope, lim * rel.slope], "r-", lw=1,
                label=f"fit, slope {rel.slope:.3f}")  # fmt: skip
    ax.set_xlabel(r"$(\kappa_0/\eta)\,\partial P'/\partial z$ (mm/s, 0.3 s running mean)")
    ax.set_ylabel(r"$u_{sz}$ (mm/s, 0.3 s running mean)")
    ax.set_title("drained relation, every interior sub-layer and sample")
    ax.legend(fontsize="small")
    _save(fig, out_dir / FIGURES[3])
    ratio = s.get("front_velocity_ratio")
    lo, hi = FRONT_RATIO
    ratio_ok = None if ratio is None else lo <= ratio <= hi
    dphi, balance = s.get("delta_phi"), s.get("delta_phi_balance")
    b_ratio = s.get("delta_phi_balance_ratio")
    b_ok = None if b_ratio is None else abs(b_ratio - 1) <= BALANCE_TOLERANCE
    slope_ok = None if rel.slope is None else abs(rel.slope - 1) <= DRAINED_TOLERANCE

    def mark(ok: bool | None) -> str:
        return "✗ (not measured)" if ok is None else ("✓" if ok else "✗")

    def cell(value: float | None, spec: str, scale: float = 1.0) -> str:
        return fmt(value, spec, scale, empty="none (no front)")

    err = s.get("delta_phi_error")
    grid_slope = grid.slope if grid is not None else None
    t_i, t_f = cell(s.get("t_i"), ".3g"), cell(s.get("t_f"), ".3g")
    rows = [
        ["front velocity (mm/s)", cell(s.get("front_velocity"), ".3g", 1e3), "", ""],
        ["front velocity theory (1 − φ0)/(φ0 − φc) u_szC (mm/s)",
         cell(s.get("front_velocity_theory"), ".3g", 1e3), "", ""],
        ["front_velocity / front_velocity_theory", cell(ratio, ".3g"), "≈ 1 (0.8–1.25)",
         mark(ratio_ok)],
        ["Δφ = φ0 − φc across the front", cell(dphi, ".3g")
         + ("" if err is None else f" ± {err:.2g}"), f"{PAPER_DELTA_PHI} ± 25% (0.434 → 0.429)",
         mark(None if dphi is None else abs(dphi / PAPER_DELTA_PHI - 1) <= BALANCE_TOLERANCE)],
        ["Δφ_balance = (1 − φ0) s / rise over [t_i, t_f]", cell(balance, ".3g"), "", ""],
        ["Δφ / Δφ_balance", cell(b_ratio, ".3g"), "1 ± 0.25", mark(b_ok)],
        ["drained-relation slope u_sz against (κ0/η) ∂P'/∂z", cell(rel.slope, ".3f"), "≈ 1",
         mark(slope_ok)],
        ["same against the grid's <κ ∂P'/∂z>/η (`drained_velocity`)", cell(grid_slope, ".3f"),
         "≈ 1", ""],
        ["t_i, t_f (s)", f"{t_i}, {t_f}", "", ""],
        ["max P'/σ0 at mid-depth", cell(case.get("p_mid"), ".3g"), "≈ 1 (liquefied)", ""],
        ["classification (docs/analysis.md)", str(s.get("classification")), "liquefied", ""],
    ]  # fmt: skip
    return [
        f"From `{_rel(case.path)}` (`liqsim analyze`'s numbers, computed in memory; the file "
        "is not modified).",
        "",
        *table(["quantity", "liqsim", "paper / target", "verdict"], rows),
        "",
        f"![settling velocity and pressure ratio with the front]({FIGURES[2]})",
        "",
        f"![drained relation]({FIGURES[3]})",
        "",
        f"Drained relation: {rel.predicted.size} (sub-layer, sample) points, sub-layers above "
        "the lowest one with their top below the surface, from 0.5 s after the shaking starts "
        "to its end, both fields 0.3 s running means (docs/physics.md §4: u_sz = (κ0/η) ∂P'/∂z "
        "with no net flux).",
    ]


# --- figures ----------------------------------------------------------------------------------


_figure = report_tools.figure


def _save(fig: Figure, path: Path) -> None:
    fig.savefig(path, dpi=90)


SOFTENED_ALPHA = 0.55  # the softened study's dashed series, drawn beside the full-stiffness one


def threshold_figure(thr: list[CaseResult], kn1: list[CaseResult], path: Path) -> bool:
    """Δ⟨φ⟩/φ0 and the transmission ratio against Γ, both modes, at the papers' stiffness
    (solid) and at the study's softening (dashed); False when neither study ran."""
    studies = [  # label suffix, cases, line style, Γ offset (so that error bars do not hide)
        ("softening 1", main_cases(kn1), "-", 0.0),
        ("softening 1e-2", main_cases(thr), "--", 0.002),
    ]
    studies = [s for s in studies if any(c.ok for c in s[1])]
    if not studies:
        return False
    fig, axes = _figure(1, 4.0, width=10.0, ncols=2)
    for suffix, base, ls, shift in studies:
        for mode, color in zip(MODES, ("tab:blue", "tab:red"), strict=True):
            for ax, key, scale in ((axes[0], "relative", 100.0), (axes[1], "transmission", 1.0)):
                pts = []
                for g in GAMMAS:
                    m, sd, n = seed_stats([c.get(key) for c in select(base, mode=mode, gamma=g)])
                    if m is not None:
                        pts.append((g + shift, scale * m, scale * (sd or 0.0)))
                if pts:
                    g, m, sd = np.array(pts).T
                    alpha = 1.0 if ls == "-" else SOFTENED_ALPHA
                    ax.errorbar(g, m, yerr=sd, marker="o", ms=4, capsize=3, color=color, ls=ls,
                                alpha=alpha, label=f"{mode}, {suffix}")  # fmt: skip
    axes[0].axhline(100 * RIGID, color="k", ls=":", lw=0.8, label="rigid below 1%")
    axes[0].set_yscale("symlog", linthresh=0.01)
    axes[0].set_ylabel(r"$\Delta\langle\phi\rangle/\phi_0$ after 3 s (%)")
    axes[1].axhline(1.0, color="k", ls=":", lw=0.8)
    axes[1].set_ylim(bottom=0.0)
    axes[1].set_ylabel("transmission: rms $u_{sx}$ top / wall (last 1 s)")
    for ax in axes:
        ax.axvspan(0.055, 0.10, color="0.9", zorder=0)
        ax.set_xlabel(r"$\Gamma = A\omega^2/g$ (softened study shifted +0.002)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small")
    axes[0].set_title("relative compaction (grey: the paper's rigid range)")
    axes[1].set_title("shear transmission (error bars: seed spread)")
    _save(fig, path)
    return True


def rate_figure(thr: list[CaseResult], kn1: list[CaseResult], path: Path) -> bool:
    """dpp: initial rate / u_szC and mid-depth P'/σ0 against Γ, at the papers' stiffness
    (solid) and the softened study's main series (dashed); False when no dpp case ran."""
    dpp = [c for c in select(kn1, mode="dpp") if c.ok]
    soft = [c for c in select(thr, mode="dpp") if c.ok]
    if not dpp and not soft:
        return False
    large = [c for c in dpp if c.settings.get("amplitude") == 4.31e-3]
    series = (  # label, cases, colour, marker, Γ offset (so that points at one Γ do not hide),
        # line style
        ("A = 0.431 mm, κ0 = 6.1e-11 m²", main_cases(dpp), "tab:red", "o", 0.0, "-"),
        ("A = 4.31 mm (Γ shifted −0.003)", large, "k", "s", -0.003, "-"),
        ("κ0 = 3.1e-12 m² (Γ shifted +0.003)", [c for c in dpp if _low_kappa(c)], "tab:blue",
         "^", 0.003, "-"),
        ("A = 0.431 mm, softening 1e-2 (Γ shifted +0.006)", main_cases(soft), "tab:red", "o",
         0.006, "--"),
    )  # fmt: skip
    fig, axes = _figure(1, 4.0, width=10.0, ncols=2)
    for ax, key in zip(axes, ("rate_ratio", "p_mid"), strict=True):
        for label, group, color, marker, shift, style in series:
            pts = []
            for g in sorted({c.settings["gamma"] for c in group}):
                m, sd, _ = seed_stats([c.get(key) for c in select(group, gamma=g)])
                if m is not None:
                    pts.append((g + shift, m, sd or 0.0))
            if pts:
                g, m, sd = np.array(pts).T
                ax.errorbar(g, m, yerr=sd, marker=marker, ms=5, capsize=3, color=color,
                            ls=style if len(pts) > 1 else "none", label=label,
                            alpha=1.0 if style == "-" else SOFTENED_ALPHA)  # fmt: skip
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_xlabel(r"$\Gamma = A\omega^2/g$")
        ax.set_xlim(GAMMAS[0] - 0.01, GAMMAS[-1] + 0.01)
        low, high = ax.get_ylim()
        ax.set_ylim(min(0.0, low), max(1.2, high))
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    axes[0].set_ylabel("initial settlement rate / $u_{szC}$")
    axes[0].set_title("dpp initial compaction rate (error bars: seed spread)")
    axes[1].set_ylabel(r"max $P'/\sigma_0$ at mid-depth")
    axes[1].set_title("dpp pore pressure at mid-depth")
    _save(fig, path)
    return True


def compaction_figure(thr: list[CaseResult], kn1: list[CaseResult], path: Path) -> bool:
    """Δ⟨φ⟩(t)/φ0 per Γ, mean over the seeds, one panel per mode, at the papers' stiffness
    (solid) and at the study's softening (dashed); False when neither study ran."""
    studies = [  # cases, line style
        ([c for c in main_cases(kn1) if c.ok], "-"),
        ([c for c in main_cases(thr) if c.ok], "--"),
    ]
    studies = [s for s in studies if s[0]]
    if not studies:
        return False
    fig, axes = _figure(1, 4.0, width=10.0, ncols=2)
    colors = dict(zip(GAMMAS, ("0.6", "tab:purple", "tab:blue", "tab:cyan", "tab:green",
                               "tab:orange", "tab:red"), strict=True))  # fmt: skip
    for ax, mode in zip(axes, MODES, strict=True):
        for base, ls in studies:
            for g in GAMMAS:
                group = select(base, mode=mode, gamma=g)
                if not group:
                    continue
                t = group[0].series["time"]
                curves = [np.interp(t, c.series["time"], c.series["relative"]) for c in group]
                # the legend names each Γ once, from the first study drawn, with its seed count
                label = None
                if base is studies[0][0]:
                    n = len(group)
                    label = f"Γ = {gamma_label(g)} ({n} seed{'s' if n > 1 else ''})"
                ax.plot(t, 100 * np.mean(curves, axis=0), color=colors[g], ls=ls, label=label,
                        alpha=1.0 if ls == "-" else SOFTENED_ALPHA)  # fmt: skip
        done = [c for base, _ in studies for c in base
                if c.settings.get("mode") == mode and c.get("h0") is not None]  # fmt: skip
        if mode == "dpp" and done:  # settling at u_szC from the start: the drained bound
            c = done[0]
            t = c.series["time"]
            s = c.get("u_terminal") * t
            bound = (1 - c.get("mean_phi0")) * s / (c.get("h0") - s) / c.get("phi0")
            ax.plot(t, 100 * bound, color="k", ls=":", lw=1.0, label="settling at $u_{szC}$")
        ax.axhline(100 * RIGID, color="k", ls="-.", lw=0.8, label="1% (rigid below)")
        ax.set_xlabel("time since the shaking started (s)")
        ax.set_ylabel(r"$\Delta\langle\phi\rangle/\phi_0$ (%)")
        ax.set_title(f"{mode}: compaction, mean over seeds\n(solid: softening 1, dashed: 1e-2)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small")
    _save(fig, path)
    return True


# --- costs and the whole report ---------------------------------------------------------------


_rel = report_tools.rel


def kept_lines(groups: dict[str, list[CaseResult]]) -> list[str]:
    """Which cases stand on their kept entry instead of a result file."""
    kept = [_key(c) for cases in groups.values() for c in cases if c.kept]
    if not kept:
        return []
    return [
        "",
        f"**Kept cases** ({len(kept)}; marked in the per-case table): their result files are "
        f"not under this build's runs folder, so their numbers and curves are their entries "
        f"in `{KEPT_JSON}` beside this report, written when the files were measured (the "
        f"curves thinned to {KEPT_POINTS} samples, those written before 2026-12-24 to 301: "
        "the 10 s section reads its numbers from the curves, so from an entry of a thinned "
        "10 s curve they can differ in their last digit from the file's). "
        "`liqsim sweep --resume` runs such a case "
        f"again (its file is missing), and the new file then replaces the entry: "
        f"{', '.join(kept)}.",
    ]


def per_case_section(groups: dict[str, list[CaseResult]]) -> list[str]:
    rows = []
    for name, cases in groups.items():
        for c in cases:
            if not c.ok:
                rows.append([name, c.id, c.status] + [""] * 7)
                continue
            dpp = c.settings.get("mode") == "dpp"
            na = NOT_APPLICABLE
            rows.append(
                [
                    name,
                    f"{c.id} ({KEPT})" if c.kept else c.id,
                    fmt(c.get("phi0"), ".4f", empty=na),
                    fmt(c.get("settlement"), ".3g", 1e3, empty=na),
                    fmt(c.get("relative"), ".3g", 100, empty=na),
                    fmt(c.get("relative_field"), ".3g", 100, empty=na),
                    fmt(c.get("transmission"), ".3f", empty=na),
                    fmt(c.get("rate_ratio"), ".3g", empty=na) if dpp else na,
                    fmt(c.get("p_mid"), ".3g", empty=na),
                    (
                        f"{fmt(c.get('t_from'), '.2f', empty=na)}–"
                        f"{fmt(c.get('t_e'), '.2f', empty='end (no break)')}"
                        if dpp
                        else na
                    ),
                ]
            )
    header = ["sweep", "case", "φ0", "settlement (mm)", "Δ⟨φ⟩/φ0 (%)", "field Δφ/φ0 (%)"]
    header += ["transmission", "rate / u_terminal", "max P'/σ0 mid", "rate fitted over (s)"]
    return table(header, rows)


def cost_section(groups: dict[str, list[CaseResult]]) -> tuple[list[str], dict[str, float]]:
    rows, totals = [], {"wall": 0.0, "grain_steps": 0.0, "done": 0, "all": 0}
    for name, cases in groups.items():
        for c in cases:
            s = c.settings
            totals["all"] += 1
            differs = c.metrics.get("differs") if c.ok else None
            setting = [
                name,
                c.id + (f" (file differs from the sweep in {differs})" if differs else ""),
                f"`{_rel(c.path)}`",
                str(s.get("mode")),
                fmt(s.get("gamma"), "g"),
                fmt(s.get("amplitude"), ".3g", 1e3),
                fmt(s.get("frequency"), ".4g"),
                fmt(s.get("kappa0"), ".2g"),
                fmt(s.get("softening"), "g"),
                str(s.get("seed")),
            ]
            if not c.ok:
                rows.append(setting + [c.status] + [""] * 6)
                continue
            totals["done"] += 1
            totals["wall"] += c.get("wall_seconds") or 0.0
            totals["grain_steps"] += c.get("grain_steps") or 0.0
            wall = c.get("wall_seconds")
            speed = None if not wall else (c.get("grain_steps") or 0.0) / wall
            rows.append(
                setting
                + [
                    fmt(c.get("simulated"), ".3g", empty=NOT_APPLICABLE),
                    fmt(c.get("n_grains"), ".0f", empty=NOT_APPLICABLE),
                    fmt(c.get("grain_steps"), ".3g", empty=NOT_APPLICABLE),
                    fmt(c.get("threads"), ".0f", empty=NOT_APPLICABLE),
                    fmt(wall, ".0f", empty=NOT_APPLICABLE),
                    fmt(speed, ".3g", empty=NOT_APPLICABLE),
                    revision_of(c),
                ]
            )
    header = ["sweep", "case", "result file", "mode", "Γ", "A (mm)", "f (Hz)", "κ0 (m²)"]
    header += ["softening", "seed", "simulated (s)", "grains", "grain-steps", "threads"]
    header += ["wall (s)", "grain-steps/s", "source revision"]
    return table(header, rows), totals


def settings_lines(cases: list[CaseResult]) -> list[str]:
    """What the threshold runs present were run with, read from their files."""
    done = [c for c in cases if c.ok]
    if not done:
        return ["Settings: no threshold result yet (configs/scene_a_threshold.yaml)."]

    def values(key: str, spec: str, scale: float = 1.0) -> str:
        found = sorted({c.metrics[key] if key in c.metrics else c.settings[key] for c in done})
        return ", ".join(format(scale * v, spec) for v in found)

    phi = [c.get("phi0") for c in done if c.get("phi0") is not None]
    return [
        f"Settings of the {len(done)} threshold runs present (from their files; base "
        "configs/scene_a_threshold.yaml, docs/physics.md §5): layer "
        f"{values('width', '.3g')} m wide, {values('height', '.3g')} m high, "
        f"{values('n_grains', '.0f')} grains, interior φ0 {min(phi):.4f}–{max(phi):.4f}; "
        f"X = A sin ωt for {values('duration', '.3g')} s with A = "
        f"{values('amplitude', '.3g', 1e3)} mm; κ0 = {values('kappa0', '.2g')} m²; contact "
        f"softening {values('softening', 'g')} (time step {values('dt', '.3g')} s).",
    ]


def build_report(runs_dir: Path, out_dir: Path, command: str) -> Path:
    """Measure every case under `runs_dir` and write `out_dir`/scene_a.md and its figures.

    Missing or incomplete result files show as "not run"; nothing is required to exist.
    """
    started = time.perf_counter()
    out_dir.mkdir(parents=True, exist_ok=True)
    for name in FIGURES:  # figures of results that are gone must not linger
        (out_dir / name).unlink(missing_ok=True)
    kept = read_kept(out_dir / KEPT_JSON)
    groups, front_ds = collect(runs_dir, kept)
    groups[PRE_FIX] = pre_fix_group(kept)
    write_kept(groups, out_dir / KEPT_JSON)
    thr, kn1 = groups["threshold"], groups["threshold_kn1"]
    stiff = groups["stiffness"] + check_runs_at_full_stiffness(kn1)
    has_thr = threshold_figure(thr, kn1, out_dir / FIGURES[0])
    has_comp = compaction_figure(thr, kn1, out_dir / FIGURES[1])
    has_rate = rate_figure(thr, kn1, out_dir / FIGURES[4])
    has_long = scene_a_long.long_figure(groups["long"], kn1, RIGID, out_dir / FIGURES[5])
    front = front_section(groups["reserve"], front_ds, out_dir)
    costs, totals = cost_section(groups)
    when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    lines = [
        "# Scene A reproduction (Ben-Zeev et al. 2020)",
        "",
        f"Generated by `{command}` on {when} with liqsim {__version__}, from the result "
        f"files under `{_rel(runs_dir)}/` (one per case, named in the cost table). Do not "
        "edit by hand: every number below is computed from those files by "
        "`scripts/reproduce_scene_a.py`.",
        "",
        f"Results present: {totals['done']} of {totals['all']} cases; their runs cost "
        f"{totals['wall'] / 3600:.2f} h of wall time in all ({totals['grain_steps']:.3g} "
        "grain-steps; per run in the cost table). A missing case reads "
        f'"{NOT_RUN}".',
        *kept_lines(groups),
        "",
        *spring_fix_lines(groups[PRE_FIX], groups["springfix_prefix"], groups["springfix"]),
        "",
        *settings_lines(thr),
        "",
        "## Definitions",
        "",
        "- **φ0**: the mean porosity of the interior sub-layers (2 d̄ thick, leaving out two "
        "at the wall and two at the surface, as the packing statistics) at the first sample.",
        "- **Δ⟨φ⟩/φ0**, relative compaction: the layer's mean-porosity change from its "
        "surface settlement s with the solid volume conserved, Δ⟨φ⟩ = (1 − ⟨φ⟩0) s/(H0 − s) "
        "(⟨φ⟩0 and H0 the file's `mean_porosity` and `surface_height` at the start), time "
        "mean over the last "
        f"{COMPACTION_WINDOW} s of shaking, over φ0. Rigid: Δ⟨φ⟩/φ0 < {RIGID:.0%}. "
        "Cross-check (**field**): the interior sub-layers' porosity at the start minus their "
        "mean porosity over the same window.",
        "- **transmission**: RMS of the high-passed horizontal grain velocity in the top "
        "quarter of the layer (below the two surface sub-layers) over the wall's, last "
        f"{TRANSMISSION_WINDOW:g} s of shaking (`liqsim.analysis.indicators.shear_wave_ratio`"
        "). ≈ 1: rigid motion with the wall; ≪ 1: shear not transmitted.",
        "- **initial rate** (dpp): compaction starts at the lowest settlement within the "
        "first second (a layer may dilate over the first cycles); from there, the settlement "
        "slope before the break t_e of the analysis' two-segment settlement fit (segments "
        "at least 0.5 s long, so that a rebound over a few cycles is not taken for it), or the "
        "slope to the end of the shaking when compaction does not slow within it "
        '("no break"); also over u_terminal = u_szC (`liqsim.analysis.study.initial_rate`).',
        "- **max P'/σ0 at mid-depth**: the largest 0.4 s running mean of P'/σ0 in the "
        "sub-layer nearest H0/2 during the shaking.",
        '- Mean ± standard deviation over the seeds present ("(n of 3)" when fewer).',
        "",
        "## Γ threshold",
        "",
        "Paper (issue 11; docs/physics.md §5): rigid (Δ⟨φ⟩/φ0 < 1%, ∂u_sx/∂z ≈ 0) at "
        "Γ ≤ 0.10 in both modes, compaction at Γ ≥ 0.20.",
        "",
        *threshold_section(thr),
        "",
        *agreement_lines([c for c in thr if c.ok]),
        *drained_bound_lines(thr),
        "",
        *stiff_threshold_lines(kn1),
        "",
    ]
    if has_thr:
        lines += [
            "The figure draws both tables: solid lines at the papers' stiffness, dashed at the "
            "study's softening 1e-2 (which the softening check below rejects for these two "
            "numbers); error bars are the seed spread.",
            "",
            f"![Γ threshold]({FIGURES[0]})",
            "",
        ]
    if has_comp:
        lines += [
            "Compaction against time, mean over the seeds at each Γ: solid at the papers' "
            "stiffness, dashed at softening 1e-2; the dotted line in dpp is a surface settling "
            "at u_szC from the start (the drained bound above).",
            "",
            f"![compaction against time]({FIGURES[1]})",
            "",
        ]
    lines += [
        "## Over the papers' 10 s of shaking",
        "",
        "The papers shook scene A for about 10 s (docs/physics.md §5); the study above shakes "
        "3 s, and at Γ ≥ 0.20 its compaction is still linear in time when the shaking stops. "
        "`configs/sweep_scene_a_long.yaml` shakes the study's packings (φ0 0.434; seeds in "
        "the table) for 10 s at softening 1e-1, so that the 1% line is tested over the "
        "papers' duration; "
        f"each run's first {scene_a_long.PAIRED_TIME:g} s are held against the same seed at "
        "the papers' stiffness (the table above) to show what the softening moves. Δ⟨φ⟩/φ0 as "
        "defined above; the rate is the least-squares slope over the last "
        f"{scene_a_long.LATE_SPAN:g} s; the crossing is the first time its "
        f"{COMPACTION_WINDOW} s running mean reaches {RIGID:.0%}.",
        "",
        *scene_a_long.long_section(
            groups["long"], kn1, RIGID, COMPACTION_WINDOW, expected, PAPER_DELTA_PHI / PAPER_PHI0
        ),
        "",
        *([f"![compaction over 10 s]({FIGURES[5]})", ""] if has_long else []),
        "## Softening check",
        "",
        "Seed 1 at Γ = 0.10 and 0.25: the two numbers at the papers' stiffness (softening 1), "
        "at 1e-1, at the study's 1e-2 and at 1e-3, against the seed spread (standard "
        "deviation over seeds 1–3) at 1e-2. Issue 11 accepts a softening where changing it "
        "to full stiffness moves each number by less than the seed spread.",
        "",
        *softening_section(thr, stiff),
        "",
        *paired_softening_lines(thr, kn1),
        "",
        "## dpp initial compaction rate",
        "",
        "Paper (docs/physics.md §5): in dpp the compaction starts linear in time at a rate set "
        "by κ0, independent of A, f and Γ above the threshold, and rising with κ0.",
        "",
        f"**At the papers' stiffness** (`{SWEEPS['threshold_kn1']}`; the figure below draws "
        "it with solid lines, and the softened study's A = 0.431 mm series dashed):",
        "",
        *rate_section(kn1),
        "",
        f"**At the study's softening 1e-2** (`{SWEEPS['threshold']}`):",
        "",
        *rate_section(thr),
        "",
        *([f"![dpp initial rate and P'/σ0 against Γ]({FIGURES[4]})", ""] if has_rate else []),
        "## What limits the compaction: the packing or the drainage?",
        "",
        "A liquefied column settles at u_szC = (κ0/η)(1 − φ0)(ρs − ρf) g, the drained "
        "theory's terminal velocity (docs/physics.md §4). hpp, with no pore pressure, "
        "shows how fast a packing compacts under the shaking alone; where dpp compacts "
        "more slowly than that, the drainage limits it. **column rate**: the mean "
        "settlement rate from 0.1 s into the shaking to "
        f"{study.COLUMN_SPAN:g} s (or its end), over u_szC of the same layer "
        "(`liqsim.analysis.study.column_rate_ratio`); the initial rate as defined above. "
        "docs/packing.md applies the same measure to taller and differently prepared "
        "layers.",
        "",
        f"**At the study's softening 1e-2** (`{SWEEPS['threshold']}`), with the looser "
        "packing's runs:",
        "",
        *column_section(thr, groups["reserve"]),
        "",
        f"**At the papers' stiffness** (`{SWEEPS['threshold_kn1']}`):",
        "",
        *column_section(kn1, []),
        "",
        "The papers find the dpp compaction above the threshold drainage-limited: its rate "
        "set by κ0, not by A, f or Γ (docs/physics.md §5).",
        "",
        "### Where the shaking is lost",
        "",
        "Transmission (as defined above) sub-layer by sub-layer, over the last "
        f"{TRANSMISSION_WINDOW:g} s, in the papers'-stiffness runs of the softening check "
        "(seed 1; `liqsim.analysis.study.transmission_profile`):",
        "",
        *profile_section(stiff),
        "",
        "## From a packing that liquefies (φ0 ≈ 0.441)",
        "",
        "The runs above start from packings at the papers' φ0 = 0.434 and, at Γ = 0.25, "
        "compact by ~0.002 and stall without liquefying or forming a front. docs/packing.md "
        '("What sets the compaction reserve") finds that this model\'s layer liquefies from '
        "φ0 ≈ 0.44, a packing sedimented at friction 0.3 instead of 0.1. "
        "`configs/sweep_scene_a_reserve.yaml` runs scene A (full width, seed 1, softening "
        "1e-1) from that packing: does it keep the papers' other results? Rigid here also "
        f"needs transmission ≥ {RIGID_TRANSMISSION} and, in dpp, max P'/σ0 < "
        f"{RIGID_PRESSURE} (the papers' rigid translation without pore pressure).",
        "",
        *reserve_section(groups["reserve"]),
        "",
        "### The compaction front (10 s, dpp, Γ = 0.25)",
        "",
        *front,
        "",
        "## Per-case numbers",
        "",
        *per_case_section(groups),
        "",
        "## Cost and settings of each run",
        "",
        "Wall time and threads as the result file records them (`wall_seconds`, `threads`); "
        "grain-steps = `n_grains` × `steps`. Packings are prepared once per seed and cached "
        "(not counted).",
        "",
        *costs,
        "",
        f"Report built in {time.perf_counter() - started:.1f} s.",
        "",
    ]
    path = out_dir / "scene_a.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def main(argv: list[str] | None = None) -> int:
    args = report_tools.arguments(
        __doc__.splitlines()[0],
        "folder holding scene_a_threshold/, scene_a_stiffness/, scene_a_reserve/, "
        "scene_a_threshold_kn1/ (default: <repo>/runs)",
        argv,
    )
    if args.workers < 1:
        print(f"--workers must be at least 1, got {args.workers}.", file=sys.stderr)
        return 2
    if not args.report_only:
        report_tools.run_sweeps(list(SWEEPS.values()), args.workers)
    command = report_tools.shown_command("scripts/reproduce_scene_a.py", args)
    path = build_report(args.runs_dir.resolve(), args.out.resolve(), command)
    print(f"wrote {_rel(path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
