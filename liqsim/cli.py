"""The `liqsim` command line (typer): parse, call one function, print. No physics here."""

from __future__ import annotations

import functools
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
):
    """Run a spec and write a NetCDF result file."""
    from liqsim.config import load_spec
    from liqsim.simulation import run as run_simulation

    spec = load_spec(config, set_)
    if spec.model == "front":
        from liqsim.front import run_front

        path = run_front(spec, output)
    else:
        path = run_simulation(spec, output, quiet=quiet)
    typer.echo(str(path))


@app.command()
@user_errors
def prepare(
    config: Annotated[Path, typer.Argument(help="Run spec (YAML).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Packing file (.h5).")],
    set_: SetOpt = None,
):
    """Build a settled packing for a spec and save it (also into the packing cache)."""
    from liqsim.config import load_spec
    from liqsim.grains.packing import load_or_prepare
    from liqsim.output.packing_io import write_packing

    spec = load_spec(config, set_)
    state, info, _ = load_or_prepare(spec, lambda m: typer.echo(m, err=True))
    write_packing(output, state, info, spec)
    typer.echo(
        f"{output}: {info['n_grains']} grains, porosity {info['porosity']:.4f}, "
        f"surface height {info['surface_height']:.4f} m"
    )


@app.command()
@user_errors
def validate(
    config: Annotated[Path, typer.Argument(help="Run spec (YAML).")],
    set_: SetOpt = None,
):
    """Check a spec and print the numbers derived from it."""
    from liqsim.config import derive, load_spec
    from liqsim.config.checks import warnings_for

    spec = load_spec(config, set_)
    d = derive(spec)
    typer.echo(f"spec {config}: ok ({spec.name}, model {spec.model}, mode {spec.fluid.mode})")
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
    for w in warnings_for(spec, d):
        typer.echo(f"warning: {w}", err=True)


def entry() -> None:  # pragma: no cover - console entry for `python -m liqsim`
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
