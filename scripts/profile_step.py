"""Where a step's time goes: contact search, forces, integration, fluid phases, output.

Usage: python scripts/profile_step.py [--scene scene_a] [--mode dpp] [--steps 20000]
                                      [--softening 1e-3]
Prints a markdown table (docs/performance.md). The DEM step is split into forces and
integration by timing the force evaluation alone (same thread count, same neighbour list)
and subtracting it from the stepping time; rebuilds are timed alone too.
"""

from __future__ import annotations

import argparse
import os
import time

import numba
import numpy as np

from liqsim.bench import prepared_state, scene_spec
from liqsim.grains.kernels import MIN_GRAINS_PER_THREAD, chunk_plan, compute_forces
from liqsim.grains.neighbors import build_neighbor_list
from liqsim.model import Model
from liqsim.preparation import fill_fluid


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="scene_a")
    ap.add_argument("--mode", default="dpp")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--softening", type=float, default=1.0)
    args = ap.parse_args()
    spec = scene_spec(args.scene, args.mode, softening=args.softening)
    state = prepared_state(scene_spec(args.scene, args.mode))
    model = Model(spec, state)
    if model.mode != "dry":
        fill_fluid(model, spec)
    model.set_event(spec.shaking[0])
    model.advance(2000)
    model.reset_timers()
    if model.fluid is not None:
        for k, v in model.fluid.timings.items():
            model.fluid.timings[k] = 0 if isinstance(v, int) else 0.0
    t0 = time.perf_counter()
    model.advance(args.steps)
    total = time.perf_counter() - t0
    rebuilds = model.n_rebuilds
    s = state
    # contact search: one rebuild, timed alone
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        build_neighbor_list(s.x, s.z, s.r, s.n_mobile, s.width, model.skin, s.start, s.nbr, s.xi)
    t_build = (time.perf_counter() - t0) / reps
    # one force evaluation, as `advance` runs it (same chunks and threads)
    n = s.n_total
    fx, fz, tq = np.empty(n), np.empty(n), np.empty(n)
    xi = s.xi.copy()
    threads = numba.get_num_threads()
    n_chunks = threads if s.n_mobile >= MIN_GRAINS_PER_THREAD * threads else 1
    bounds, cross = chunk_plan(s.start, s.nbr, s.n_mobile, n_chunks)
    k = s.nbr.shape[0]
    scratch = [np.zeros(k) for _ in range(3)]
    reps = 2000

    def force_loop(count: int) -> float:
        t0 = time.perf_counter()
        for _ in range(count):
            compute_forces(
                s.x, s.z, s.vx, s.vz, s.w, s.vx, s.vz, s.w, s.r, s.inv_m, s.mass, s.volume,
                model.ext_fx, model.ext_fz, s.start, s.nbr, xi, model._fn, model._ft, bounds, cross,
                *scratch, s.n_mobile, s.width, model.kn, model.kt, model.gamma, model.gamma_t,
                model.mu, model.mu_r, model.dt, 9.81, model.rho_f, model.water_level, fx, fz, tq,
                n_chunks > 1, False,
            )  # fmt: skip
        return (time.perf_counter() - t0) / count

    force_loop(10)
    t_force = min(force_loop(reps) for _ in range(3))
    # output: one sample
    t0 = time.perf_counter()
    for _ in range(10):
        model.sample(2 * model.d_mean, 16)
    t_sample = (time.perf_counter() - t0) / 10
    fluid = model.fluid.timings if model.fluid is not None else {}
    dem = total - model.fluid_seconds
    t_forces = min(t_force * args.steps, dem - rebuilds * t_build)
    rows = [
        ("contact search (rebuilds)", rebuilds * t_build),
        ("DEM forces (pair loop, cross-chunk reactions)", t_forces),
        ("DEM integration (kick/drift, wall, skin check)", dem - rebuilds * t_build - t_forces),
    ]
    for k in ("transfer", "coefficients", "solve", "gradient", "seepage"):
        if k in fluid:
            rows.append((f"fluid: {k}", fluid[k]))
    other = model.fluid_seconds - sum(
        fluid.get(k, 0.0) for k in ("transfer", "coefficients", "solve", "gradient", "seepage")
    )
    if model.fluid is not None:
        rows.append(("fluid: coupling overhead", other))
    interval = spec.output.interval / model.dt
    rows.append(("output sampling (per 0.01 s)", t_sample * args.steps / interval))
    grand = sum(v for _, v in rows)
    print(f"scene {args.scene}, mode {args.mode}, softening {args.softening:g}, "
          f"N = {s.n_mobile}, steps {args.steps}, dt {model.dt:.3g} s, threads {threads}, "
          f"update_interval {model.update_interval}")  # fmt: skip
    print(f"wall {total:.2f} s, {s.n_mobile * args.steps / total:.3g} grain-steps/s, "
          f"fluid share {model.fluid_seconds / total:.1%}, rebuilds {rebuilds}")  # fmt: skip
    print(
        f"force evaluation {1e6 * t_force:.0f} us on {n_chunks} chunk(s) "
        f"({s.n_mobile / t_force:.3g} grains/s); load average {os.getloadavg()[0]:.1f}"
    )
    print("| phase | seconds | share |")
    print("| --- | --- | --- |")
    for name, v in rows:
        print(f"| {name} | {v:.3f} | {v / grand:.1%} |")


if __name__ == "__main__":
    main()
