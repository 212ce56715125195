"""Synthetic result files from the drained compaction-front theory plus noise (for tests).

The theory (docs/physics.md §4): during each shaking event, from t_i after its start, grains above
the front settle at u_terminal and those below rest; the front rises from z0 at
u_front = (1 - phi0)/(phi0 - phi_c) u_terminal until it meets the descending surface or the
event ends (then it stalls and the next event's front starts at the stall height).
Porosity is phi_c in the swept band and phi0 elsewhere; P' = sigma0 above the front and
sigma0(z_front) below it; the surface falls at u_terminal (mass conservation); horizontal
velocity follows the wall below the front and is attenuated above it. Sub-layer values are
averages over the sub-layer, so fronts and the surface fall between sub-layer centres.

`Scenario` also makes the porosity field look like a real layer's (all off by default):
a front of finite width (settling and compaction ramp over `front_width`), part of each
swept sub-layer's compaction happening ahead of the front from the event start
(`precompaction`), part relaxing behind it over `relax_time`, sub-layers that compact
unequally (`delta_phi_scatter`), persistent per-sub-layer offsets of the packing
(`layer_offsets`) and porosity noise correlated over `noise_time`. With any of them on,
the settlement is the one mass conservation gives for the porosity field,
s(t) = Σ_j (φ_j(0) − φ_j(t)) Δz / (1 − φ0), and the truth is the nominal Δφ = phi0 − phi_c
(each swept sub-layer's initial minus final porosity averages to it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr
import yaml

from liqsim.output.variables import BY_NAME

GRAVITY = 9.81
RHO_S = 2640.0
RHO_F = 1000.0
ETA = 1.0e-3
BETA = 4.5e-10
D_MEAN = 0.01


def sine_event(duration: float | None = 10.0, **extra: Any) -> dict[str, Any]:
    """A scene-A-like sine event (A = 0.0431 cm, f = 12.04 Hz)."""
    event = {"waveform": "sine", "amplitude": 4.31e-4, "frequency": 12.04}
    if duration is not None:
        event["duration"] = duration
    event.update(extra)
    return event


@dataclass(frozen=True)
class Scenario:
    """Parameters of a synthetic result file (SI units).

    `t_i` is the delay from each shaking event's start to the start of its front; `z0` the
    first front's starting height. `until_ends` gives the end time of events that stop on
    `until` (schedule index -> time). `rigid`: nothing compacts, the layer moves with the
    wall. `mode`: dpp writes the theory pressure, hpp/dry write zero pressure.
    `noise` scales all noise levels.
    """

    height: float = 0.28
    width: float = 0.8
    dz: float = 0.02
    dt: float = 0.01
    phi0: float = 0.434
    phi_c: float = 0.424
    u_terminal: float = 5.6e-4
    t_i: float = 0.5
    z0: float = 0.0
    schedule: tuple[dict[str, Any], ...] = (sine_event(10.0),)
    until_ends: dict[int, float] = field(default_factory=dict)
    t_end: float | None = None
    mode: str = "dpp"
    rigid: bool = False
    attenuation: float = 0.1
    noise: float = 1.0
    normal_stress: bool = True
    seed: int = 0
    front_width: float = 0.0
    precompaction: float = 0.0
    relax_fraction: float = 0.0
    relax_time: float = 0.0
    delta_phi_scatter: float = 0.0
    layer_offsets: float = 0.0
    noise_time: float = 0.0

    @property
    def realistic(self) -> bool:
        """True when any of the real-layer features of the porosity field is on."""
        return any(
            v > 0
            for v in (
                self.front_width,
                self.precompaction,
                self.relax_fraction,
                self.delta_phi_scatter,
                self.layer_offsets,
                self.noise_time,
            )
        )

    @property
    def front_velocity(self) -> float:
        """u_front of the drained theory."""
        return (1.0 - self.phi0) / (self.phi0 - self.phi_c) * self.u_terminal

    @property
    def kappa0(self) -> float:
        """kappa0 that gives u_terminal."""
        return self.u_terminal * ETA / ((1.0 - self.phi0) * (RHO_S - RHO_F) * GRAVITY)


@dataclass(frozen=True)
class EventTruth:
    """What the theory says about one shaking event."""

    index: int
    start: float
    end: float
    t_i: float | None  # None: the event ends before its front starts
    z0: float
    front_velocity: float
    t_stop: float  # compaction stops: front meets the surface, or the event ends
    stall_height: float
    surface_start: float
    reached_top: bool

    @property
    def t_e(self) -> float:
        """Time compaction stops (the settlement curve's break)."""
        return self.t_stop


def _events(sc: Scenario) -> list[tuple[int, dict[str, Any], float, float]]:
    """(index, entry, start, end) of every schedule entry."""
    out, cursor = [], 0.0
    for k, entry in enumerate(sc.schedule):
        if "rest" in entry:
            end = cursor + float(entry["rest"])
        elif k in sc.until_ends:
            end = float(sc.until_ends[k])
        else:
            end = cursor + float(entry["duration"])
        out.append((k, entry, cursor, end))
        cursor = end
    return out


def truth(sc: Scenario) -> list[EventTruth]:
    """Theory values of every shaking event of a scenario."""
    u_f, u_t = sc.front_velocity, sc.u_terminal
    surface, z_start = sc.height, sc.z0
    out = []
    for k, entry, start, end in _events(sc):
        if "rest" in entry:
            continue
        a = start + sc.t_i
        if sc.rigid or a >= end or surface - z_start <= 0:
            out.append(
                EventTruth(k, start, end, None, z_start, u_f, start, z_start, surface, False)
            )
            continue
        meet = a + (surface - z_start) / (u_f + u_t)
        stop = min(end, meet)
        stall = z_start + u_f * (stop - a)
        out.append(EventTruth(k, start, end, a, z_start, u_f, stop, stall, surface, meet <= end))
        surface -= u_t * (stop - a)
        z_start = stall
    return out


def _overlap(lo: np.ndarray, hi: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Length of [lo, hi] ∩ [a, b], broadcast."""
    return np.clip(np.minimum(hi, b) - np.maximum(lo, a), 0.0, None)


def _wall(sc: Scenario, time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x = np.zeros_like(time)
    u = np.zeros_like(time)
    offset = 0.0
    for _, entry, start, end in _events(sc):
        inside = (time >= start) & (time < end)
        if "rest" in entry:
            x[inside] = offset
            continue
        a, f = float(entry["amplitude"]), float(entry["frequency"])
        w = 2 * math.pi * f
        tau = time[inside] - start
        if entry.get("waveform") == "one_minus_cos":
            x[inside] = offset + a * (1 - np.cos(w * tau))
            u[inside] = a * w * np.sin(w * tau)
            offset += a * (1 - math.cos(w * (end - start)))
        else:
            x[inside] = offset + a * np.sin(w * tau)
            u[inside] = a * w * np.cos(w * tau)
            offset += a * math.sin(w * (end - start))
    x[time >= _events(sc)[-1][3]] = offset
    return x, u


def _ramp(x: np.ndarray) -> np.ndarray:
    """0 below -1/2, 1 above 1/2, linear in between."""
    return np.clip(x + 0.5, 0.0, 1.0)


def _correlated_noise(rng: np.random.Generator, shape: tuple, dt: float, tau: float):
    """Unit-variance Gaussian noise along axis 0, exponentially correlated over `tau` (s)."""
    white = rng.standard_normal(shape)
    if tau <= 0:
        return white
    rho = math.exp(-dt / tau)
    out = np.empty(shape)
    out[0] = white[0]
    scale = math.sqrt(1.0 - rho * rho)
    for n in range(1, shape[0]):
        out[n] = rho * out[n - 1] + scale * white[n]
    return out


def _realistic_compaction(
    sc: Scenario, time: np.ndarray, z: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Porosity drop (time, z) of every sub-layer, summed over the events' fronts.

    Per event with a front: the front's centre z_f(t) rises from z0 at u_front between t_i
    and t_stop and stays there after; the share of the compaction a sub-layer has had is
    the ramp of (z_f − z)/front_width (a step for zero width), passed through a first-order
    lag for the `relax_fraction` that relaxes behind the front; `precompaction` of it
    instead happens linearly from the event start until the front's leading edge arrives.
    Each sub-layer's Δφ is the nominal one times (1 + delta_phi_scatter × N(0, 1)), at
    least 0.
    """
    nz = z.size
    drop = np.zeros((time.size, nz))
    if sc.rigid:
        return drop
    factor = np.clip(1.0 + sc.delta_phi_scatter * rng.standard_normal(nz), 0.0, None)
    dphi = (sc.phi0 - sc.phi_c) * factor
    u_f = sc.front_velocity
    width = max(sc.front_width, 1e-9)
    lag = 1.0 - math.exp(-sc.dt / sc.relax_time) if sc.relax_time > 0 else 1.0
    for ev in truth(sc):
        if ev.t_i is None:
            continue
        zf = ev.z0 + u_f * np.clip(time - ev.t_i, 0.0, ev.t_stop - ev.t_i)
        zf = np.where(time >= ev.t_i, zf, -np.inf)
        share = _ramp((zf[:, None] - z[None, :]) / width)  # (time, z)
        final = share[-1]
        lagged = np.empty_like(share)
        lagged[0] = share[0]
        for n in range(1, time.size):
            lagged[n] = lagged[n - 1] + (share[n] - lagged[n - 1]) * lag
        jump = (1 - sc.relax_fraction) * share + sc.relax_fraction * lagged
        arrive = ev.t_i + (z - 0.5 * width - ev.z0) / u_f  # leading edge reaches z
        arrive = np.maximum(arrive, ev.start + sc.dt)
        ahead = np.clip((time[:, None] - ev.start) / (arrive - ev.start)[None, :], 0.0, 1.0)
        ahead = np.where(time[:, None] >= ev.start, ahead, 0.0)
        a = sc.precompaction
        drop += dphi[None, :] * ((1 - a) * jump + a * final[None, :] * ahead)
    return drop


def make_dataset(sc: Scenario | None = None) -> xr.Dataset:
    """A complete, contract-conforming result dataset for scenario `sc`.

    Parameters
    ----------
    sc : Scenario, optional

    Returns
    -------
    xarray.Dataset
    """
    sc = sc or Scenario()
    rng = np.random.default_rng(sc.seed)
    events = _events(sc)
    t_end = sc.t_end if sc.t_end is not None else events[-1][3] + 1.0
    time = np.round(np.arange(0.0, t_end + 0.5 * sc.dt, sc.dt), 12)
    nz = int(math.ceil(sc.height / sc.dz)) + 2
    edges = np.arange(nz + 1) * sc.dz
    z = 0.5 * (edges[:-1] + edges[1:])
    lo, hi = edges[None, :-1], edges[None, 1:]
    nt = time.size
    u_t, u_f = sc.u_terminal, sc.front_velocity
    delta_rho_g = (RHO_S - RHO_F) * GRAVITY
    sigma0 = (1 - sc.phi0) * delta_rho_g * np.clip(sc.height - z, 0.0, None)

    # front, surface and top of the compacted band [z0, top] per time sample
    front = np.full(nt, np.nan)  # NaN: no settling region
    surface = np.full(nt, sc.height)
    band_top = np.full(nt, np.nan)  # NaN: nothing compacted yet
    if not sc.rigid:
        for ev in truth(sc):
            if ev.t_i is None:
                continue
            later = time >= ev.t_i
            tau = np.clip(time - ev.t_i, 0.0, ev.t_stop - ev.t_i)
            surface = np.where(later, ev.surface_start - u_t * tau, surface)
            band_top = np.where(later, ev.z0 + u_f * tau, band_top)
            active = later & (time <= ev.t_stop)
            front[active] = ev.z0 + u_f * tau[active]
    s2 = surface[:, None]
    filled = _overlap(lo, hi, 0.0, s2)
    settling_len = np.where(np.isfinite(front)[:, None], _overlap(lo, hi, front[:, None], s2), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        settling_frac = np.where(filled > 0, settling_len / filled, 0.0)
    comp_len = np.nan_to_num(_overlap(lo, hi, sc.z0, np.minimum(band_top[:, None], s2)))
    solid = ((1 - sc.phi0) * (filled - comp_len) + (1 - sc.phi_c) * comp_len) / sc.dz
    porosity = 1.0 - solid
    if sc.realistic:
        drop = _realistic_compaction(sc, time, z, rng)
        offsets = sc.layer_offsets * rng.standard_normal(nz)
        inside = filled > 0
        porosity = np.where(inside, sc.phi0 + offsets[None, :] - drop, porosity)
        # mass conservation: the layer's surface falls by what its sub-layers compacted
        surface = sc.height - np.sum(drop * inside, axis=1) * sc.dz / (1 - sc.phi0)
        if sc.front_width > 0:  # settling ramps over the front's width too
            ramp = _ramp((z[None, :] - front[:, None]) / sc.front_width)
            settling_frac = np.where(np.isfinite(front)[:, None] & inside, ramp, 0.0)

    wall_x, wall_u = _wall(sc, time)
    pgv = max(float(np.abs(wall_u).max()), 1e-12)
    u_sz = -u_t * settling_frac
    u_sx = np.where(filled > 0, wall_u[:, None] * (1 - (1 - sc.attenuation) * settling_frac), 0.0)
    active = np.isfinite(front)
    # drained theory P': sigma0 above the front, sigma0(z_front) below, zero at rest
    at_front = np.interp(np.nan_to_num(front), z, sigma0)
    p_theory = np.where(z[None, :] >= front[:, None], sigma0[None, :], at_front[:, None])
    p_theory = np.where(active[:, None] & (filled > 0), p_theory, 0.0)
    pressure = p_theory if sc.mode == "dpp" else np.zeros((nt, nz))
    effective = sigma0[None, :] * (filled > 0) - p_theory  # contact (effective) stress

    k = sc.noise
    s_max = float(sigma0.max())
    u_sz = u_sz + k * 0.3 * u_t * rng.standard_normal((nt, nz))
    u_sx = u_sx + k * 0.05 * pgv * rng.standard_normal((nt, nz))
    porosity_noise = _correlated_noise(rng, (nt, nz), sc.dt, sc.noise_time)
    porosity = porosity + k * 0.003 * porosity_noise * (filled > 0)
    if sc.mode == "dpp":
        pressure = pressure + k * 0.02 * s_max * rng.standard_normal((nt, nz))
    effective = effective + k * 0.02 * s_max * rng.standard_normal((nt, nz))
    settlement_true = sc.height - surface
    surface_noisy = surface + k * 2e-5 * rng.standard_normal(nt)
    settlement = surface_noisy[0] - surface_noisy
    v_grain = math.pi * D_MEAN**3 / 6
    grain_count = np.round(solid * sc.width * sc.dz * D_MEAN / v_grain).astype("i4")
    mean_porosity = 1.0 - (1 - sc.phi0) * sc.height / (sc.height - settlement_true)
    n_grains = int(round((1 - sc.phi0) * sc.width * sc.height * D_MEAN / v_grain))
    kinetic = 0.5 * n_grains * 1.38e-3 * (wall_u**2 + u_t**2 * active)
    shear = 50.0 * (wall_u / pgv)[:, None] * (filled > 0) * (1 - settling_frac)
    shear = shear + k * 2.0 * rng.standard_normal((nt, nz))
    gradient = np.gradient(pressure, z, axis=1)

    def var(name: str, dims: tuple[str, ...], values: np.ndarray) -> tuple:
        v = BY_NAME[name]
        return dims, values, {"units": v.units, "long_name": v.long_name}

    tz = ("time", "z")
    data = {
        "u_sx": var("u_sx", tz, u_sx),
        "u_sz": var("u_sz", tz, u_sz),
        "porosity": var("porosity", tz, porosity),
        "pressure": var("pressure", tz, pressure),
        "pressure_gradient": var("pressure_gradient", tz, gradient),
        # docs/physics.md §4: u_sz = (κ0/η) ∂P'/∂z where the layer drains freely
        "drained_velocity": var("drained_velocity", tz, sc.kappa0 / ETA * gradient),
        "shear_stress": var("shear_stress", tz, shear),
        "grain_count": var("grain_count", tz, grain_count),
        "sigma0": var("sigma0", ("z",), sigma0),
        "wall_x": var("wall_x", ("time",), wall_x),
        "wall_u": var("wall_u", ("time",), wall_u),
        "mean_porosity": var("mean_porosity", ("time",), mean_porosity),
        "surface_height": var("surface_height", ("time",), surface_noisy),
        "settlement": var("settlement", ("time",), settlement),
        "kinetic_energy": var("kinetic_energy", ("time",), kinetic),
        "max_overlap": var("max_overlap", ("time",), np.full(nt, 0.01)),
    }
    if sc.normal_stress:
        data["normal_stress"] = var("normal_stress", tz, effective)
    coords = {
        "time": ("time", time, {"units": "s", "long_name": BY_NAME["time"].long_name}),
        "z": ("z", z, {"units": "m", "long_name": BY_NAME["z"].long_name}),
    }
    first = next((e for e in sc.schedule if "rest" not in e), None)
    freq = float(first["frequency"]) if first else 1.0
    deborah = sc.height * 20 * D_MEAN * BETA * ETA * sc.phi0 * freq / sc.kappa0
    alpha = sc.kappa0 * (1 - sc.phi0) ** 2 / ((0.5 * D_MEAN) ** 2 * sc.phi0**3)
    config = {
        "name": "synthetic",
        "seed": sc.seed,
        "model": "dem",
        "grains": {"density": RHO_S, "diameter": {"mean": D_MEAN}},
        "layer": {"width": sc.width, "height": sc.height},
        "fluid": {
            "mode": sc.mode,
            "density": RHO_F,
            "viscosity": ETA,
            "compressibility": BETA,
            "permeability": sc.kappa0,
        },
        "shaking": [dict(e) for e in sc.schedule],
        "output": {"interval": sc.dt, "bin_height": sc.dz / D_MEAN},
    }
    attrs = {
        "liqsim_version": "0.1.0+synthetic",
        "config": yaml.safe_dump(config, sort_keys=False),
        "phi0": sc.phi0,
        "kappa0": sc.kappa0,
        "alpha": alpha,
        "deborah": deborah,
        "u_terminal": u_t,
        "layer_height": sc.height,
        "dt": 2.7e-7,
        "n_grains": n_grains,
        "prep_gamma_max": 0.042,  # scene A's preparation shaking
        "wall_seconds": 1.0,
        "completed": 1,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)
