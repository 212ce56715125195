"""The model: grain state plus physics for one advance (DEM, wall motion, optional pore fluid)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.config.derived import GRAVITY, contact_damping, time_step
from liqsim.config.schema import RestEvent, RunSpec, ShakeEvent
from liqsim.grains.diagnostics import contact_stress_planes, layer_scalars, sublayer_fields
from liqsim.grains.kernels import advance, compute_forces
from liqsim.grains.neighbors import build_neighbor_list
from liqsim.grains.state import GrainState
from liqsim.grains.wall import REST, WAVEFORM_CODES, wall_motion

# Verlet-list skin in mean grain diameters (see docs/performance.md for the choice)
SKIN_DIAMETERS = 0.1


@dataclass
class WallEvent:
    """The active wall motion: waveform code and parameters, started at t_start from x_start."""

    code: int = REST
    amplitude: float = 0.0
    omega: float = 0.0
    t_start: float = 0.0
    x_start: float = 0.0
    rec_t: np.ndarray = None  # type: ignore[assignment]
    rec_x: np.ndarray = None  # type: ignore[assignment]

    def __post_init__(self):
        if self.rec_t is None:
            self.rec_t = np.zeros(2)
            self.rec_x = np.zeros(2)


class Model:
    """Grains on a shaken wall in a periodic box; advances the state by whole time steps.

    Parameters
    ----------
    spec : RunSpec
        The resolved run spec (contact law, fluid mode, grains).
    state : GrainState
        Initial grain state (from a packing).
    mode : str, optional
        Overrides ``spec.fluid.mode`` (packing preparation runs ``dry``).
    water_level : float, optional
        Height of the water table; default from the spec (``top`` = the surface height).
    """

    def __init__(
        self,
        spec: RunSpec,
        state: GrainState,
        mode: str | None = None,
        water_level: float | None = None,
    ):
        self.spec = spec
        self.state = state
        self.mode = mode or spec.fluid.mode
        self.dt = time_step(spec)
        self.kn = spec.contact.kn
        self.kt = spec.contact.kt
        self.gamma = contact_damping(spec)
        self.mu = spec.contact.friction
        self.d_mean = spec.grains.diameter.mean
        self.skin = SKIN_DIAMETERS * self.d_mean
        self.t = 0.0
        self.event = WallEvent()
        self.wall_x = 0.0
        self.wall_u = 0.0
        self.max_overlap = 0.0
        self.n_rebuilds = 0
        self.steps_done = 0
        n = state.n_total
        self.ext_fx = np.zeros(n)
        self.ext_fz = np.zeros(n)
        if water_level is None:
            wl = spec.fluid.water_level
            water_level = self.surface_height() if wl == "top" else float(wl)
        self.water_level = water_level
        self.rho_f = 0.0 if self.mode == "dry" else spec.fluid.density
        self._rebuild()
        self._fn = np.zeros(state.nbr.shape[0])
        self._ft = np.zeros(state.nbr.shape[0])
        self.refresh_forces()

    # --- wall schedule -------------------------------------------------------------------
    def set_event(self, event: ShakeEvent | RestEvent | None, record=None) -> None:
        """Start a schedule event now; the wall continues from where it is."""
        if event is None or isinstance(event, RestEvent):
            self.event = WallEvent(REST, t_start=self.t, x_start=self.wall_x)
        elif event.waveform == "record":
            rec_t, rec_x = record
            self.event = WallEvent(
                WAVEFORM_CODES["record"], t_start=self.t, x_start=self.wall_x,
                rec_t=rec_t, rec_x=rec_x,
            )  # fmt: skip
        else:
            self.event = WallEvent(
                WAVEFORM_CODES[event.waveform], event.amplitude, 2 * math.pi * event.frequency,
                self.t, self.wall_x,
            )  # fmt: skip
        ev = self.event
        self.wall_x, self.wall_u = wall_motion(
            self.t, ev.code, ev.amplitude, ev.omega, ev.t_start, ev.x_start, ev.rec_t, ev.rec_x
        )

    # --- stepping ------------------------------------------------------------------------
    def _rebuild(self) -> None:
        s = self.state
        s.start, s.nbr, s.xi = build_neighbor_list(
            s.x, s.z, s.r, s.n_mobile, s.width, self.skin, s.start, s.nbr, s.xi
        )
        s.x_ref[:] = s.x
        s.z_ref[:] = s.z
        s.wall_ref = self.wall_x
        self._fn = np.zeros(s.nbr.shape[0])
        self._ft = np.zeros(s.nbr.shape[0])

    def refresh_forces(self) -> None:
        """Recompute accelerations from the current positions and velocities (t fixed)."""
        s = self.state
        n = s.n_total
        fx, fz, tq = np.empty(n), np.empty(n), np.empty(n)
        xi = s.xi.copy()  # a force evaluation at fixed time must not advance the history
        compute_forces(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.inv_m, s.mass, s.volume, self.ext_fx, self.ext_fz,
            s.start, s.nbr, xi, self._fn, self._ft,
            s.n_mobile, s.width, self.kn, self.kt, self.gamma, self.mu, 0.0, GRAVITY,
            self.rho_f, self.water_level, fx, fz, tq,
        )  # fmt: skip
        s.ax[:] = fx * s.inv_m
        s.az[:] = fz * s.inv_m
        s.aw[:] = tq * s.inv_inertia

    def advance(self, n_steps: int) -> None:
        """Advance `n_steps` time steps of `dt` (one kernel call)."""
        if n_steps <= 0:
            return
        s = self.state
        ev = self.event
        (
            self.t, s.start, s.nbr, s.xi, self._fn, self._ft, s.wall_ref, ov, nreb,
            self.wall_x, self.wall_u,
        ) = advance(
            n_steps, self.t, self.dt,
            s.x, s.z, s.vx, s.vz, s.w, s.ax, s.az, s.aw,
            s.r, s.inv_m, s.inv_inertia, s.mass, s.volume, self.ext_fx, self.ext_fz, s.wall_x0,
            s.start, s.nbr, s.xi, self._fn, self._ft,
            s.x_ref, s.z_ref, s.wall_ref, s.disp_x, s.disp_z,
            s.n_mobile, s.width, self.skin, self.kn, self.kt, self.gamma, self.mu, GRAVITY,
            self.rho_f, self.water_level,
            ev.code, ev.amplitude, ev.omega, ev.t_start, ev.x_start, ev.rec_t, ev.rec_x,
        )  # fmt: skip
        self.max_overlap = max(self.max_overlap, ov)
        self.n_rebuilds += nreb
        self.steps_done += n_steps

    # --- diagnostics ---------------------------------------------------------------------
    def surface_height(self) -> float:
        s = self.state
        _, surface = layer_scalars(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.mass, s.n_mobile, s.width, self.d_mean
        )
        return surface

    def kinetic_energy(self) -> float:
        s = self.state
        ke, _ = layer_scalars(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.mass, s.n_mobile, s.width, self.d_mean
        )
        return ke

    def finite(self) -> bool:
        s = self.state
        return bool(
            np.isfinite(s.x).all() and np.isfinite(s.z).all() and np.isfinite(s.vx).all()
            and np.isfinite(s.vz).all() and np.isfinite(s.w).all()
        )  # fmt: skip

    def sample(self, bin_height: float, n_bins: int) -> dict[str, np.ndarray | float]:
        """Sub-layer fields and layer scalars now; `max_overlap` is reset after reading."""
        s = self.state
        solid, count, u_x, u_z = sublayer_fields(
            s.x, s.z, s.vx, s.vz, s.r, s.n_mobile, bin_height, n_bins
        )
        area = s.width * self.d_mean  # monolayer: the cell is one mean diameter thick
        porosity = 1.0 - solid / (area * bin_height)
        centres = (np.arange(n_bins) + 0.5) * bin_height
        shear, normal = contact_stress_planes(
            s.x, s.z, s.r, s.start, s.nbr, self._fn, self._ft, s.n_mobile, s.width, centres
        )
        ke, surface = layer_scalars(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.mass, s.n_mobile, s.width, self.d_mean
        )
        v_mobile = s.volume[: s.n_mobile].sum() + 0.5 * s.volume[s.n_mobile :].sum()
        mean_porosity = 1.0 - v_mobile / (area * surface) if surface > 0 else 1.0
        out = {
            "u_sx": u_x,
            "u_sz": u_z,
            "porosity": porosity,
            "shear_stress": shear / area,
            "normal_stress": normal / area,
            "grain_count": count,
            "pressure": np.zeros(n_bins),
            "pressure_gradient": np.zeros(n_bins),
            "wall_x": self.wall_x,
            "wall_u": self.wall_u,
            "mean_porosity": mean_porosity,
            "surface_height": surface,
            "kinetic_energy": ke,
            "max_overlap": self.max_overlap,
        }
        self.max_overlap = 0.0
        return out
