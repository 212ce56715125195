"""Analysis options: smoothing windows, detection thresholds and classification limits."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

from liqsim.errors import LiqsimError


@dataclass(frozen=True)
class AnalysisOptions:
    """Knobs of `liqsim analyze`; the defaults follow the papers (docs/physics.md §6).

    Parameters
    ----------
    time_window : float
        Moving-average window in time (s) for the normalised settling velocity and the
        pressure ratio. The papers used 0.26-0.67 s.
    depth_window : float
        Moving-average window in depth (m), applied as 2m+1 sub-layers with
        m = round(depth_window / (2 dz)); heights outside the grid count as not settling.
    threshold : float
        Normalised settling velocity -u_sz/u_terminal that marks the settling region; the
        front is the lowest height where the smoothed field reaches it.
    plateau_margin : float
        A height is the front only if, within one depth window above it, the smoothed field
        reaches threshold + plateau_margin (the settling region proper). This rejects the
        random crossings while the whole layer starts or stops settling at once.
    fit_tolerance : float
        Largest RMS tolerance (in sub-layer heights) of the straight line fitted to
        z_front(t) over [t_i, t_f]: a trajectory so noisy that its tolerance would exceed it
        is not measured (`no_steady_rise`) rather than fitted with a tolerance below its
        noise, which keeps only short windows and biases the slope high.
    fit_noise_factor : float
        The RMS tolerance is this times the trajectory's own noise (robust estimate), at
        least 0.1 sub-layers, so a clean front cannot hide a stall in its fit.
    fit_r2_min : float
        Smallest coefficient of determination of that line.
    slope_consistency : float
        Steadiness: the slopes of the first, middle and last thirds of [t_i, t_f] may differ
        from the whole window's slope by at most this fraction.
    min_rise : float
        Smallest rise of the front over [t_i, t_f], in sub-layer heights.
    min_points : int
        Smallest number of samples in a front fit or a settlement segment.
    max_gap : float or None
        Longest gap (s) in the front detection inside one steady segment; None means
        `time_window`.
    settlement_drop : float
        t_e is accepted when the settlement rate after it is below this fraction of the rate
        before it.
    pressure_ratio_min : float
        Liquefaction indicator: max pressure ratio P'/sigma0 at least this.
    stress_loss_min : float
        Same for the contact-stress loss 1 - sigma'_contact/sigma0 (used where P' is zero).
    settling_ratio_min, settling_ratio_max : float
        Liquefaction indicator: measured settling velocity / u_terminal within these bounds.
    shear_ratio_max : float
        Liquefaction indicator: horizontal-velocity amplitude above the front over the wall's
        at most this.
    sigma0_min_fraction : float
        Pressure and stress ratios ignore sub-layers with sigma0 below this fraction of
        max(sigma0) (near the surface, where sigma0 -> 0).
    profile_fractions : tuple of float
        Times of the P'(z) profiles, as fractions of [t_i, t_f] (or of the first shaking
        event when there is no front).
    profile_times : tuple of float or None
        Explicit times (s) of the P'(z) profiles, overriding `profile_fractions`.
    probe_fractions : tuple of float
        Heights (fractions of the layer height) of the P'(t) panels.
    """

    time_window: float = 0.4
    depth_window: float = 0.10
    threshold: float = 0.5
    plateau_margin: float = 0.15
    fit_tolerance: float = 5.0
    fit_noise_factor: float = 3.0
    fit_r2_min: float = 0.9
    slope_consistency: float = 0.3
    min_rise: float = 2.0
    min_points: int = 5
    max_gap: float | None = None
    settlement_drop: float = 0.5
    pressure_ratio_min: float = 0.8
    stress_loss_min: float = 0.8
    settling_ratio_min: float = 0.5
    settling_ratio_max: float = 1.5
    shear_ratio_max: float = 0.5
    sigma0_min_fraction: float = 0.1
    profile_fractions: tuple[float, ...] = (0.25, 0.5, 0.75)
    profile_times: tuple[float, ...] | None = None
    probe_fractions: tuple[float, ...] = (0.25, 0.5, 0.75)

    def __post_init__(self) -> None:
        positive = {
            "time_window": "seconds",
            "depth_window": "metres",
            "fit_tolerance": "sub-layer heights",
            "fit_noise_factor": "noise levels",
            "min_rise": "sub-layer heights",
        }
        for name, unit_name in positive.items():
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise LiqsimError(
                    f"Analysis option `{name}` must be a positive number of {unit_name}, "
                    f"got {value!r}."
                )
        if self.fit_tolerance < 0.1:
            raise LiqsimError(
                "Analysis option `fit_tolerance` must be at least 0.1 sub-layer heights (the "
                f"fit's tolerance is never below that, so a smaller limit refuses every "
                f"front), got {self.fit_tolerance!r}."
            )
        unit = (
            "threshold",
            "plateau_margin",
            "fit_r2_min",
            "slope_consistency",
            "settlement_drop",
            "pressure_ratio_min",
            "stress_loss_min",
            "shear_ratio_max",
            "sigma0_min_fraction",
        )
        for name in unit:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and 0 < value <= 1):
                raise LiqsimError(f"Analysis option `{name}` must lie in (0, 1], got {value!r}.")
        if not (0 <= self.settling_ratio_min < self.settling_ratio_max):
            raise LiqsimError(
                "Analysis options `settling_ratio_min` and `settling_ratio_max` must satisfy "
                f"0 <= min < max, got {self.settling_ratio_min!r} and {self.settling_ratio_max!r}."
            )
        if not (isinstance(self.min_points, int) and self.min_points >= 3):
            raise LiqsimError(
                f"Analysis option `min_points` must be an integer >= 3, got {self.min_points!r}."
            )
        if self.profile_times is not None:
            object.__setattr__(self, "profile_times", tuple(float(t) for t in self.profile_times))
        if self.max_gap is not None and not (self.max_gap > 0):
            raise LiqsimError(f"Analysis option `max_gap` must be positive, got {self.max_gap!r}.")
        for name in ("profile_fractions", "probe_fractions"):
            values = tuple(getattr(self, name))
            if not values or not all(0 <= v <= 1 for v in values):
                raise LiqsimError(
                    f"Analysis option `{name}` must be a non-empty list of fractions in [0, 1], "
                    f"got {values!r}."
                )
            object.__setattr__(self, name, values)

    @property
    def gap(self) -> float:
        """Longest allowed detection gap (s) inside one steady front segment."""
        return self.time_window if self.max_gap is None else self.max_gap

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None) -> AnalysisOptions:
        """Build options from a mapping, rejecting unknown keys.

        Parameters
        ----------
        data : dict or None
            Option names and values; None gives the defaults.

        Returns
        -------
        AnalysisOptions
        """
        data = dict(data or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise LiqsimError(
                f"Unknown analysis option(s) {', '.join(unknown)}; allowed: "
                f"{', '.join(sorted(known))}."
            )
        return cls(**data)

    def as_dict(self) -> dict[str, Any]:
        """The options as a plain dict (for the JSON summary)."""
        return asdict(self)
