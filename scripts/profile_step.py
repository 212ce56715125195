"""Where a step's time goes: contact search, forces, integration, fluid phases, output.

Usage: python scripts/profile_step.py [--scene scene_a] [--mode dpp] [--steps 20000]
Prints a markdown table (docs/performance.md).
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from liqsim.bench import prepared_state, scene_spec
from liqsim.grains.kernels import forces_once
from liqsim.grains.neighbors import build_neighbor_list
from liqsim.model import Model
from liqsim.preparation import fill_fluid


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="scene_a")
    ap.add_argument("--mode", default="dpp")
    ap.add_argument("--steps", type=int, default=20000)
    args = ap.parse_args()
    spec = scene_spec(args.scene, args.mode)
    state = prepared_state(spec)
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
    # one force evaluation (single thread) and its threaded share estimate
    n = s.n_total
    fx, fz, tq = np.empty(n), np.empty(n), np.empty(n)
    xi = s.xi.copy()
    reps = 200
    t0 = time.perf_counter()
    for _ in range(reps):
        forces_once(
            s.x, s.z, s.vx, s.vz, s.w, s.r, s.inv_m, s.mass, s.volume, model.ext_fx,
            model.ext_fz, s.start, s.nbr, xi, model._fn, model._ft, s.n_mobile, s.width,
            model.kn, model.kt, model.gamma, model.mu, model.dt, 9.81, model.rho_f,
            model.water_level, fx, fz, tq, 1,
        )  # fmt: skip
    t_force_serial = (time.perf_counter() - t0) / reps
    # output: one sample
    t0 = time.perf_counter()
    for _ in range(10):
        model.sample(2 * model.d_mean, 16)
    t_sample = (time.perf_counter() - t0) / 10
    fluid = model.fluid.timings if model.fluid is not None else {}
    dem = total - model.fluid_seconds
    rows = [
        ("contact search (rebuilds)", rebuilds * t_build),
        ("DEM forces + integration + wall", dem - rebuilds * t_build),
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
    threads = numba.get_num_threads()
    print(f"scene {args.scene}, mode {args.mode}, N = {s.n_mobile}, steps {args.steps}, "
          f"threads {threads}, update_interval {model.update_interval}")  # fmt: skip
    print(f"wall {total:.2f} s, {s.n_mobile * args.steps / total:.3g} grain-steps/s, "
          f"fluid share {model.fluid_seconds / total:.1%}, rebuilds {rebuilds}")  # fmt: skip
    print(f"single-thread force evaluation {1e6 * t_force_serial:.0f} us "
          f"({s.n_mobile / t_force_serial:.3g} grains/s)")  # fmt: skip
    print("| phase | seconds | share |")
    print("| --- | --- | --- |")
    for name, v in rows:
        print(f"| {name} | {v:.3f} | {v / grand:.1%} |")


if __name__ == "__main__":
    main()
