"""Scene A over the papers' ~10 s of shaking: the report's section and figure.

Imported by scripts/reproduce_scene_a.py (configs/sweep_scene_a_long.yaml). The threshold
study shakes 3 s; its compaction at Γ ≥ 0.20 is still linear in time at the end of it. These
runs shake the same packing for 10 s, as the papers did (docs/physics.md §5), and say whether
the compaction carries on past the rigid line while Γ = 0.10 stays below it.

A case here is any object with ``id``, ``ok``, ``settings`` (mode, gamma, amplitude, kappa0,
seed, softening, duration), ``series`` ("time" since the shaking started, "relative" =
Δ⟨φ⟩(t)/φ0) and ``get(key)`` for its metrics ("relative": the time mean over the last window
of shaking; `analyze`'s "front_velocity_ratio" and "max_pressure_ratio"), and
``classification``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import report_tools

from liqsim.analysis.study import seed_stats

LATE_SPAN = 3.0  # s: the late compaction rate is the slope over the last LATE_SPAN of shaking
FAR = 10.0  # an extrapolated crossing beyond FAR x the run's duration reads "late rate ≈ 0"
PAIRED_TIME = 3.0  # s: where a long run is compared with the 3 s run at the papers' stiffness
STOPPED = 1e-6  # 1/s: a late rate below this (1e-4 %/s) is a compaction that has stopped


def value_at(series: dict[str, np.ndarray], t: float, window: float) -> float | None:
    """Mean of Δ⟨φ⟩/φ0 over [t − window, t] (s since the shaking started); None without one."""
    time, rel = series.get("time"), series.get("relative")
    if time is None or rel is None:
        return None
    sel = (time >= t - window - 1e-9) & (time <= t + 1e-9) & np.isfinite(rel)
    return float(np.mean(rel[sel])) if sel.any() else None


def late_rate(series: dict[str, np.ndarray], t_end: float, span: float = LATE_SPAN) -> float | None:
    """Least-squares slope of Δ⟨φ⟩/φ0 against time over [t_end − span, t_end] (1/s)."""
    time, rel = series.get("time"), series.get("relative")
    if time is None or rel is None:
        return None
    sel = (time >= t_end - span - 1e-9) & (time <= t_end + 1e-9) & np.isfinite(rel)
    if sel.sum() < 3:
        return None
    return float(np.polyfit(time[sel], rel[sel], 1)[0])


def crossing_time(series: dict[str, np.ndarray], level: float, window: float) -> float | None:
    """First time the `window` running mean of Δ⟨φ⟩/φ0 reaches `level`; None if it never does."""
    time, rel = series.get("time"), series.get("relative")
    if time is None or rel is None or len(time) < 2:
        return None
    dt = float(np.median(np.diff(time)))
    n = max(1, int(round(window / dt)))
    smooth = np.convolve(np.nan_to_num(rel, nan=-np.inf), np.ones(n) / n, mode="valid")
    hit = np.nonzero(smooth >= level)[0]
    return None if hit.size == 0 else float(time[hit[0] + n - 1])


SAME_CASE = ("mode", "gamma", "amplitude", "kappa0")  # a counterpart differs in seed, softening


def counterparts(c: Any, kn1: Sequence[Any]) -> list[Any]:
    """The full-stiffness cases that ran with `c`'s mode, Γ, amplitude and κ0 (any seed)."""
    done = [k for k in kn1 if k.ok]
    return report_tools.select(done, **{key: c.settings.get(key) for key in SAME_CASE})


def _fmt(value: float | None, spec: str = ".3g", scale: float = 1.0) -> str:
    return report_tools.fmt(value, spec, scale, "—")


def _packing_words(same: bool | None) -> str:
    return {
        True: "from the same packing",
        False: "from another realisation of the seed (its difference holds a seed's change)",
        None: "(same packing not known)",
    }[same]


def long_rows(
    long: Sequence[Any], kn1: Sequence[Any], rigid: float, window: float, expected: Any
) -> list[dict[str, Any]]:
    """One row of numbers per long run that ran, with its 3 s counterpart at full stiffness.

    `expected(gamma)` is the paper's state ("rigid", "compacts" or None for the transition).
    """
    rows = []
    for c in long:
        if not c.ok:
            continue
        mode, gamma, seed = (c.settings.get(k) for k in ("mode", "gamma", "seed"))
        stiff = counterparts(c, kn1)
        paired = next(iter(report_tools.select(stiff, seed=seed)), None)
        _, spread, _ = seed_stats([k.get("relative") for k in stiff])
        at3 = value_at(c.series, PAIRED_TIME, window)
        final = c.get("relative")
        duration = float(c.settings.get("duration") or c.series["time"][-1])
        measured = None if final is None else ("rigid" if final < rigid else "compacts")
        paper = expected(gamma)
        rows.append(
            {
                "case": c.id,
                "mode": mode,
                "gamma": gamma,
                "softening": c.settings.get("softening"),
                "duration": duration,
                "at3": at3,
                "stiff3": None if paired is None else paired.get("relative"),
                "same_packing": None
                if paired is None
                else report_tools.same_packing(c.metrics, paired.metrics),
                "spread": spread,
                "n_stiff": len(stiff),
                "final": final,
                "late_rate": late_rate(c.series, duration),
                "crossing": crossing_time(c.series, rigid, window),
                "measured": measured,
                "paper": paper,
                "ok": None if measured is None or paper is None else measured == paper,
                "classification": getattr(c, "classification", None),
                "front_ratio": c.get("front_velocity_ratio"),
                "p_max": c.get("max_pressure_ratio"),
            }
        )
    return rows


def extrapolated_crossing(
    final: float | None, rate: float | None, t_end: float, level: float
) -> float | None:
    """When a curve that ends at `final` (at `t_end`) and rises at `rate` (1/s) would reach
    `level` if it kept that rate; None when it is not rising."""
    if final is None or rate is None or rate <= 0:
        return None
    return t_end + max(0.0, level - final) / rate


def _crossing_text(r: dict[str, Any], level: float) -> str:
    if r["crossing"] is not None:
        return f"{r['crossing']:.2f}"
    guess = extrapolated_crossing(r["final"], r["late_rate"], r["duration"], level)
    if guess is None or guess > FAR * r["duration"]:
        return "not in the run (late rate ≈ 0)"
    return f"not in the run (≈ {guess:.1f} at the late rate)"


def long_section(
    long: Sequence[Any],
    kn1: Sequence[Any],
    rigid: float,
    window: float,
    expected: Any,
    reserve: float | None = None,
) -> list[str]:
    """The report's lines: a table of the long runs and what they say about the 1% line.

    `reserve` is the papers' whole compaction across a front as Δφ/φ0, to which the line
    and the runs are compared (omitted when None).
    """
    rows = long_rows(long, kn1, rigid, window, expected)
    if not rows:
        return ["Not run yet (`liqsim sweep configs/sweep_scene_a_long.yaml --resume`)."]
    header = [
        "case", "mode", "Γ", "softening", "shaken (s)",
        f"Δ⟨φ⟩/φ0 at {PAIRED_TIME:g} s (%)",
        f"same seed at the papers' stiffness, {PAIRED_TIME:g} s (%)",
        "seed spread there (%)", "Δ⟨φ⟩/φ0 at the end (%)",
        f"rate over the last {LATE_SPAN:g} s (%/s)", f"reaches {rigid:.0%} at (s)",
        "verdict (paper)", "max P'/σ0", "classification", "front / theory",
    ]  # fmt: skip
    table_rows = []
    for r in rows:
        word = "✓" if r["ok"] else ("✗" if r["ok"] is False else "")
        paper = r["paper"] or "transition"
        table_rows.append([
            r["case"], r["mode"], f"{r['gamma']:.2f}", _fmt(r["softening"], "g"),
            f"{r['duration']:g}", _fmt(r["at3"], ".3f", 100), _fmt(r["stiff3"], ".3f", 100),
            f"{_fmt(r['spread'], '.3f', 100)} ({r['n_stiff']} seeds)",
            _fmt(r["final"], ".3f", 100), _fmt(r["late_rate"], ".3f", 100),
            _crossing_text(r, rigid),
            f"{r['measured']} {word} ({paper})",
            _fmt(r["p_max"], ".2f") if r["mode"] == "dpp" else "—",
            r["classification"] or "—", _fmt(r["front_ratio"], ".3g"),
        ])  # fmt: skip
    lines = report_tools.table(header, table_rows)
    lines.append("")
    for r in rows:
        if r["at3"] is None or r["stiff3"] is None or r["spread"] is None:
            continue
        diff = r["at3"] - r["stiff3"]
        within = abs(diff) < r["spread"]
        lines.append(
            f"- {r['case']}: its first {PAIRED_TIME:g} s compact {100 * r['at3']:.3f}% at "
            f"softening {r['softening']:g} against {100 * r['stiff3']:.3f}% at the papers' "
            f"stiffness {_packing_words(r['same_packing'])} ({100 * diff:+.3f} points; the "
            "full-stiffness "
            f"seed spread is {100 * r['spread']:.3f}): "
            + ("within the spread." if within else
               f"beyond the spread, so at softening {r['softening']:g} this number is not shown "
               f"to be the papers'-stiffness one ({100 * diff / r['stiff3']:+.0f}% of it).")
        )  # fmt: skip
    compacting_ends = [r["final"] for r in rows if r["paper"] == "compacts" and r["final"]]
    if reserve and compacting_ends:
        lo, hi = min(compacting_ends), max(compacting_ends)
        lines.append(
            f"- The papers' whole compaction across a front is Δφ/φ0 = {100 * reserve:.2f}% "
            f"(0.434 → 0.429), so the {rigid:.0%} line is {rigid / reserve:.0%} of it: a "
            "layer passes the line only when nearly all of it has compacted as far as the "
            f"papers' did. Here the runs at Γ ≥ 0.20 end at {100 * lo:.2f}–{100 * hi:.2f}% "
            f"({lo / reserve:.0%}–{hi / reserve:.0%} of that reserve)."
        )
    rigid_late = [r for r in rows if r["paper"] == "rigid" and r["late_rate"] is not None]
    compacting = [r for r in rows if r["paper"] == "compacts" and r["late_rate"] is not None]
    for r in compacting:
        for q in rigid_late:
            if q["mode"] != r["mode"]:
                continue
            stopped = q["late_rate"] < STOPPED
            against = (
                f"while at Γ = {q['gamma']:.2f} the compaction has stopped "
                f"({100 * q['late_rate']:.4f}%/s)"
                if stopped
                else f"{r['late_rate'] / q['late_rate']:.0f} × the rate at "
                f"Γ = {q['gamma']:.2f} ({100 * q['late_rate']:.4f}%/s)"
            )
            lines.append(
                f"- {r['case']} ({r['mode']}): over the last {LATE_SPAN:g} s the layer at "
                f"Γ = {r['gamma']:.2f} still compacts at {100 * r['late_rate']:.3f}%/s, "
                f"{against}."
            )
    return lines


def long_figure(long: Sequence[Any], kn1: Sequence[Any], rigid: float, path: Path) -> bool:
    """Δ⟨φ⟩(t)/φ0 of each long run with its 3 s full-stiffness counterpart; False if none ran."""
    done = [c for c in long if c.ok]
    if not done:
        return False
    fig, (ax,) = report_tools.figure(1, 4.0, width=7.0)
    for idx, c in enumerate(done):
        color = f"C{idx % 10}"
        mode, gamma, seed = (c.settings.get(k) for k in ("mode", "gamma", "seed"))
        label = f"{mode}, Γ = {gamma:.2f}, seed {seed}, softening {c.settings.get('softening'):g}"
        ax.plot(c.series["time"], 100 * c.series["relative"], color=color, label=label)
        for k in report_tools.select(counterparts(c, kn1), seed=seed):
            stiff = f"{mode}, Γ = {gamma:.2f}, seed {seed}, papers' stiffness (3 s)"
            ax.plot(k.series["time"], 100 * k.series["relative"], color=color, ls="--", lw=1.0,
                    label=stiff)  # fmt: skip
    ax.axhline(100 * rigid, color="k", ls=":", lw=0.8, label=f"{rigid:.0%} (rigid below)")
    ax.set_xlabel("time since the shaking started (s)")
    ax.set_ylabel(r"$\Delta\langle\phi\rangle/\phi_0$ (%)")
    ax.set_title("scene A from the papers' packing (φ0 0.434)")
    ax.set_ylim(top=max(ax.get_ylim()[1], 120 * rigid))
    ax.legend(fontsize="x-small")
    fig.savefig(path, dpi=90)
    return True
