"""Reading ground-motion record files: PEER NGA AT2/VT2/DT2 and CSV with units in the header.

Plain arrays out (`Record`, SI units); the formats are described in `liqsim.records` and
docs/spec.md ("Recorded ground motion").
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from liqsim.errors import LiqsimError

STANDARD_GRAVITY = 9.80665
# the finest wall-table step a record is resampled to (s)
MAX_STEP = 1e-3

QUANTITIES = ("acceleration", "velocity", "displacement")
# unit -> (quantity, factor to SI)
UNITS: dict[str, tuple[str, float]] = {
    "g": ("acceleration", STANDARD_GRAVITY),
    "m/s2": ("acceleration", 1.0),
    "cm/s2": ("acceleration", 1e-2),
    "mm/s2": ("acceleration", 1e-3),
    "gal": ("acceleration", 1e-2),
    "m/s": ("velocity", 1.0),
    "cm/s": ("velocity", 1e-2),
    "mm/s": ("velocity", 1e-3),
    "m": ("displacement", 1.0),
    "cm": ("displacement", 1e-2),
    "mm": ("displacement", 1e-3),
}
TIME_UNITS = {"s": 1.0, "sec": 1.0, "second": 1.0, "seconds": 1.0, "ms": 1e-3}
# column-name words -> quantity
NAMES = {
    "time": "time", "t": "time", "times": "time",
    "acceleration": "acceleration", "accel": "acceleration", "acc": "acceleration",
    "a": "acceleration",
    "velocity": "velocity", "vel": "velocity", "v": "velocity",
    "displacement": "displacement", "disp": "displacement", "d": "displacement",
}  # fmt: skip
ACCEPTED_COLUMNS = (
    "a time column (time, t; units s or ms, default s) and one motion column: acceleration "
    "(acceleration, accel, acc, a), velocity (velocity, vel, v) or displacement "
    "(displacement, disp, d), with units as a suffix or in brackets (acc_g, "
    "acceleration_m_s2, accel (g), velocity (cm/s), disp_m); units: "
    + ", ".join(UNITS)
    + "; a motion column without units is SI unless `units` says otherwise"
)
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?")


def normalize_unit(text: str) -> str:
    """Canonical spelling of a unit (``m/s^2``, ``m_s2``, ``M/S/S``, ``m s-2`` -> ``m/s2``)."""
    u = text.strip().lower().replace("²", "2").replace("^", "").replace("**", "")
    u = re.sub(r"(?<![a-z])sec(?![a-z])", "s", u).replace(" per ", "/").replace("_per_", "/")
    u = re.sub(r"[\s_]+", "/", u)
    u = u.replace("/s/s", "/s2")
    u = re.sub(r"^(c?m|mm)/?s-2$", r"\1/s2", u)
    u = re.sub(r"^(c?m|mm)/?s-1$", r"\1/s", u)
    return u


def unit_quantity(unit: str) -> str:
    """The quantity (acceleration, velocity, displacement) a unit measures."""
    return UNITS[normalize_unit(unit)][0]


@dataclass(frozen=True)
class Record:
    """A record as read: times (s, from the file) and motion (SI) of one quantity."""

    t: np.ndarray
    y: np.ndarray
    quantity: str  # "acceleration", "velocity" or "displacement"
    source: str  # "AT2" or "CSV"


def _fail(key: str, path: str | Path, why: str) -> LiqsimError:
    return LiqsimError(f"Invalid value for `{key}.file`: {str(path)!r}. {why}")


def _units(units: str | None, key: str) -> str | None:
    if units is None:
        return None
    norm = normalize_unit(units)
    if norm not in UNITS:
        raise LiqsimError(
            f"Invalid value for `{key}.units`: {units!r}. Allowed: {', '.join(UNITS)}."
        )
    return norm


def _read_text(path: str | Path, key: str) -> str:
    p = Path(path)
    if not p.is_file():
        raise _fail(key, path, "The file does not exist or is not a file.")
    try:
        # utf-8-sig: spreadsheet exports start with a byte-order mark
        return p.read_text(encoding="utf-8-sig", errors="replace")
    except OSError as exc:
        raise _fail(key, path, f"The file cannot be read ({exc.strerror or exc}).") from None


def is_at2(text: str) -> bool:
    """Whether a file's text looks like a PEER NGA record (NPTS and DT in its header)."""
    head = text.splitlines()[:4]
    return len(head) == 4 and "NPTS" in head[3].upper() and "DT" in head[3].upper()


def parse_at2(
    text: str, path: str | Path = "", units: str | None = None, key: str = "record"
) -> Record:
    """A PEER NGA AT2/VT2/DT2 record: acceleration in g, or the units its header names.

    `units` applies where line 3 names none; where it does, they must agree.
    """
    given = _units(units, key)
    lines = text.splitlines()
    if len(lines) < 4:
        raise _fail(key, path, "A PEER record needs four header lines and then the values.")
    head = lines[3].upper()
    npts = re.search(r"NPTS\s*=\s*(\d+)", head)
    dt = re.search(r"DT\s*=\s*(" + _NUMBER.pattern + ")", head)
    if npts and dt:
        n, step = int(npts.group(1)), float(dt.group(1).replace("D", "E"))
    else:  # the old layout: `5000  .0050  NPTS, DT`
        nums = _NUMBER.findall(head.split("NPTS")[0])
        if len(nums) < 2:
            raise _fail(
                key,
                path,
                f"Header line 4 {lines[3].strip()!r} gives no `NPTS= n, DT= step` (a PEER "
                "record's fourth line, e.g. `NPTS=  5000, DT=   .0050 SEC`).",
            )
        n, step = int(float(nums[0])), float(nums[1])
    if n < 2 or not (math.isfinite(step) and step > 0):
        raise _fail(
            key, path, f"Header line 4 gives NPTS = {n}, DT = {step}; need NPTS >= 2, DT > 0."
        )
    third = lines[2].upper()
    unit = given or "g"
    m = re.search(r"UNITS\s+OF\s+(\S+)", third)
    if m:
        unit = normalize_unit(m.group(1))
        if unit not in UNITS:
            raise _fail(
                key, path, f"Header line 3 names units {m.group(1)!r}; known: {', '.join(UNITS)}."
            )
        if given is not None and given != unit:
            raise LiqsimError(
                f"Invalid value for `{key}.units`: {units!r}. The header of {str(path)!r} says "
                f"{m.group(1)!r}; drop `units` or make them agree."
            )
    quantity, factor = UNITS[unit]
    try:
        values = np.array(
            [float(v.replace("D", "E").replace("d", "e")) for ln in lines[4:]
             for v in _NUMBER.findall(ln)]
        )  # fmt: skip
    except ValueError as exc:  # pragma: no cover - the regex only matches numbers
        raise _fail(key, path, f"A value cannot be read: {exc}.") from None
    if values.size != n:
        raise _fail(
            key,
            path,
            f"The header says NPTS = {n} but the file holds {values.size} values after its "
            "four header lines (truncated, or not a PEER record).",
        )
    if not np.all(np.isfinite(values)):
        raise _fail(key, path, "The record holds non-finite values.")
    return Record(np.arange(n) * step, values * factor, quantity, "AT2")


def _split(line: str, sep: str | None) -> list[str]:
    return [c.strip().strip("\"'") for c in (line.split(sep) if sep else line.split())]


def parse_column(name: str) -> tuple[str | None, str | None]:
    """(quantity, unit) a CSV header names: ``acc_g`` -> (acceleration, g); unknown: None.

    The unit is None when the header gives none; the quantity None when no word of the
    name is one of `NAMES`.
    """
    text = name.strip().lower()
    m = re.match(r"^(.*?)\s*[\(\[]\s*(.*?)\s*[\)\]]\s*$", text)
    if m:
        words = [w for w in re.split(r"[^a-z0-9]+", m.group(1)) if w]
        quantity = NAMES.get(words[-1]) if words else None
        return quantity, m.group(2)
    words = re.split(r"[\s_]+", text)
    for i in range(1, len(words) + 1):
        quantity = NAMES.get(words[i - 1].strip(".:"))
        if quantity is None:
            continue
        rest = "_".join(words[i:])
        if not rest:
            return quantity, None
        unit = normalize_unit(rest)
        if quantity == "time" and unit in TIME_UNITS:
            return quantity, unit
        if quantity != "time" and unit in UNITS and UNITS[unit][0] == quantity:
            return quantity, unit
    return None, None


def parse_csv(
    text: str, path: str | Path = "", units: str | None = None, key: str = "record"
) -> Record:
    """A CSV record (header with units, or `units`); see the module docstring."""
    rows = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not rows:
        raise _fail(key, path, "The file holds no rows.")
    first = rows[0]
    sep = next((s for s in (",", ";", "\t") if s in first), None)
    header = _split(first, sep)
    given = _units(units, key)
    numeric_header = all(_NUMBER.fullmatch(c) for c in header if c)
    if numeric_header:
        if given is None or len(header) < 2:
            raise _fail(
                key,
                path,
                f"The first row {first.strip()!r} is numbers, not a header. Add a header "
                f"row naming {ACCEPTED_COLUMNS}; or give `units` to read two columns as "
                "time (s) and motion.",
            )
        names = ["time", UNITS[given][0]]
        parsed: list[tuple[str | None, str | None]] = [("time", "s"), (UNITS[given][0], given)]
        parsed += [(None, None)] * (len(header) - 2)
        data_rows = rows
    else:
        names = header
        parsed = [parse_column(c) for c in header]
        data_rows = rows[1:]
    found = ", ".join(repr(c) for c in names)
    times = [i for i, (q, _) in enumerate(parsed) if q == "time"]
    motions = [i for i, (q, _) in enumerate(parsed) if q in QUANTITIES]
    if given is not None and len(motions) > 1:
        motions = [i for i in motions if parsed[i][0] == UNITS[given][0]]
    if given is not None and not motions and len(times) == 1 and len(header) == 2:
        # `t,value` with `units`: the other column is the motion `units` measures
        motions = [1 - times[0]]
        parsed[motions[0]] = (UNITS[given][0], None)
    if len(times) != 1 or len(motions) != 1:
        what = "no time column" if not times else ("several time columns" if len(times) > 1 else "")
        what = what or ("no motion column" if not motions else "several motion columns")
        hint = " (give `units` to pick one)" if len(motions) > 1 and given is None else ""
        raise _fail(
            key, path, f"Found columns {found}: {what}{hint}. Accepted: {ACCEPTED_COLUMNS}."
        )
    it, im = times[0], motions[0]
    quantity, unit = parsed[im]
    if unit is not None:
        norm = normalize_unit(unit)
        if norm not in UNITS or UNITS[norm][0] != quantity:
            allowed = ", ".join(u for u, (q, _) in UNITS.items() if q == quantity)
            raise _fail(
                key,
                path,
                f"Column {names[im]!r} has units {unit!r}; {quantity} units are {allowed}.",
            )
        if given is not None and norm != given:
            raise _fail(
                key,
                path,
                f"Column {names[im]!r} says {unit!r} but `units` is {units!r}; drop `units` "
                "or make them agree.",
            )
        factor = UNITS[norm][1]
    else:
        factor = 1.0 if given is None else UNITS[given][1]
        if given is not None and UNITS[given][0] != quantity:
            raise _fail(
                key,
                path,
                f"Column {names[im]!r} is a {quantity} but `units: {units}` is a "
                f"{UNITS[given][0]} unit.",
            )
    t_unit = parsed[it][1]
    t_norm = "s" if t_unit is None else normalize_unit(t_unit)
    if t_norm not in TIME_UNITS:
        raise _fail(
            key,
            path,
            f"Column {names[it]!r} has time units {t_unit!r}; use {', '.join(TIME_UNITS)}.",
        )
    t = np.empty(len(data_rows))
    y = np.empty(len(data_rows))
    lineno0 = text.splitlines().index(data_rows[0]) + 1 if data_rows else 0
    for k, row in enumerate(data_rows):
        cells = _split(row, sep)
        try:
            t[k] = float(cells[it])
            y[k] = float(cells[im])
        except (IndexError, ValueError):
            raise _fail(
                key,
                path,
                f"Row {k + 1} of the data (about line {lineno0 + k}) {row.strip()!r} has no "
                f"numbers in columns {names[it]!r} and {names[im]!r}.",
            ) from None
    if t.size < 2 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise _fail(key, path, "A record needs at least two rows of finite numbers.")
    if not np.all(np.diff(t) > 0):
        k = int(np.argmax(np.diff(t) <= 0))
        raise _fail(
            key,
            path,
            f"Time must increase; it goes from {float(t[k])!r} to {float(t[k + 1])!r} at "
            f"data row {k + 2}.",
        )
    return Record(t * TIME_UNITS[t_norm], y * factor, quantity, "CSV")


def read_record(path: str | Path, units: str | None = None, key: str = "record") -> Record:
    """Read a PEER AT2 or a CSV record file (the format told from its header).

    `key` is the spec key of the event (``shaking.0``); messages name ``key.file``,
    ``key.units``.
    """
    text = _read_text(path, key)
    if is_at2(text):
        return parse_at2(text, path, units, key)
    return parse_csv(text, path, units, key)
