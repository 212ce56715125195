"""One shaken layer in liqsim and in LAMMPS: does an independent DEM code compact it the same?

Usage: python scripts/peer_compaction.py [--config configs/scene_a_threshold.yaml]
       [--seed 1] [--width W] [--softening 1e-2] [--gamma 0.40] [--frequency 12]
       [--duration 3] [--out runs/peer_compaction] [--set KEY=VALUE ...]

Scene A at the papers' φ0 = 0.434 compacts far less under Γ = 0.25 than the papers report
(docs/reproduction/scene_a.md). This script asks whether that is liqsim's implementation of
the grain dynamics or the model as stated (docs/physics.md §2). It loads the run's packing
(from the packing cache, prepared if missing), shakes it *dry* (no fluid: the question is
the grains alone) in liqsim's model and, from the very same state, in LAMMPS
``gran/hooke/history`` with the same contact law, time step and wall motion
(`liqsim.peer` maps the parameters), and measures both the same way every 0.01 s: the
surface height (`liqsim.grains.diagnostics.layer_scalars`, the result file's
``surface_height``) and the layer's mean porosity (the result file's ``mean_porosity``).

Dry at Γ_dry = Γ ρ_s/(ρ_s − ρ_f) puts the same ratio of horizontal inertial force to
weight on the grains as hpp at Γ (0.40 for hpp's 0.25). Writes ``OUT/peer_compaction.csv``
(t, both codes' surface and porosity), ``OUT/peer_compaction.png`` and prints a table.
Needs LAMMPS (Debian: ``apt-get install lammps``).
"""

from __future__ import annotations

import argparse
import math
import subprocess
import time
from pathlib import Path

import numpy as np

from liqsim import peer
from liqsim.config.loading import load_spec
from liqsim.grains.diagnostics import layer_mean_porosity, layer_scalars
from liqsim.model import Model
from liqsim.preparation import load_or_prepare
from liqsim.scales import GRAVITY

SAMPLE_INTERVAL = 0.01  # s, as the result files
REPORT_TIMES = (0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0)


def layer_measures(x, z, r, volume, n_mobile, width, d_mean):
    """(surface height m, mean porosity) of a grain configuration, as `Model.sample` does."""
    zeros = np.zeros_like(x)
    mass = np.ones_like(x)  # the kinetic energy is not used
    _, surface = layer_scalars(x, z, zeros, zeros, zeros, r, mass, n_mobile, width, d_mean)
    return surface, layer_mean_porosity(volume, n_mobile, width, d_mean, surface)


def forget_history(model: Model) -> None:
    """Drop the tangential spring histories, as a LAMMPS data file (which has none) starts.

    The packing's contacts keep their normal loads; their tangential forces are taken up
    again within a few steps. The accelerations the first step uses are refreshed.
    """
    model.state.xi[:] = 0.0
    model.refresh_forces()


def run_liqsim(model: Model, duration: float, d_mean: float) -> tuple[np.ndarray, float]:
    """Shake the model for `duration`; rows (t, surface, porosity) every SAMPLE_INTERVAL."""
    s = model.state
    per = max(1, round(SAMPLE_INTERVAL / model.dt))
    n = round(duration / (per * model.dt))
    rows = [(0.0, *layer_measures(s.x, s.z, s.r, s.volume, s.n_mobile, s.width, d_mean))]
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        model.advance(per)
        surf, phi = layer_measures(s.x, s.z, s.r, s.volume, s.n_mobile, s.width, d_mean)
        rows.append((k * per * model.dt, surf, phi))
    return np.array(rows), time.perf_counter() - t0


def lammps_script(model: Model, amplitude: float, frequency: float, per: int, n: int) -> str:
    """The LAMMPS input: the peer's contact law with F_n ≥ 0 (``limit_damping``, as liqsim's),
    full gravity, the sine wall, a dump of the centres every `per` steps."""
    # no warm-up run: the shaking starts at once
    dump = (
        f"dump            trj all custom {per} traj.txt id x y mass\n"
        "dump_modify     trj sort id format float %.12g"
    )
    return peer.input_script(
        kn=float(model.kn),
        kt=float(model.kt),
        gamma=float(model.gamma),
        mu=float(model.mu),
        dt=float(model.dt),
        skin=float(model.skin),
        gravity=GRAVITY,
        amplitude=float(amplitude),
        frequency=float(frequency),
        warmup=0,
        steps=per * n,
        limit_damping=True,
        extra=dump,
        purpose="compaction",
    )  # fmt: skip


def run_lammps(model, amplitude, frequency, duration, workdir: Path, d_mean: float, ranks: int):
    """The same shaking in LAMMPS from the model's current state.

    A finished run with the same data file and input in `workdir` is reused, not rerun.

    Returns the rows as `run_liqsim`, LAMMPS's wall seconds and the last frame's grain
    centres (x, z), in liqsim's order.
    """
    lmp = peer.find_lammps()
    if lmp is None:
        raise SystemExit(peer.missing_tools(ranks))
    s = model.state
    per = max(1, round(SAMPLE_INTERVAL / model.dt))
    n = round(duration / (per * model.dt))
    workdir.mkdir(parents=True, exist_ok=True)
    inputs = {
        "layer.data": peer.data_text(s),
        "in.compaction": lammps_script(model, amplitude, frequency, per, n),
    }
    done = workdir / "wall_seconds.txt"
    if done.is_file() and all(
        (workdir / k).is_file() and (workdir / k).read_text() == v for k, v in inputs.items()
    ):  # the same inputs ran to the end before: reuse their trajectory
        wall = float(done.read_text())
    else:
        done.unlink(missing_ok=True)
        for k, v in inputs.items():
            (workdir / k).write_text(v)
        cmd = peer.lammps_command(
            lmp, ranks, "-in", "in.compaction", "-log", "log.lammps", "-screen", "none"
        )
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=workdir, check=True, env=peer.lammps_env())
        wall = time.perf_counter() - t0
        done.write_text(repr(wall))
    rows = []
    x, z = s.x.copy(), s.z.copy()
    for k, frame in enumerate(_frames(workdir / "traj.txt", s.n_total)):
        if k == 0:  # the same grains: LAMMPS's masses are liqsim's (spheres, not discs)
            m = frame[: s.n_mobile, 2]
            worst = float(np.max(np.abs(m / s.mass[: s.n_mobile] - 1.0)))
            if worst > 1e-9:
                raise SystemExit(f"LAMMPS masses differ from liqsim's by up to {worst:.2e}")
        x[:], z[:] = frame[:, 0], frame[:, 1]
        rows.append((k * per * model.dt, *layer_measures(x, z, s.r, s.volume, s.n_mobile,
                                                         s.width, d_mean)))  # fmt: skip
    return np.array(rows), wall, (x, z)


def _frames(path: Path, n_atoms: int):
    """(n_atoms, 3) arrays of x, y, mass per dump frame, in atom-id order."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if line.startswith("ITEM: ATOMS"):
                block = np.loadtxt([f.readline() for _ in range(n_atoms)])
                yield block[np.argsort(block[:, 0])][:, 1:4]


def at(rows: np.ndarray, t: float) -> np.ndarray | None:
    """The row nearest time t, or None past the end."""
    if t > rows[-1, 0] + 1e-9:
        return None
    return rows[int(np.argmin(np.abs(rows[:, 0] - t)))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/scene_a_threshold.yaml")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--width", type=float, default=None)
    ap.add_argument("--softening", type=float, default=1e-2)
    ap.add_argument("--gamma", type=float, default=0.40, help="dry Γ = Aω²/g (0.40 ~ hpp 0.25)")
    ap.add_argument("--frequency", type=float, default=12.0)
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--out", default="runs/peer_compaction")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    a = ap.parse_args()
    omega = 2 * math.pi * a.frequency
    amplitude = a.gamma * GRAVITY / omega**2
    overrides = [f"seed={a.seed}", f"contact.softening={a.softening}", *a.overrides]
    if a.width is not None:
        overrides.append(f"layer.width={a.width}")
    spec = load_spec(a.config, overrides)
    state, _, packing = load_or_prepare(spec, print)
    d_mean = spec.grains.diameter.mean
    out = Path(a.out)
    tag = f"s{a.seed}_soft{a.softening:g}_g{a.gamma:g}_f{a.frequency:g}" + (
        f"_w{a.width:g}" if a.width else ""
    )
    model = Model(spec, state, mode="dry", water_level=0.0)
    event = spec.shaking[0].model_copy(
        update={"waveform": "sine", "amplitude": amplitude, "frequency": a.frequency}
    )
    model.set_event(event)
    forget_history(model)  # both codes start from the same state
    print(f"packing {packing}: {state.n_mobile} grains; dry, A = {amplitude * 1e3:.4g} mm "
          f"at {a.frequency:g} Hz (Γ = {a.gamma:g}), softening {a.softening:g}, "
          f"dt {model.dt:.4g} s")  # fmt: skip
    lam, lam_wall, _ = run_lammps(model, amplitude, a.frequency, a.duration, out / f"lammps_{tag}",
                               d_mean, a.ranks)  # fmt: skip
    print(f"LAMMPS: {lam_wall:.0f} s")
    liq, liq_wall = run_liqsim(model, a.duration, d_mean)
    print(f"liqsim: {liq_wall:.0f} s")
    n = min(len(liq), len(lam))
    table = np.column_stack([liq[:n, 0], liq[:n, 1], liq[:n, 2], lam[:n, 1], lam[:n, 2]])
    np.savetxt(out / f"peer_compaction_{tag}.csv", table, delimiter=",", fmt="%.9g",
               header="t_s,liqsim_surface_m,liqsim_mean_porosity,lammps_surface_m,"
                      "lammps_mean_porosity", comments="")  # fmt: skip
    print("| t (s) | liqsim settlement (mm) | LAMMPS settlement (mm) | liqsim ⟨φ⟩ | LAMMPS ⟨φ⟩ |")
    print("| --- | --- | --- | --- | --- |")
    for t in REPORT_TIMES:
        p, q = at(liq, t), at(lam, t)
        if p is None or q is None:
            continue
        print(f"| {t:g} | {1e3 * (liq[0, 1] - p[1]):.3f} | {1e3 * (lam[0, 1] - q[1]):.3f} | "
              f"{p[2]:.4f} | {q[2]:.4f} |")  # fmt: skip
    _figure(table, out / f"peer_compaction_{tag}.png", tag)


def _figure(table: np.ndarray, path: Path, tag: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    t = table[:, 0]
    ax.plot(t, 1e3 * (table[0, 1] - table[:, 1]), label="liqsim")
    ax.plot(t, 1e3 * (table[0, 3] - table[:, 3]), label="LAMMPS gran/hooke/history", ls="--")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("surface settlement (mm)")
    ax.set_title(f"same packing, dry shaking ({tag})", fontsize=9)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
