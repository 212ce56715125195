"""How a shaken layer answers its first cycles: stress ratio, amplification, pore pressure.

The threshold diagnostic of the scene B report (scripts/reproduce_scene_b.py): whether the
shaking mobilises more than a rigid column's shear stress, and whether the layer softens
cycle by cycle under its own rising pore pressure (docs/physics.md §4, the hpp threshold
Γc ≈ μ_a (ρ_s − ρ_f)/ρ_s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.analysis.interior import interior_mask
from liqsim.analysis.record import Record


def harmonic_amplitude(time: np.ndarray, values: np.ndarray, frequency: float) -> float | None:
    """Amplitude of the `frequency` component of a short series, by least squares.

    Fits y ≈ a + b cos ωt + c sin ωt (ω = 2πf) and returns sqrt(b² + c²). Over one whole
    period this is exact for a sampled sine at any phase, where half the peak-to-peak of
    coarse samples (every 0.01 s is 15 to a period at 6.6 Hz) under-reads by up to
    1 − cos(π/15) ≈ 2%. None with fewer than 4 finite samples.
    """
    ok = np.isfinite(values)
    if ok.sum() < 4:
        return None
    w = 2.0 * math.pi * frequency * time[ok]
    basis = np.stack([np.ones_like(w), np.cos(w), np.sin(w)], axis=1)
    coef = np.linalg.lstsq(basis, values[ok], rcond=None)[0]
    return float(math.hypot(coef[1], coef[2]))


@dataclass(frozen=True)
class CycleResponse:
    """How the layer answers each of the first shaking cycles (`cycle_response`)."""

    stress_ratio: np.ndarray  # amplitude of τ/σ0 at the shaking frequency, band mean
    amplification: np.ndarray  # amplitude of the top interior u_sx over the wall's
    pressure_ratio: np.ndarray  # mean P'/σ0 over the band and the cycle
    rigid_ratio: float  # τ/σ0 of a rigid column: Γ ρ_s / (ρ_s − ρ_f)


def cycle_response(
    record: Record,
    frequency: float,
    gamma: float,
    t_start: float = 0.0,
    n_cycles: int = 3,
    band: tuple[float, float] = (0.25, 0.75),
) -> CycleResponse | None:
    """Stress ratio, top amplification and pore pressure cycle by cycle at the start.

    A rigid column shaken at Γ carries at depth d the shear stress of the grains above it,
    τ = Γ g (1 − φ) ρ_s d, against σ0 = g (1 − φ)(ρ_s − ρ_f) d: τ/σ0 = Γ ρ_s/(ρ_s − ρ_f)
    at every depth (the hpp threshold Γc ≈ μ_a (ρ_s − ρ_f)/ρ_s of docs/physics.md §4 is
    this ratio reaching μ_a). Per cycle k, over [t_start + k/f, t_start + (k+1)/f):

    - `stress_ratio`: `harmonic_amplitude` of the contact shear stress over σ0 in each
      interior sub-layer whose centre lies within `band` (fractions of the initial
      surface height), averaged over them;
    - `amplification`: the top interior sub-layer's u_sx amplitude over the wall's;
    - `pressure_ratio`: P'/σ0 averaged over the same sub-layers and the cycle (NaN in hpp
      or dry).

    A ratio that grows cycle by cycle with a growing amplification and P'/σ0 is a layer
    that softens towards liquefaction; a steady one rides the shaking out.

    Parameters
    ----------
    record : Record
        Needs `shear_stress`; ρ_s and ρ_f of the rigid-column ratio come from its spec.
    frequency, gamma : float
        The shaking's frequency (Hz) and Γ = Aω²/g.
    t_start : float
        Start of the shaking (s).
    n_cycles : int
        Cycles to measure.
    band : (float, float)
        Depth band of the stress ratio, as fractions of the initial surface height.

    Returns
    -------
    CycleResponse or None
        None without shear stress, without interior sub-layers in the band, or where the
        record does not cover one cycle.
    """
    if record.shear_stress is None or frequency <= 0 or n_cycles < 1:
        return None
    height = float(record.surface_height[0])
    interior_rows = interior_mask(record.z, height)
    inside = interior_rows & (record.z >= band[0] * height) & (record.z <= band[1] * height)
    inside &= record.sigma0 > 0
    interior = np.flatnonzero(interior_rows)
    if not inside.any() or interior.size == 0:
        return None
    top = int(interior[-1])
    period = 1.0 / frequency
    ratio = record.shear_stress[:, inside] / record.sigma0[inside]
    pressure = record.pressure[:, inside] / record.sigma0[inside]
    stress, amp, press = [], [], []
    for k in range(n_cycles):
        t0 = t_start + k * period
        # half-open [t0, t0 + 1/f): neighbouring cycles share no sample
        rows = (record.time >= t0 - 1e-9) & (record.time < t0 + period - 1e-9)
        if record.time[-1] < t0 + period - 1e-9 or rows.sum() < 4:
            break
        t = record.time[rows]
        per_layer = [
            harmonic_amplitude(t, ratio[rows, j], frequency) for j in range(ratio.shape[1])
        ]
        per_layer = [v for v in per_layer if v is not None]
        stress.append(float(np.mean(per_layer)) if per_layer else math.nan)
        wall = harmonic_amplitude(t, record.wall_u[rows], frequency)
        moved = harmonic_amplitude(t, record.u_sx[rows, top], frequency)
        amp.append(moved / wall if wall and moved is not None else math.nan)
        press.append(float(np.nanmean(pressure[rows])) if record.pressure_available else math.nan)
    if not stress:
        return None
    rho_s, rho_f = record.grain_density, record.fluid_density
    rigid = gamma * rho_s / (rho_s - rho_f)
    return CycleResponse(np.array(stress), np.array(amp), np.array(press), rigid)
