"""The `liqsim` command line (typer): parse, call one function, print. No physics here."""

from __future__ import annotations

import functools
import shlex
import sys
from pathlib import Path
from typing import Annotated

import typer

from liqsim import __version__
from liqsim.errors import LiqsimError

app = typer.Typer(
    help="Grain-scale simulation of drained, earthquake-induced soil liquefaction.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def user_errors(func):
    """Print user errors as one paragraph on stderr and exit 2, without a traceback."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except LiqsimError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(2) from None
        except KeyboardInterrupt:
            typer.echo("interrupted", err=True)
            raise typer.Exit(130) from None

    return wrapper


def _version(value: bool):
    if value:
        typer.echo(f"liqsim {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print version.")
    ] = False,
):
    """liqsim: DEM of a shaken saturated granular layer with a pore-pressure continuum."""


SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", help="Override a spec key: key.path=value (lists by index)."),
]


@app.command()
@user_errors
def run(
    config: Annotated[Path, typer.Argument(help="Run spec (YAML).")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Result file.")] = None,
    set_: SetOpt = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress output.")] = False,
    resume: Annotated[
        bool,
        typer.Option("--resume", help="Continue from the checkpoint beside the result file."),
    ] = False,
    force: Annotated[
        bool,
        typer.Option(
            "--force",
            help="Run although the cost or memory estimate exceeds this machine, or start "
            "over although a checkpoint of this spec could be resumed.",
        ),
    ] = False,
):
    """Run a spec and write a NetCDF result file (checkpointed; see docs/reliability.md)."""
    from liqsim.config import load_spec
    from liqsim.simulation import Interrupted, resumable_checkpoint
    from liqsim.simulation import run as run_simulation

    spec = load_spec(config, set_)
    if spec.model == "front":
        from liqsim.front import run_front

        if resume:
            typer.echo("note: front runs have no checkpoints; running from the start", err=True)
        path = run_front(spec, output)
        _say_finished(path, quiet)
        return
    out = output or Path(spec.output.path)
    if not resume and not force:
        from liqsim.config.checks import check_resources
        from liqsim.config.loading import record_motions

        check_resources(spec, out, record_motions(spec))
        ckpt = resumable_checkpoint(spec, out)
        if ckpt is not None:
            raise LiqsimError(
                f"`{ckpt}` holds a checkpoint of this spec: add --resume to continue it, or "
                "--force to start over (the checkpoint and the partial result are replaced)."
            )
    try:
        path = run_simulation(spec, output, quiet=quiet, resume=resume)
    except Interrupted as exc:
        again = ["liqsim", "run", str(config), "--resume"]
        if output is not None:
            again += ["-o", str(output)]
        for item in set_ or []:
            again += ["--set", item]
        typer.echo(f"interrupted: {exc.summary} Resume with: {shlex.join(again)}", err=True)
        raise typer.Exit(128 + exc.signum) from None
    _say_finished(path, quiet)


def _say_finished(path: Path, quiet: bool) -> None:
    """The result path, then (unless quiet) what the run did (liqsim.analysis.report)."""
    typer.echo(str(path))
    if quiet:
        return
    from liqsim.analysis.report import run_report

    try:
        lines = run_report(path)
    except Exception as exc:  # the run succeeded; a failed summary must not fail it
        lines = [f"no summary ({exc}); try `liqsim analyze {path}`"]
    for line in lines:
        typer.echo(f"  {line}")


@app.command()
@user_errors
def prepare(
    config: Annotated[Path, typer.Argument(help="Run spec (YAML).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Packing file (.h5).")],
    set_: SetOpt = None,
):
    """Build a settled packing for a spec and save it (also into the packing cache)."""
    from liqsim.config import load_spec
    from liqsim.output.packing_io import write_packing
    from liqsim.preparation import load_or_prepare, preparation_spec

    spec = load_spec(config, set_)
    state, info, _ = load_or_prepare(spec, lambda m: typer.echo(m, err=True))
    write_packing(output, state, info, preparation_spec(spec))
    typer.echo(
        f"{output}: {info['n_grains']} grains, porosity {info['porosity']:.4f}, "
        f"surface height {info['surface_height']:.4f} m, fingerprint {state.fingerprint()}"
    )
    if "phi0_sublayers" not in info:
        typer.echo("  (a packing from before preparation protocol 2: no interior statistics)")
        return
    if info["phi0_sublayers"]:
        typer.echo(
            f"  interior phi0 over {len(info['phi0_sublayers'])} sub-layers of 2 d_mean: "
            f"min {info['phi0_interior_min']:.4f}, mean {info['phi0_interior_mean']:.4f}, "
            f"max {info['phi0_interior_max']:.4f}"
        )
    else:
        typer.echo("  interior phi0: none (the layer is too thin: 2 + 2 sub-layers left out)")
    typer.echo(
        f"  coordination number {info['coordination']:.3f} contacts per grain "
        f"(rattlers {info['rattler_fraction']:.1%})\n"
        f"  largest Gamma during preparation {info['prep_gamma_max']:.4g}"
    )


def _check_run_inputs(spec) -> None:
    """What a run would refuse at its start: an unknown linear solver, a packing of another
    layer (`load_spec` has checked that the files exist and can be read)."""
    from liqsim.errors import SpecError
    from liqsim.fluid.solvers import solver_names

    if spec.fluid.linear_solver not in solver_names():
        raise SpecError(
            "fluid.linear_solver",
            spec.fluid.linear_solver,
            f"Allowed: {', '.join(solver_names())}.",
        )
    if spec.model == "dem" and spec.layer.packing:
        from liqsim.output.packing_io import read_packing
        from liqsim.preparation import check_compatible

        try:
            state, _ = read_packing(spec.layer.packing)
        except LiqsimError as exc:
            raise SpecError(
                "layer.packing", spec.layer.packing, f"{exc} Write one with `liqsim prepare`."
            ) from None
        check_compatible(spec, state, Path(spec.layer.packing))


def _checked_derive(spec):
    """What `validate` computes for one spec: the start-of-run checks, the records, the
    derived numbers and their warnings; returns (records, derived, warnings)."""
    from liqsim.config import derive
    from liqsim.config.checks import warnings_for
    from liqsim.config.loading import record_motions

    _check_run_inputs(spec)
    records = record_motions(spec)
    d = derive(spec, records=records)
    return records, d, list(warnings_for(spec, d))


# top-level keys that only a sweep spec has (docs/sweeps.md); a run spec has none of them
SWEEP_ONLY_KEYS = ("base", "cases", "grid", "out_dir")


def _is_sweep(data: dict) -> bool:
    """A sweep spec names a base or cases; `grid` or `out_dir` alone count when no run-spec
    section is there (a run spec with a stray `grid:` stays a run spec and is refused as
    one)."""
    from liqsim.config.schema import RunSpec

    if "base" in data or "cases" in data:
        return True
    return any(k in data for k in SWEEP_ONLY_KEYS) and not any(
        k in data for k in RunSpec.model_fields
    )


def _validate_sweep_file(path: Path) -> None:
    """`validate` for a sweep spec: every case's mode, cost estimate and warnings, or (exit
    2, one error paragraph) every invalid case with its reason."""
    from liqsim.sweep import load_sweep

    sweep = load_sweep(path)
    lines, bad, warned = [], [], []
    total = 0.0
    for case in sweep.cases:
        if case.spec is None:
            bad.append(case.error)
            continue
        spec = case.spec
        try:
            _, d, warns = _checked_derive(spec)
        except LiqsimError as exc:
            bad.append(f"case `{case.id}`: {exc}")
            continue
        total += d.est_wall_seconds
        lines.append(
            f"  {case.id}: ok (model {spec.model}, mode {spec.fluid.mode}, "
            f"{d.simulated_time:.4g} s simulated, estimated wall ~{d.est_wall_seconds / 60:.3g}"
            " min)"
        )
        warned += [f"case `{case.id}`: {w}" for w in warns]
    if bad:
        raise LiqsimError(
            f"sweep `{path}`: {len(bad)} of {len(sweep.cases)} case(s) invalid. " + " ".join(bad)
        )
    typer.echo(
        f"sweep {path}: {len(sweep.cases)} case(s), base {sweep.base}, results in {sweep.out_dir}"
    )
    for line in lines:
        typer.echo(line)
    typer.echo(f"  estimated wall time of all cases: ~{total / 3600:.3g} h")
    for w in warned:
        typer.echo(f"warning: {w}", err=True)


@app.command()
@user_errors
def validate(
    config: Annotated[Path, typer.Argument(help="Run spec (YAML).")],
    set_: SetOpt = None,
):
    """Check a spec and its input files and print the numbers derived from them.

    A sweep spec (keys `base`, `cases` or `grid`) is checked case by case instead.
    """
    from liqsim.config import load_spec
    from liqsim.config.loading import read_yaml
    from liqsim.records import STANDARD_GRAVITY

    data = read_yaml(config)
    if _is_sweep(data):
        if set_:
            raise LiqsimError(
                f"`--set` applies to a run spec; `{config}` is a sweep spec (keys `base`, "
                "`cases`/`grid`): put the override into its cases or its base spec."
            )
        _validate_sweep_file(config)
        return
    spec = load_spec(config, set_)
    records, d, warns = _checked_derive(spec)
    typer.echo(f"spec {config}: ok ({spec.name}, model {spec.model}, mode {spec.fluid.mode})")
    if spec.model == "dem":
        from liqsim.config.fidelity import validate_lines

        for line in validate_lines(spec):
            typer.echo(f"  {line}")
    for k, rec in enumerate(records):
        if rec is None:
            continue
        ev = spec.shaking[k]
        cut = (
            ""
            if ev.start is None and ev.end is None
            else f", window {'first sample' if ev.start is None else f'{ev.start} s'} to "
            f"{'last sample' if ev.end is None else f'{ev.end} s'}"
        )
        typer.echo(
            f"  shaking.{k}: {rec.source} {rec.quantity} record {Path(ev.file).name}: "
            f"{rec.n_samples} samples at {rec.sample_step:.6g} s{cut}, scale {rec.scale:.6g}"
        )
        used = rec.duration if ev.duration is None else min(ev.duration, rec.duration)
        rows_k = [
            ("duration", rec.duration, "s"),
            ("duration used (capped by `duration`)", used, "s") if used != rec.duration else None,
            ("PGA", rec.pga, f"m/s^2 ({rec.pga / STANDARD_GRAVITY:.4g} g)"),
            ("PGV (wall)", rec.pgv, "m/s"),
            ("PGD (wall)", rec.pgd, "m"),
            ("Arias intensity", rec.arias, "m/s"),
            ("baseline offset removed", rec.baseline_offset, "m/s^2"),
        ]
        for row in filter(None, rows_k):
            label, value, unit = row
            typer.echo(f"    {label:<34} {value:.6g} {unit}")
    rows = [
        ("t_col (smallest grain)", d.t_col, "s"),
        ("dt", d.dt, "s"),
        ("contact damping gamma (on m_eff)", d.damping, "1/s"),
        ("restitution (mean grains)", d.restitution, ""),
        ("contact duration (mean grains)", d.contact_duration, "s"),
        ("grains (estimate)", d.n_grains, ""),
        ("phi0 (nominal until prepared)", d.phi0, ""),
        ("kappa0", d.kappa0, "m^2"),
        ("alpha (Kozeny-Carman)", d.alpha, ""),
        ("u_terminal", d.u_terminal, "m/s"),
        ("Deborah number", d.deborah, ""),
        ("shear resonance f0 (estimate)", d.shear_resonance, "Hz"),
        ("f0 / highest shaking frequency", d.resonance_ratio, ""),
        ("pressure diffusivity D", d.diffusivity, "m^2/s"),
        ("explicit pressure dt limit", d.explicit_dt_limit, "s"),
        ("simulated time", d.simulated_time, "s"),
        ("steps", d.steps, ""),
        ("grain-steps", d.grain_steps, ""),
        ("estimated wall time", d.est_wall_seconds, "s"),
    ]
    for label, value, unit in rows:
        shown = "n/a" if value is None else (f"{value:.4g}" if isinstance(value, float) else value)
        typer.echo(f"  {label:<36} {shown} {unit}".rstrip())
    for w in warns:
        typer.echo(f"warning: {w}", err=True)


@app.command()
@user_errors
def analyze(
    result: Annotated[Path, typer.Argument(help="Result file (NetCDF).")],
    json_path: Annotated[
        Path | None, typer.Option("--json", help="Write the summary here.")
    ] = None,
    plots: Annotated[Path | None, typer.Option("--plots", help="Folder for PNG figures.")] = None,
):
    """Find the compaction front and liquefaction indicators; compare with the drained theory."""
    from liqsim.analysis import analyze_file

    summary = analyze_file(result, json_path=json_path, plots_dir=plots)
    keys = ("classification", "liquefied", "front_velocity", "front_velocity_theory",
            "front_velocity_ratio", "t_i", "t_f", "t_e", "phi0", "phi_c", "delta_phi",
            "delta_phi_error", "delta_phi_status", "delta_phi_balance", "settlement",
            "u_terminal", "settling_velocity", "max_pressure_ratio", "deborah")  # fmt: skip
    for k in keys:
        if k in summary:
            v = summary[k]
            shown = f"{v:.4g}" if isinstance(v, float) else v
            typer.echo(f"  {k:<24} {shown}")
    if summary.get("delta_phi_warning"):
        typer.echo(f"warning: {summary['delta_phi_warning']}")
    if json_path:
        typer.echo(f"summary written to {json_path}")


@app.command()
@user_errors
def bench(
    scene: Annotated[str, typer.Option("--scene", help="scene_a, scene_b or tiny.")] = "scene_a",
    mode: Annotated[str, typer.Option("--mode", help="dry, hpp or dpp.")] = "hpp",
    steps: Annotated[int, typer.Option("--steps", min=1, help="Timed steps.")] = 20000,
    json_path: Annotated[Path | None, typer.Option("--json", help="Write results here.")] = None,
    softening: Annotated[
        float, typer.Option("--softening", min=1e-6, max=1.0, help="contact.softening.")
    ] = 1.0,
    scaling: Annotated[
        bool, typer.Option("--scaling", help="Sweep N from 1e3 to 1e5 grains (wider layers).")
    ] = False,
    peer: Annotated[
        bool,
        typer.Option("--peer", help="Time LAMMPS on the same layer, back to back (hpp)."),
    ] = False,
    threads: Annotated[
        str, typer.Option("--threads", help="With --peer: thread/rank counts, e.g. 1,2.")
    ] = "1,2",
    repeats: Annotated[
        int, typer.Option("--repeats", min=1, help="With --peer: alternations per count.")
    ] = 3,
):
    """Measure grain-steps per second on a settled packing (see docs/performance.md)."""
    import json

    from liqsim.bench import bench as run_bench
    from liqsim.bench import scaling_study

    if mode not in ("dry", "hpp", "dpp"):
        raise LiqsimError(f"Invalid value for `--mode`: {mode!r}. Allowed: dry, hpp, dpp.")
    if peer:
        _bench_peer(scene, steps, threads, repeats, json_path)
        return
    if scaling:
        results = scaling_study(mode, steps)
    else:
        results = [run_bench(scene, mode, steps, softening=softening)]
    out = [r.as_dict() for r in results]
    for r in out:
        typer.echo(
            f"{r['scene']:<10} {r['mode']:<4} N={r['n_grains']:<7} threads={r['threads']} "
            f"{r['grain_steps_per_second']:.3g} grain-steps/s, "
            f"fluid {100 * r['fluid_fraction']:.1f}%, "
            f"{r['simulated_seconds_per_hour']:.3g} simulated s per wall hour"
        )
    if json_path:
        json_path.write_text(json.dumps(out[0] if len(out) == 1 else out, indent=2))


def _bench_peer(scene: str, steps: int, threads: str, repeats: int, json_path) -> None:
    import json

    from liqsim import peer
    from liqsim.bench import peer_comparison

    try:
        counts = tuple(int(t) for t in threads.split(","))
    except ValueError:
        counts = ()
    if not counts or min(counts) < 1:
        raise LiqsimError(
            f"Invalid value for `--threads`: {threads!r}. Allowed: comma-separated positive "
            "integers, e.g. 1,2."
        )
    why = peer.missing_tools(max(counts))
    if why:
        typer.echo(f"peer benchmark skipped: {why}")
        return
    rows = peer_comparison(scene, steps, threads=counts, repeats=repeats)
    for r in rows:
        typer.echo(
            f"{scene} hpp N={r.n_grains} threads/ranks={r.threads}: liqsim {r.liqsim:.3g}, "
            f"LAMMPS {r.lammps:.3g} grain-steps/s, ratio {r.ratio:.2f} "
            f"(best of {repeats}; median of the {repeats} back-to-back pairs "
            f"{r.pair_ratio_median:.2f}; load {r.load_average:.1f})"
        )
    if json_path:
        json_path.write_text(json.dumps([r.as_dict() for r in rows], indent=2))


@app.command()
@user_errors
def sweep(
    sweep_file: Annotated[Path, typer.Argument(help="Sweep spec (YAML), see docs/sweeps.md.")],
    workers: Annotated[
        int | None,
        typer.Option("--workers", min=1, help="Local worker processes (default 1)."),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="Dask distributed scheduler address (tcp://...)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Skip cases whose result file is complete.")
    ] = False,
):
    """Run every case of a sweep spec and write one result file per case plus summary.csv."""
    from liqsim.sweep import run_sweep

    result = run_sweep(
        sweep_file,
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        progress=lambda m: typer.echo(m, err=True),
    )
    n = len(result.rows)
    typer.echo(
        f"{result.summary_path}: {n} case(s), {len(result.ran)} run, "
        f"{len(result.skipped)} skipped (complete), {len(result.failed)} failed"
    )
    if result.failed:
        typer.echo(f"failed: {', '.join(result.failed)} (errors in summary.csv)", err=True)
        raise typer.Exit(1)


@app.command()
@user_errors
def check(
    result: Annotated[Path, typer.Argument(help="Result file (NetCDF).")],
    partial: Annotated[
        bool, typer.Option("--partial", help="Accept completed = 0 (an interrupted run).")
    ] = False,
):
    """Check a result file against the result-file contract: exit 0 ('ok') or 1 (problems)."""
    from liqsim.output.contract import contract_problems

    problems = contract_problems(result, partial=partial)
    for line in problems:
        typer.echo(f"{result}: {line}")
    if problems:
        raise typer.Exit(1)
    typer.echo("ok")


def entry() -> None:  # pragma: no cover - console entry for `python -m liqsim`
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
