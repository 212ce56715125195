"""The peer benchmark: the same settled layer stepped by LAMMPS, for a same-sitting ratio.

LAMMPS ``pair_style gran/hooke/history`` is the same contact law as liqsim's (docs/physics.md
§2): a linear normal spring k_n δ with a dashpot on the effective mass, a tangential spring
k_t ξ on the accumulated slip, capped at μ F_n. The input written here maps liqsim's
parameters one to one:

- ``Kn`` = k_n and ``Kt`` = k_t, both N/m (gran/hooke/history takes k_t as a stiffness,
  not as a ratio to k_n; the ratio k_t/k_n = 2.64 is applied before writing).
- ``gamma_n`` = γ (s⁻¹): LAMMPS's normal damping force is m_eff γ_n v_n, the m_eff
  convention liqsim uses; ``gamma_t`` = 0 and ``dampflag`` = 0 (no tangential dashpot).
  LAMMPS evaluates the dashpot at the half-step velocity, liqsim at the predicted
  end-of-step one, and by default lets it pull a separating pair together; the keyword
  ``limit_damping`` (`input_script`'s option) clamps F_n ≥ 0 as liqsim does. The tangential
  spring history is the same: the half-step slip times Δt (docs/verification.md).
- Wall half-grains are a frozen group (``fix freeze``), so LAMMPS takes m_eff = m_i for a
  grain–wall pair, as liqsim does (the wall has infinite mass); the group is moved by
  ``fix move wiggle`` with the benchmark's sine.
- Gravity is reduced by buoyancy, g (1 − ρ_f/ρ_s): the hpp benchmark's submerged layer
  carries its buoyant weight; LAMMPS has no fluid.
- 2D: ``dimension 2``, liqsim's (x, z) → LAMMPS (x, y), periodic x, a fixed y boundary;
  masses are spheres' (read_data with a density), moment of inertia 0.4 m r² (nve/sphere).
  liqsim's ω is about +y of the (x, z) plane, LAMMPS's about +z of (x, y): ω_z = −ω.
- Skin 0.1 d̄ with a displacement check every step, like liqsim's Verlet list.

LAMMPS is optional: `find_lammps` returns None when no ``lmp``/``lmp_serial`` is installed
(Debian: ``apt-get install lammps openmpi-bin``), and a multi-rank run needs ``mpirun``.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from liqsim.scales import GRAVITY

LAMMPS_NAMES = ("lmp", "lmp_serial", "lmp_mpi")


@dataclass
class PeerResult:
    """One LAMMPS run: grain-steps per second over the timed steps (mobile grains only)."""

    ranks: int
    steps: int
    n_mobile: int
    loop_seconds: float

    @property
    def grain_steps_per_second(self) -> float:
        return self.n_mobile * self.steps / self.loop_seconds


def find_lammps() -> str | None:
    """Path of a LAMMPS executable on PATH, or None."""
    for name in LAMMPS_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def missing_tools(ranks: int) -> str | None:
    """Why the peer cannot run with `ranks` MPI ranks here, or None when it can."""
    if find_lammps() is None:
        return (
            "LAMMPS is not installed (none of " + ", ".join(LAMMPS_NAMES) + " on PATH); "
            "the peer benchmark needs it (Debian: apt-get install lammps openmpi-bin)."
        )
    if ranks > 1 and shutil.which("mpirun") is None:
        return f"mpirun is not on PATH; {ranks} LAMMPS ranks need it (apt-get install openmpi-bin)."
    return None


def lammps_command(lmp: str, ranks: int, *args: str) -> list[str]:
    """The command line running `lmp` with `args` on `ranks` MPI ranks (mpirun above one)."""
    cmd = [lmp, *args]
    return ["mpirun", "--allow-run-as-root", "-np", str(ranks), *cmd] if ranks > 1 else cmd


def lammps_env() -> dict[str, str]:
    """The environment for a LAMMPS run: this one, with one OpenMP thread per rank."""
    return {**os.environ, "OMP_NUM_THREADS": "1"}


def write_data(path: Path, state, height: float | None = None) -> None:
    """Write `data_text` of the grain state to `path`."""
    path.write_text(data_text(state, height))


def data_text(state, height: float | None = None) -> str:
    """LAMMPS ``atom_style sphere`` data file of the grain state: type 1 mobile, type 2 wall.

    `height`: the box top (m); by default 1.5 times the highest mobile grain's top.
    """
    n, nt = state.n_mobile, state.n_total
    if height is None:
        height = float(np.max(state.z[:n] + state.r[:n])) * 1.5
    x, z, r, vx, vz, w = (getattr(state, k).tolist() for k in ("x", "z", "r", "vx", "vz", "w"))
    rho = float(state.density)
    lines = [
        "liqsim settled layer (x, z) -> LAMMPS (x, y)",
        "",
        f"{nt} atoms",
        "2 atom types",
        "",
        f"0.0 {float(state.width)!r} xlo xhi",
        f"{-2.0 * float(state.r[n:].max())!r} {float(height)!r} ylo yhi",
        "-0.5 0.5 zlo zhi",
        "",
        "Atoms # sphere",
        "",
    ]
    for i in range(nt):
        kind = 1 if i < n else 2
        lines.append(f"{i + 1} {kind} {2.0 * r[i]!r} {rho!r} {x[i]!r} {z[i]!r} 0.0")
    lines += ["", "Velocities", ""]
    for i in range(nt):
        lines.append(f"{i + 1} {vx[i]!r} {vz[i]!r} 0.0 0.0 0.0 {-w[i]!r}")
    return "\n".join(lines) + "\n"


def input_script(
    *, kn: float, kt: float, gamma: float, mu: float, dt: float, skin: float, gravity: float,
    amplitude: float, frequency: float, warmup: int, steps: int, limit_damping: bool = False,
    extra: str = "", purpose: str = "benchmark",
) -> str:  # fmt: skip
    """The LAMMPS input: read ``layer.data``, warm up `warmup` steps, time `steps`.

    `limit_damping`: clamp the normal force at zero as liqsim does (LAMMPS's keyword; by
    default gran/hooke/history lets the dashpot pull a separating pair together).
    `extra`: commands (lines) before the runs, e.g. a dump; no warm-up run when `warmup` is
    0; `purpose` names the input in its first line.
    """
    limit = " limit_damping" if limit_damping else ""
    before = "".join(line + "\n" for line in extra.splitlines())
    if warmup > 0:
        before += f"run             {warmup}\n"
    return f"""# liqsim peer {purpose} (written by liqsim.peer)
units           si
dimension       2
boundary        p f p
atom_style      sphere
comm_modify     vel yes
processors      * 1 1
read_data       layer.data
group           mobile type 1
group           wall type 2
neighbor        {skin!r} bin
neigh_modify    delay 0 every 1 check yes exclude type 2 2
pair_style      gran/hooke/history {kn!r} {kt!r} {gamma!r} 0.0 {mu!r} 0{limit}
pair_coeff      * *
fix             frz wall freeze
fix             shk wall move wiggle {amplitude!r} 0.0 0.0 {1.0 / frequency!r}
fix             nve mobile nve/sphere
fix             grav mobile gravity {gravity!r} vector 0.0 -1.0 0.0
fix             e2d all enforce2d
thermo          0
timestep        {dt!r}
{before}run             {steps}
"""


_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def run_lammps(model, ranks: int, steps: int, warmup: int, amplitude: float, frequency: float):
    """Step the model's current layer in LAMMPS on `ranks` MPI ranks; returns a PeerResult."""
    s = model.state
    lmp = find_lammps()
    if lmp is None:
        raise RuntimeError(missing_tools(ranks))
    gravity = GRAVITY * (1.0 - model.rho_f / s.density)
    script = input_script(
        kn=float(model.kn), kt=float(model.kt), gamma=float(model.gamma), mu=float(model.mu),
        dt=float(model.dt), skin=float(model.skin), gravity=float(gravity),
        amplitude=float(amplitude), frequency=float(frequency), warmup=warmup, steps=steps,
    )  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="liqsim-peer-") as tmp:
        d = Path(tmp)
        write_data(d / "layer.data", s)
        (d / "in.bench").write_text(script)
        cmd = lammps_command(lmp, ranks, "-in", "in.bench", "-log", "none", "-screen", "lammps.out")
        proc = subprocess.run(cmd, cwd=d, env=lammps_env(), capture_output=True, text=True)
        out = (d / "lammps.out").read_text() if (d / "lammps.out").is_file() else ""
        loops = _LOOP.findall(out + proc.stdout)
        if proc.returncode != 0 or len(loops) < 2:
            tail = "\n".join((out + proc.stdout + proc.stderr).splitlines()[-15:])
            raise RuntimeError(f"LAMMPS failed (exit {proc.returncode}):\n{tail}")
    seconds, procs, nsteps, _atoms = loops[-1]
    return PeerResult(int(procs), int(nsteps), s.n_mobile, float(seconds))
