"""Ground-motion records for `waveform: record` events: read, window, scale, integrate.

Plain arrays in, plain arrays out: nothing here knows the run spec, so the DEM wall, the
front model and `liqsim validate` share one reader (the config layer passes the keys).

Formats (docs/spec.md, "Recorded ground motion"):

- PEER NGA ``.AT2`` (also ``.VT2``/``.DT2``): four header lines, the third naming the
  quantity and units (``ACCELERATION TIME SERIES IN UNITS OF G``), the fourth the sample
  count and step (``NPTS=  5000, DT=   .0050 SEC``, ``NPTS= 5000 DT= 0.005`` or the old
  ``5000  .0050  NPTS, DT``); then NPTS values, several per line, E-notation allowed.
- CSV with a header row: one time column and one motion column, units in the header
  (``time_s,acceleration_m_s2``, ``t,acc_g``, ``time (s),accel (g)``, ``disp_m``,
  ``velocity (cm/s)``); a header without units means SI, or what `units` says.

Integration (docs/spec.md): the motion is resampled to a uniform step (the file's median
step, at most `max_step`) by linear interpolation and integrated with the trapezoidal rule,
the first sample at rest (X = U = 0). A residual drift is removed by subtracting the
straight line from the velocity's first to its last value (for an acceleration record: a
constant acceleration offset a0 = U_end/T), so the wall starts and ends at rest; the
displacement it ends with is kept (a permanent offset of the wall). Displacement records
are used as given, shifted to start at 0.
"""

from liqsim.records.formats import (
    ACCEPTED_COLUMNS,
    MAX_STEP,
    QUANTITIES,
    STANDARD_GRAVITY,
    TIME_UNITS,
    UNITS,
    Record,
    is_at2,
    normalize_unit,
    parse_at2,
    parse_column,
    parse_csv,
    read_record,
    unit_quantity,
)
from liqsim.records.motion import (
    GroundMotion,
    arias_intensity,
    cumtrapz,
    ground_motion,
    load_motion,
    window,
)

__all__ = [
    "ACCEPTED_COLUMNS", "MAX_STEP", "QUANTITIES", "STANDARD_GRAVITY", "TIME_UNITS", "UNITS",
    "GroundMotion", "Record", "arias_intensity", "cumtrapz", "ground_motion", "is_at2",
    "load_motion", "normalize_unit", "parse_at2", "parse_column", "parse_csv", "read_record",
    "unit_quantity", "window",
]  # fmt: skip
