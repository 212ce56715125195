"""Named fidelity presets: the spec key `fidelity: paper | fast | explore` (docs/fidelity.md).

A preset is a set of fidelity knobs (`KNOBS`). It fills only the knobs the spec leaves out:
a knob given in the YAML file, by `--set` or by a sweep case overrides the preset. `paper`
sets nothing, so a spec without `fidelity` resolves exactly as before the key existed.

The values come from the speed-accuracy ladder (docs/speed_accuracy.md): `fast` is the
cheapest setting whose front velocity and Δφ stay within `FAST_TOLERANCE` of the
full-stiffness reference (errors beyond the reference's seed spread) with the same
classification on every seed; `explore` is cheaper still, with its errors stated.
scripts/speed_accuracy.py checks `fast` against the ladder and writes the measured errors
of every preset into `MEASURED_ERRORS_FILE`, which `liqsim validate` prints.

Guards. (1) dpp, where the grains feel the drag: a preset never softens so far that the time
step exceeds `MAX_DT_PER_TAU` of the drag relaxation time τ
(liqsim.scales.drag_relaxation_time, with the spec's κ0 at the nominal φ0); it then uses the
softest softening that keeps dt ≤ τ/2 and says so. (2) `fast` only: it never softens so far
that the layer's shear resonance f0 ∝ sqrt(softening)/H comes within
`liqsim.scales.RESONANCE_MARGIN` times the highest shaking frequency (a tall layer or a high
frequency; docs/fidelity.md); it then uses the softest softening that keeps f0 ≥ 5 f.
`explore` is not held to (2): `liqsim validate` warns instead.
The packing is not changed by a preset: it pins `layer.preparation.softening` /
`.dt_factor` (where the spec leaves them out) to the values the spec had without it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from liqsim.config.schema import RunSpec

LEVELS = ("paper", "fast", "explore")
DEFAULT_LEVEL = "paper"
# the knobs a preset may set, as dotted spec keys (section.field)
KNOBS = ("contact.softening", "time.dt_factor", "fluid.update_interval", "fluid.grid_spacing")
# from the ladder over whole front passages (docs/speed_accuracy.md, 3 seeds a setting):
# `fast` = softening 1e-2 (8.5x, every error inside the reference's seed spread; 1e-3 slows
# the front's passage by 19%, beyond it); `explore` = 1e-3 with a coarser time step and
# pressure grid (26x; errors stated there)
PRESETS: dict[str, dict[str, Any]] = {
    "paper": {},
    "fast": {"contact.softening": 1.0e-2},
    "explore": {"contact.softening": 1.0e-3, "time.dt_factor": 0.2, "fluid.grid_spacing": 3.0},
}
# `fast`: front velocity and Δφ within this relative error of the reference
FAST_TOLERANCE = 0.10
# a preset's time step stays at or below this fraction of the drag relaxation time τ
MAX_DT_PER_TAU = 0.5
# softened runs before this date started with the fluid-fill transient (docs/fidelity.md)
FILL_FIX_DATE = "2026-12-18"
# the ladder's measured errors of each preset (written by scripts/speed_accuracy.py)
MEASURED_ERRORS_FILE = Path(__file__).with_name("fidelity_errors.json")


@dataclass
class Resolution:
    """How a spec's fidelity knobs were resolved (kept on the spec for `liqsim validate`).

    Attributes
    ----------
    level : str
        The preset (`paper`, `fast`, `explore`).
    knobs : dict
        Every knob of `KNOBS` and its resolved value.
    source : dict
        Per knob: ``preset`` (set by the preset), ``spec`` (given in the spec, by `--set` or
        a sweep case) or ``default`` (the schema default).
    overridden : dict
        Knobs the preset would set but the spec gives, with the preset's value.
    guard : str or None
        Why the preset's softening was stiffened (dt ≤ τ/2, f0 ≥ 5 f), else None.
    """

    level: str
    knobs: dict[str, Any] = field(default_factory=dict)
    source: dict[str, str] = field(default_factory=dict)
    overridden: dict[str, Any] = field(default_factory=dict)
    guard: str | None = None


def _section_field(knob: str) -> tuple[str, str]:
    section, name = knob.split(".")
    return section, name


def _get(spec: RunSpec, knob: str) -> Any:
    section, name = _section_field(knob)
    return getattr(getattr(spec, section), name)


def _explicit(spec: RunSpec, knob: str) -> bool:
    section, name = _section_field(knob)
    return name in getattr(spec, section).model_fields_set


def _set(spec: RunSpec, knob: str, value: Any) -> None:
    section, name = _section_field(knob)
    setattr(getattr(spec, section), name, value)


def drag_tau(spec: RunSpec) -> float:
    """τ = κ0 ρ_s (1 − φ0)/η at the nominal φ0 (the spec alone, before any packing)."""
    from liqsim.config.derived import NOMINAL_PHI0, kappa0_alpha
    from liqsim.scales import drag_relaxation_time

    kappa0, _ = kappa0_alpha(spec, NOMINAL_PHI0)
    return drag_relaxation_time(kappa0, spec.grains.density, NOMINAL_PHI0, spec.fluid.viscosity)


def _dt_at(spec: RunSpec, softening: float) -> float:
    from liqsim.config.derived import time_step

    contact = spec.contact.model_copy(update={"softening": softening})
    return time_step(spec.model_copy(update={"contact": contact}))


def _round_up(x: float, digits: int = 2) -> float:
    """`x` rounded up to `digits` significant digits."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.ceil(x / scale - 1e-9) * scale


def guarded_softening(
    spec: RunSpec, softening: float, resonance: bool = False
) -> tuple[float, str | None]:
    """The preset's `softening`, or the softest one that keeps dt ≤ τ/2 (and, with
    `resonance`, f0 ≥ RESONANCE_MARGIN · f), and why.

    Parameters
    ----------
    spec : RunSpec
        The spec with the preset's other knobs applied (its `time.dt_factor` counts).
    softening : float
        The preset's softening.
    resonance : bool
        Also keep the layer's shear resonance `RESONANCE_MARGIN` times above the highest
        shaking frequency (the `fast` preset).

    Returns
    -------
    (float, str or None)
        The softening to use and a note when it differs from the preset's.
    """
    s, note = _tau_guard(spec, softening)
    if not resonance:
        return s, note
    s_res, note_res = _resonance_guard(spec, s)
    if note_res is None:
        return s, note
    return s_res, note_res if note is None else f"{note}; then {note_res}"


def _resonance_guard(spec: RunSpec, softening: float) -> tuple[float, str | None]:
    """`softening`, or the softest one (two digits, rounded up) keeping f0 ≥ margin · f."""
    from liqsim.config.derived import highest_frequency, layer_resonance
    from liqsim.scales import RESONANCE_MARGIN, resonance_softening

    f = highest_frequency(spec)
    if f is None:
        return softening, None
    contact = spec.contact.model_copy(update={"softening": softening})
    f0 = layer_resonance(spec.model_copy(update={"contact": contact}))
    if f0 >= RESONANCE_MARGIN * f:
        return softening, None
    s = min(1.0, _round_up(resonance_softening(softening, f0, f)))
    return s, (
        f"the preset's contact.softening {softening:g} would put the layer's shear resonance "
        f"at f0 = {f0:.3g} Hz, {f0 / f:.2g} times the shaking frequency {f:g} Hz (H = "
        f"{spec.layer.height:g} m; needs >= {RESONANCE_MARGIN:g}): softening {s:g} is used "
        f"(f0 = {f0 * math.sqrt(s / softening):.3g} Hz)"
    )


def _tau_guard(spec: RunSpec, softening: float) -> tuple[float, str | None]:
    """The preset's `softening`, or the softest one that keeps dt ≤ τ/2, and why
    (the arguments and result of `guarded_softening`)."""
    if spec.fluid.mode != "dpp" or spec.time.dt is not None:
        # no drag without the pressure solve; an explicit step does not grow with softening
        return softening, None
    limit = MAX_DT_PER_TAU * drag_tau(spec)
    if _dt_at(spec, softening) <= limit:
        return softening, None
    dt1 = _dt_at(spec, 1.0)
    if dt1 > limit:
        return 1.0, (
            f"the preset's contact.softening {softening:g} gives dt = "
            f"{_dt_at(spec, softening):.3g} s > tau/2 = {limit:.3g} s and even the papers' "
            f"stiffness gives dt = {dt1:.3g} s > tau/2: softening 1 is used"
        )
    s = min(1.0, _round_up((dt1 / limit) ** 2))  # dt ∝ 1/sqrt(softening)
    while s < 1.0 and _dt_at(spec, s) > limit:
        s = min(1.0, _round_up(s * 1.01))
    return s, (
        f"the preset's contact.softening {softening:g} would give dt = "
        f"{_dt_at(spec, softening):.3g} s > tau/2 = {limit:.3g} s (tau = {2 * limit:.3g} s, "
        f"the drag relaxation time): softening {s:g} is used (dt = {_dt_at(spec, s):.3g} s)"
    )


def apply_preset(spec: RunSpec) -> Resolution:
    """Fill the knobs the spec leaves out with its preset's values (in place).

    Called by `liqsim.config.loading.build_spec`, so every route (YAML, `--set`, sweep
    cases) resolves the same way; knobs the spec gives (its sections' `model_fields_set`)
    are kept. A resolved spec dumps every knob, so validating its dump again (what a sweep
    worker does) gives the same knobs.

    Parameters
    ----------
    spec : RunSpec
        A validated spec; `fidelity` names the preset.

    Returns
    -------
    Resolution
    """
    level = spec.fidelity
    preset = PRESETS[level]
    res = Resolution(level)
    before = {knob: _get(spec, knob) for knob in KNOBS}
    explicit = {knob: _explicit(spec, knob) for knob in KNOBS}
    for knob, value in preset.items():
        if explicit[knob]:
            res.overridden[knob] = value
        elif knob != "contact.softening":
            _set(spec, knob, value)
    if "contact.softening" in preset and not explicit["contact.softening"]:
        s, res.guard = guarded_softening(
            spec, preset["contact.softening"], resonance=(level == "fast")
        )
        _set(spec, "contact.softening", s)
    prep = spec.layer.preparation
    pins = (("softening", "contact.softening"), ("dt_factor", "time.dt_factor"))
    for name, knob in pins:  # the packing stays the one the spec had without the preset
        if getattr(prep, name) is None and _get(spec, knob) != before[knob]:
            setattr(prep, name, before[knob])
    for knob in KNOBS:
        res.knobs[knob] = _get(spec, knob)
        if explicit[knob]:
            res.source[knob] = "spec"
        elif knob in preset:
            res.source[knob] = "preset"
        else:
            res.source[knob] = "default"
    return res


def resolution(spec: RunSpec) -> Resolution:
    """The spec's `Resolution` (as `build_spec` made it; all knobs "spec" if it has none)."""
    res = getattr(spec, "_fidelity", None)
    if res is None:
        res = Resolution(spec.fidelity, {k: _get(spec, k) for k in KNOBS},
                         {k: "spec" for k in KNOBS})  # fmt: skip
    return res


def measured_errors(path: str | Path | None = None) -> dict[str, Any]:
    """The ladder's measured errors per preset (`MEASURED_ERRORS_FILE`); {} when absent."""
    p = Path(path) if path is not None else MEASURED_ERRORS_FILE
    try:
        data = json.loads(p.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


# the metrics `validate` prints, in order, with their labels
METRIC_LABELS = {
    "front_velocity": "front velocity",
    "passage_velocity": "passage velocity",
    "delta_phi": "delta phi",
    "t_e": "t_e",
    "settling_ratio": "settling ratio",
    "max_pressure_ratio": "max P'/sigma0",
    "settlement": "settlement",
}


def describe_measured(level: str, data: dict[str, Any]) -> list[str]:
    """Lines for `liqsim validate`: the ladder's errors of preset `level`, or "not measured".

    Parameters
    ----------
    level : str
    data : dict
        `measured_errors()`; an entry written for other preset values than today's
        `PRESETS[level]` counts as not measured.
    """
    entry = (data.get("presets") or {}).get(level)
    if not entry or not _same_knobs(entry.get("preset") or {}, PRESETS[level]):
        return ["not measured (scripts/speed_accuracy.py writes the ladder's errors)"]
    if level == DEFAULT_LEVEL:
        lines = [f"the ladder's reference ({entry.get('n_seeds', '?')} seeds); its seed spread:"]
    else:
        lines = [
            f"ladder setting {entry.get('setting')} ({entry.get('n_seeds', '?')} seeds), "
            f"speed-up {_num(entry.get('speedup'), '.3g')}x; error vs the reference:"
        ]
    errors = entry.get("errors") or {}
    for key, label in METRIC_LABELS.items():
        e = errors.get(key)
        if not e:
            continue
        mean, spread = e.get("mean"), e.get("spread")
        if level == DEFAULT_LEVEL:
            lines.append(f"  {label:<18} ± {_num(spread, '.1f', 100)}%")
            continue
        if not isinstance(mean, int | float) or not math.isfinite(mean):
            lines.append(f"  {label:<18} not measured")
            continue
        real = e.get("real")
        verdict = {True: "real", False: "within the reference's seed spread"}.get(real, "?")
        lines.append(f"  {label:<18} {100 * mean:+.1f}% ± {_num(spread, '.1f', 100)}% ({verdict})")
    agrees = entry.get("classification_agrees")
    if agrees is not None and level != DEFAULT_LEVEL:
        lines.append(
            "  classification     "
            + ("the reference's on every seed" if agrees else "differs from the reference's")
        )
    where = data.get("scene", "the speed-accuracy ladder")
    date = str(data.get("date", "undated"))
    lines.append(f"  (on {where}; docs/speed_accuracy.md, {date})")
    if level != DEFAULT_LEVEL and date < FILL_FIX_DATE:
        lines.append(
            f"  measured before the fluid-fill fix of {FILL_FIX_DATE}: these softened runs "
            "started with P'/σ0 ≈ 0.3; docs/fidelity.md has the setting rerun since"
        )
    return lines


def validate_lines(spec: RunSpec, data: dict[str, Any] | None = None) -> list[str]:
    """What `liqsim validate` prints about the preset: knobs, their source, measured errors.

    Parameters
    ----------
    spec : RunSpec
    data : dict, optional
        `measured_errors()` (read from `MEASURED_ERRORS_FILE` when not given).
    """
    res = resolution(spec)
    data = measured_errors() if data is None else data
    lines = [f"fidelity {res.level} (docs/fidelity.md); knobs:"]
    for knob in KNOBS:
        value = res.knobs[knob]
        src = res.source[knob]
        if knob in res.overridden:
            why = f"set in the spec, overrides the preset's {_show(res.overridden[knob])}"
        elif src == "preset":
            why = (
                "preset, stiffened by the guard" if res.guard and "softening" in knob else "preset"
            )
        elif src == "spec":
            why = "set in the spec"
        else:
            why = "default"
        lines.append(f"  {knob:<24} {_show(value)} ({why})")
    if res.guard:
        lines.append(f"  guard: {res.guard}")
    lines.append(f"measured errors of `{res.level}`:")
    measured = describe_measured(res.level, data)
    if (res.overridden or res.guard) and not measured[0].startswith("not measured"):
        measured[0] += " (for the preset's own knobs; this spec changes some)"
    lines.extend(f"  {m}" for m in measured)
    return lines


def _show(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _num(x: Any, fmt: str, scale: float = 1.0) -> str:
    try:
        v = float(x) * scale
    except (TypeError, ValueError):
        return "?"
    return format(v, fmt) if math.isfinite(v) else "?"


def _same_knobs(a: dict[str, Any], b: dict[str, Any]) -> bool:
    for knob in KNOBS:
        x, y = a.get(knob), b.get(knob)
        if isinstance(x, int | float) and isinstance(y, int | float):
            if not math.isclose(x, y, rel_tol=1e-9):
                return False
        elif x != y:
            return False
    return True
