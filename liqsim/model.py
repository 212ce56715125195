"""The model: grain state plus physics for one advance (DEM, wall motion, optional pore fluid)."""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass

import numba
import numpy as np

from liqsim.config.derived import (
    contact_damping,
    contact_stiffness,
    grain_sizes,
    kappa0_alpha,
    time_step,
)
from liqsim.config.schema import RestEvent, RunSpec, ShakeEvent
from liqsim.errors import InstabilityError
from liqsim.grains.diagnostics import (
    contact_stress_planes,
    layer_mean_porosity,
    layer_scalars,
    sublayer_fields,
)
from liqsim.grains.kernels import advance, forces_once
from liqsim.grains.neighbors import build_neighbor_list
from liqsim.grains.state import GrainState
from liqsim.grains.wall import REST, WAVEFORM_CODES, wall_motion
from liqsim.scales import GRAVITY, diameter_range, sphere_mass
from liqsim.scales import drag_relaxation_time as relaxation_time
from liqsim.stability import OVERLAP_LIMIT, check_coupling, instability_message

# Verlet-list skin in mean grain diameters (see docs/performance.md for the choice)
SKIN_DIAMETERS = 0.1
# `fluid.update_interval: auto` couples every AUTO_COUPLING_FRACTION of the grain drag
# relaxation time τ = κ0 ρ_s (1 − φ0)/η (docs/physics.md §4); docs/coupling.md has the measurement
AUTO_COUPLING_FRACTION = 0.5
MAX_AUTO_INTERVAL = 2000


def drag_relaxation_time(spec: RunSpec, kappa0: float, phi0: float) -> float:
    """τ = κ0 ρ_s (1 − φ0)/η: how fast a grain reaches its settling speed (docs/physics.md §4)."""
    return relaxation_time(kappa0, spec.grains.density, phi0, spec.fluid.viscosity)


def coupling_interval(spec: RunSpec, dt: float, kappa0: float, phi0: float) -> int:
    """DEM steps between pressure updates: as given, or `auto` (a fraction of τ)."""
    k = spec.fluid.update_interval
    if k != "auto":
        return int(k)
    tau = drag_relaxation_time(spec, kappa0, phi0)
    return int(min(MAX_AUTO_INTERVAL, max(1, math.floor(AUTO_COUPLING_FRACTION * tau / dt))))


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
        self.kn, self.kt = contact_stiffness(spec)
        self.gamma = contact_damping(spec)
        self.gamma_t = spec.contact.tangential_damping_ratio * self.gamma
        self.mu = spec.contact.friction
        self.mu_r = spec.contact.rolling_friction
        self.d_mean = spec.grains.diameter.mean
        self.m_min = sphere_mass(
            diameter_range(grain_sizes(spec.grains.diameter))[0], spec.grains.density
        )
        self.skin = SKIN_DIAMETERS * self.d_mean
        self.t = 0.0
        self.event = WallEvent()
        self.wall_x = 0.0
        self.wall_u = 0.0
        self.max_overlap = 0.0
        self.n_rebuilds = 0
        self.steps_done = 0
        self.fluid_seconds = 0.0
        self._since_update = 0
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
        self.fluid = None
        self.update_interval = 0
        if self.mode == "dpp":
            self._setup_fluid()
        self.refresh_forces()
        # what the constructor sets: a checkpoint from a version without one of these (a
        # constant added since, `gamma_t` say) leaves it as constructed (`restore_state`)
        self._constructed = frozenset(vars(self))

    def _setup_fluid(self) -> None:
        """Pore-pressure grid up to the water level, coupled every `update_interval` steps."""
        from threadpoolctl import threadpool_limits

        from liqsim.fluid import FluidCoupling, make_grid

        # numpy may have been imported before liqsim set OPENBLAS_NUM_THREADS (notebooks)
        threadpool_limits(limits=1, user_api="blas")

        spec = self.spec
        s = self.state
        phi0 = self.sample(self.spec.output.bin_height * self.d_mean, 4)["mean_porosity"]
        self.phi0_fluid = phi0
        self.kappa0, self.alpha = kappa0_alpha(spec, phi0)
        grid = make_grid(
            s.width, self.water_level, spec.fluid.grid_spacing * self.d_mean, self.d_mean
        )
        self.fluid = FluidCoupling(
            grid,
            compressibility=spec.fluid.compressibility,
            viscosity=spec.fluid.viscosity,
            alpha=self.alpha,
            scheme=spec.fluid.scheme,
            linear_solver=spec.fluid.linear_solver,
            allow_unstable=spec.fluid.allow_unstable,
        )
        self._calibrate_permeability(spec)
        self.update_interval = coupling_interval(spec, self.dt, self.kappa0, phi0)
        tau = drag_relaxation_time(spec, self.kappa0, phi0)
        if not spec.fluid.allow_unstable:
            check_coupling(self.dt, self.update_interval, tau)
        # P' = 0 (hydrostatic) and no seepage force until the first update
        self._wall_at_update = self.wall_x
        self.state.disp_x[:] = 0.0
        self.state.disp_z[:] = 0.0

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
        fx, fz, tq = np.zeros(n), np.zeros(n), np.zeros(n)  # wall entries stay 0
        xi = s.xi.copy()  # a force evaluation at fixed time must not advance the history
        forces_once(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.inv_m, s.mass, s.volume, self.ext_fx, self.ext_fz,
            s.start, s.nbr, xi, self._fn, self._ft,
            s.n_mobile, s.width, self.kn, self.kt, self.gamma, self.gamma_t, self.mu,
            self.mu_r, 0.0, GRAVITY, self.rho_f, self.water_level, fx, fz, tq,
            numba.get_num_threads(),
        )  # fmt: skip
        s.ax[:] = fx * s.inv_m
        s.az[:] = fz * s.inv_m
        s.aw[:] = tq * s.inv_inertia

    def _calibrate_permeability(self, spec: RunSpec) -> None:
        """Make κ0 the initial layer's effective vertical permeability on the grid.

        Kozeny-Carman on the grid uses each node's φ and volume-weighted r̄², which differ
        from the packing-wide φ0 and ⟨r⟩² of κ0 = α ⟨r⟩² φ0³/(1 − φ0)² (a 2D packing is
        layered at the grid scale, and r̄² weights large grains). With `fluid.permeability`
        given, α is rescaled so that the harmonic mean over interior grid rows of the
        row-mean permeability equals κ0 (the permeability vertical seepage sees); with
        `fluid.alpha` given, κ0 is that effective permeability. `kappa0_formula` keeps the
        closed-form value.
        """
        s = self.state
        zeros = np.zeros(s.n_total)
        self.fluid.update(1e-12, s.x, s.z, s.r, zeros, zeros, s.vx, s.vz, s.n_mobile)
        self.fluid.pressure[:] = 0.0
        self.fluid.time = 0.0
        rows = self.fluid.permeability.mean(axis=1)
        interior = rows[1:-1] if rows.shape[0] > 2 else rows
        effective = interior.shape[0] / np.sum(1.0 / interior)
        self.kappa0_formula = self.kappa0
        if spec.fluid.permeability is not None:
            self.fluid.alpha *= self.kappa0 / effective
            self.alpha = self.fluid.alpha
        else:
            self.kappa0 = float(effective)

    def _update_fluid(self, interval: float) -> None:
        """Grain → grid, advance P' over `interval`, grid → grain seepage forces.

        The compaction source uses each grain's displacement since the previous update
        (`disp_x`, `disp_z`), i.e. the mean grain velocity over the coupling interval.
        """
        s = self.state
        t0 = wallclock.perf_counter()
        n = s.n_mobile
        s.disp_x[n:] = self.wall_x - self._wall_at_update
        s.disp_z[n:] = 0.0
        self.fluid.update(interval, s.x, s.z, s.r, s.disp_x, s.disp_z, s.vx, s.vz, n)
        self.fluid.seepage_forces(s.x, s.z, s.r, n, self.ext_fx, self.ext_fz)
        s.disp_x[:] = 0.0
        s.disp_z[:] = 0.0
        self._wall_at_update = self.wall_x
        self.fluid_seconds += wallclock.perf_counter() - t0

    def advance(self, n_steps: int) -> None:
        """Advance `n_steps` time steps of `dt`; in dpp the fluid is updated on its cadence."""
        if self.fluid is None:
            self._advance_grains(n_steps)
            return
        k = self.update_interval
        while n_steps > 0:
            todo = min(n_steps, k - self._since_update)
            self._advance_grains(todo)
            self._since_update += todo
            n_steps -= todo
            if self._since_update >= k:
                self._update_fluid(self._since_update * self.dt)
                self._since_update = 0

    def advance_drained(self, n_steps: int) -> None:
        """Advance `n_steps` with the pore pressure held at P' = 0 (buoyancy only).

        No fluid update and no seepage force: the limit of an infinitely permeable layer.
        Call `restart_fluid` before coupling again.
        """
        self._advance_grains(n_steps)

    def damp_velocities(self, factor: float) -> None:
        """Multiply every mobile grain's velocity and spin by `factor` (a quench step)."""
        s = self.state
        n = s.n_mobile
        s.vx[:n] *= factor
        s.vz[:n] *= factor
        s.w[:n] *= factor

    def restart_clock(self, t: float = 0.0) -> None:
        """Set the clock to `t` with no steps done; sub-layer velocities average from now."""
        self.t = t
        self.steps_done = 0
        self.mean_velocities()

    def restart_fluid(self) -> None:
        """Set the pore fluid up afresh on the grains as they are: P' = 0, no seepage force.

        With `fluid.water_level: top` the water table moves to the settled surface. φ0, κ0
        and the grid's permeability are measured again on the current packing, the
        compaction source counts displacements from now on, and the fluid's clock restarts
        (in hpp only the water table and the buoyancy are updated).
        """
        if self.spec.fluid.water_level == "top":  # the surface has settled
            self.water_level = self.surface_height()
        if self.mode != "dpp":
            self.refresh_forces()
            return
        self._setup_fluid()
        self.ext_fx[:] = 0.0
        self.ext_fz[:] = 0.0
        self._since_update = 0
        self.refresh_forces()

    def _advance_grains(self, n_steps: int) -> None:
        if n_steps <= 0:
            return
        s = self.state
        ev = self.event
        try:
            out = advance(
                n_steps, self.t, self.dt,
                s.x, s.z, s.vx, s.vz, s.w, s.ax, s.az, s.aw,
                s.r, s.inv_m, s.inv_inertia, s.mass, s.volume, self.ext_fx, self.ext_fz, s.wall_x0,
                s.start, s.nbr, s.xi, self._fn, self._ft,
                s.x_ref, s.z_ref, s.wall_ref, s.disp_x, s.disp_z,
                s.n_mobile, s.width, self.skin, self.kn, self.kt, self.gamma, self.gamma_t, self.mu,
                self.mu_r, GRAVITY,
                self.rho_f, self.water_level,
                ev.code, ev.amplitude, ev.omega, ev.t_start, ev.x_start, ev.rec_t, ev.rec_x,
                numba.get_num_threads(), OVERLAP_LIMIT, self.fluid is not None,
            )  # fmt: skip
        except MemoryError as exc:  # the neighbour grid of a state flung far apart
            flung = (
                f"within the {n_steps} steps from there the grains were flung apart (the "
                "neighbour search ran out of memory)"
            )
            raise InstabilityError(self.instability_message(math.inf, flung)) from exc
        (
            done, self.t, s.start, s.nbr, s.xi, self._fn, self._ft, s.wall_ref, ov, nreb,
            self.wall_x, self.wall_u,
        ) = out  # fmt: skip
        self.max_overlap = max(self.max_overlap, ov)
        self.n_rebuilds += nreb
        self.steps_done += done
        if done < n_steps:
            raise InstabilityError(self.instability_message(ov))

    def instability_message(self, overlap: float, what: str | None = None) -> str:
        """What went wrong, with the time step and its stability bound."""
        tau = None
        if self.fluid is not None:
            tau = drag_relaxation_time(self.spec, self.kappa0, self.phi0_fluid)
        return instability_message(
            self.t, self.dt, self.kn, self.m_min, overlap, what, tau, self.update_interval
        )

    def reset_timers(self) -> None:
        self.fluid_seconds = 0.0
        self.n_rebuilds = 0

    def memory_bytes(self) -> int:
        """Bytes held in per-grain and per-contact arrays of the model."""
        arrays = [v for v in vars(self.state).values() if hasattr(v, "nbytes")]
        arrays += [self._fn, self._ft, self.ext_fx, self.ext_fz]
        return int(sum(a.nbytes for a in arrays))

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

    def mean_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        """Each grain's mean velocity since the previous call (displacement / elapsed time).

        Snapshots of a vibrating packing alias the contact rattling (grain-scale velocity
        fluctuations exceed u_terminal many times over); the interval mean does not. On the
        first call, or when no time has passed, the instantaneous velocities are returned.
        """
        s = self.state
        elapsed = self.t - getattr(self, "_t_mean", self.t)
        if elapsed <= 0.0:
            vx, vz = s.vx.copy(), s.vz.copy()
        else:
            dx = s.x - self._x_mean
            dx -= s.width * np.floor(dx / s.width + 0.5)
            vx = dx / elapsed
            vz = (s.z - self._z_mean) / elapsed
        self._x_mean, self._z_mean, self._t_mean = s.x.copy(), s.z.copy(), self.t
        return vx, vz

    def sample(self, bin_height: float, n_bins: int) -> dict[str, np.ndarray | float]:
        """Sub-layer fields and layer scalars now; `max_overlap` is reset after reading.

        Sub-layer velocities are means over the time since the previous sample.
        """
        s = self.state
        vx_mean, vz_mean = self.mean_velocities()
        solid, count, u_x, u_z = sublayer_fields(
            s.x, s.z, vx_mean, vz_mean, s.r, s.n_mobile, bin_height, n_bins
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
        if self.fluid is not None:
            pressure, gradient = self.fluid.profiles(centres)
            drained = self.fluid.drained_velocity(centres)
        else:
            pressure, gradient, drained = np.zeros(n_bins), np.zeros(n_bins), np.zeros(n_bins)
        mean_porosity = layer_mean_porosity(s.volume, s.n_mobile, s.width, self.d_mean, surface)
        out = {
            "u_sx": u_x,
            "u_sz": u_z,
            "porosity": porosity,
            "shear_stress": shear / area,
            "normal_stress": normal / area,
            "grain_count": count,
            "pressure": pressure,
            "pressure_gradient": gradient,
            "drained_velocity": drained,
            "wall_x": self.wall_x,
            "wall_u": self.wall_u,
            "mean_porosity": mean_porosity,
            "surface_height": surface,
            "kinetic_energy": ke,
            "max_overlap": self.max_overlap,
        }
        self.max_overlap = 0.0
        return out

    # --- checkpoints ---------------------------------------------------------------------
    # composite members, checkpointed by their own rules (not as plain attributes)
    _CHECKPOINT_MEMBERS = ("spec", "state", "event", "fluid")

    def checkpoint_state(self) -> dict:
        """Everything that evolves during a run, to continue it bit for bit.

        Returns
        -------
        dict
            ``grains``: every `GrainState` field (positions, velocities, accelerations,
            displacement accumulators, Verlet references x_ref/z_ref/wall_ref, neighbour list
            start/nbr with tangential histories xi); ``event``: the `WallEvent` fields
            (record arrays included); ``fluid``: `FluidCoupling.state()` or None;
            ``scalars`` and ``arrays``: every other attribute holding a number, string,
            None or array (clock `t`, `steps_done`, `wall_x`/`wall_u`, contact forces
            `_fn`/`_ft`, seepage forces `ext_fx`/`ext_fz`, the fluid cadence
            `_since_update`/`_wall_at_update`, the mean-velocity references
            `_x_mean`/`_z_mean`/`_t_mean`, `max_overlap`, counters). Constants derived from
            the spec are included too; restoring them into a model of the same spec is a
            no-op. All arrays are copies.
        """
        scalars: dict = {}
        arrays: dict = {}
        for name, value in vars(self).items():
            if name in self._CHECKPOINT_MEMBERS:
                continue
            if isinstance(value, np.ndarray):
                arrays[name] = value.copy()
            elif value is None or isinstance(value, bool | int | float | str | np.generic):
                scalars[name] = value
        grains = {
            k: (v.copy() if isinstance(v, np.ndarray) else v)
            for k, v in self.state.to_dict().items()
        }
        event = {
            k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in vars(self.event).items()
        }
        return {
            "grains": grains,
            "event": event,
            "fluid": None if self.fluid is None else self.fluid.state(),
            "scalars": scalars,
            "arrays": arrays,
        }

    def restore_state(self, d: dict) -> None:
        """Continue from `checkpoint_state()` of a model built from the same spec and packing.

        Plain attributes this model has but the checkpointed one had not (e.g. made by a
        later sample) are removed, so the two models agree attribute by attribute; those the
        constructor sets stay (a checkpoint from before an attribute existed keeps the
        constructed value).
        """

        def copied(tree: dict) -> dict:
            return {k: (np.array(v) if isinstance(v, np.ndarray) else v) for k, v in tree.items()}

        self.state = GrainState.from_dict(copied(d["grains"]))
        self.event = WallEvent(**copied(d["event"]))
        if self.fluid is not None:
            self.fluid.load_state(d["fluid"])
        saved = {**d["scalars"], **d["arrays"]}
        for name, value in list(vars(self).items()):
            plain = value is None or isinstance(
                value, np.ndarray | bool | int | float | str | np.generic
            )
            keep = name in self._CHECKPOINT_MEMBERS or name in saved or name in self._constructed
            if plain and not keep:
                delattr(self, name)
        for name, value in d["scalars"].items():
            setattr(self, name, value)
        for name, value in d["arrays"].items():
            setattr(self, name, np.array(value, copy=True))
