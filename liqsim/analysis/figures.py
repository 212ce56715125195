"""PNG figures of an analysis (matplotlib Agg canvas, no pyplot state, labelled SI axes)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from liqsim.analysis.smoothing import high_pass, time_mean
from liqsim.errors import LiqsimError

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from liqsim.analysis.results import Analysis

TIME_LABEL = "time t (s)"
HEIGHT_LABEL = "height z (m)"


def _figure(nrows: int = 1, height: float = 4.0) -> tuple[Figure, list[Axes]]:
    fig = Figure(figsize=(8.0, height * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(nrows, 1, k + 1) for k in range(nrows)]
    return fig, axes


def _overlay(ax: Axes, analysis: Analysis, legend: bool = True, front: str = "w") -> None:
    """Front trajectory, fitted lines, surface and event bounds on a depth-time map."""
    rec = analysis.record
    ax.plot(rec.time, rec.surface_height, color="k", lw=1.0, label="surface")
    ax.plot(rec.time, analysis.front_height, color=front, lw=1.2, label="front $z_f(t)$")
    fit = analysis.front_fit_curve()
    if np.isfinite(fit).any():
        ax.plot(rec.time, fit, color="r", lw=1.5, ls="--", label="fit over $[t_i, t_f]$")
    for ev in analysis.schedule:
        if ev.is_shaking:
            ax.axvline(ev.start, color="0.6", lw=0.8, ls=":")
            ax.axvline(ev.end, color="0.6", lw=0.8, ls=":")
    ax.set_xlim(rec.time[0], rec.time[-1])
    ax.set_ylim(rec.z[0] - 0.5 * rec.dz, rec.z[-1] + 0.5 * rec.dz)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(HEIGHT_LABEL)
    if legend:
        ax.legend(loc="upper right", fontsize="small", framealpha=0.7)


def _map(ax: Axes, analysis: Analysis, field: np.ndarray, label: str, **kw) -> None:
    rec = analysis.record
    mesh = ax.pcolormesh(rec.time, rec.z, field.T, shading="nearest", rasterized=True, **kw)
    ax.figure.colorbar(mesh, ax=ax, label=label)


def settling_map(analysis: Analysis, ax: Axes) -> None:
    """Smoothed normalised settling velocity -u_sz/u_szC with the front."""
    _map(
        ax,
        analysis,
        analysis.settling,
        r"$-u_{sz}/u_{szC}$ (smoothed, 1)",
        vmin=-0.25,
        vmax=1.25,
        cmap="viridis",
    )
    _overlay(ax, analysis)
    ax.set_title("normalised settling velocity and compaction front")


def horizontal_velocity_maps(analysis: Analysis, axes: list[Axes]) -> None:
    """u_sx, and its oscillation amplitude over the wall's (shear-wave transmission)."""
    rec, opt = analysis.record, analysis.options
    finite = rec.u_sx[np.isfinite(rec.u_sx)]
    vmax = float(np.percentile(np.abs(finite), 99)) if finite.size else 1.0
    vmax = vmax if vmax > 0 else 1.0
    _map(axes[0], analysis, rec.u_sx, r"$u_{sx}$ (m/s)", vmin=-vmax, vmax=vmax, cmap="RdBu_r")
    _overlay(axes[0], analysis, front="tab:green")
    axes[0].set_title("horizontal grain velocity")
    hp = high_pass(rec.u_sx, rec.time, opt.time_window)
    rms = np.sqrt(time_mean(hp**2, rec.time, opt.time_window, causal=False))
    wall = np.sqrt(
        time_mean(
            high_pass(rec.wall_u, rec.time, opt.time_window) ** 2,
            rec.time,
            opt.time_window,
            causal=False,
        )
    )
    shaking = wall > 0.1 * (float(np.nanmax(wall)) if np.isfinite(wall).any() else 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        amp = rms / np.where(shaking, wall, np.nan)[:, None]
    _map(
        axes[1],
        analysis,
        amp,
        "oscillation amplitude / wall's (1)",
        vmin=0.0,
        vmax=1.5,
        cmap="magma",
    )
    _overlay(axes[1], analysis, legend=False, front="tab:cyan")
    axes[1].set_title("horizontal-velocity amplitude relative to the wall (blank: wall at rest)")


def pressure_ratio_map(analysis: Analysis, ax: Axes) -> None:
    """Smoothed P'/sigma0 (guarded near the surface) with the front."""
    rec = analysis.record
    _map(
        ax,
        analysis,
        analysis.pressure_ratio,
        r"$P'/\sigma_0$ (smoothed, 1)",
        vmin=0.0,
        vmax=1.2,
        cmap="cividis",
    )
    _overlay(ax, analysis, front="magenta")
    title = "pressure ratio"
    if not rec.pressure_available:
        title += " (P' is zero in this hpp/dry run)"
    ax.set_title(title)


def pressure_profiles_plot(analysis: Analysis, ax: Axes) -> None:
    """Measured P'(z) at the profile times beside the two-segment drained theory."""
    prof = analysis.profiles
    z = np.asarray(analysis.record.z)
    ax.plot(analysis.record.sigma0, z, color="k", ls="--", lw=1.0, label=r"$\sigma_0(z)$")
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for k, t in enumerate(prof.get("times", [])):
        c = colors[k % len(colors)]
        ax.plot(prof["measured"][k], z, "o", ms=3, color=c, label=f"measured, t = {t:.2f} s")
        if prof["theory"][k] is not None:
            ax.plot(prof["theory"][k], z, "-", color=c, lw=1.5, label=f"theory, t = {t:.2f} s")
    ax.set_xlabel("dynamic pore pressure P' (Pa)")
    ax.set_ylabel(HEIGHT_LABEL)
    ax.set_title("P'(z): measured (smoothed) and drained two-segment theory")
    ax.legend(fontsize="small")


def pressure_depths_plot(analysis: Analysis, ax: Axes) -> None:
    """P'(t) at three heights with sigma0 at those heights."""
    rec, opt = analysis.record, analysis.options
    smooth = time_mean(rec.pressure, rec.time, opt.time_window, causal=False)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for k, frac in enumerate(opt.probe_fractions):
        j = int(np.argmin(np.abs(rec.z - frac * rec.layer_height)))
        c = colors[k % len(colors)]
        ax.plot(rec.time, rec.pressure[:, j], color=c, lw=0.4, alpha=0.5)
        ax.plot(rec.time, smooth[:, j], color=c, lw=1.5, label=f"z = {rec.z[j]:.3f} m")
        ax.axhline(rec.sigma0[j], color=c, ls="--", lw=0.8)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel("dynamic pore pressure P' (Pa)")
    ax.set_title(r"P' at three heights (dashed: $\sigma_0$ there)")
    ax.legend(fontsize="small")


def settlement_plot(analysis: Analysis, ax: Axes) -> None:
    """Settlement curve with the two-segment fits and t_e."""
    rec = analysis.record
    ax.plot(rec.time, 1e3 * rec.settlement, color="k", lw=1.0, label="settlement")
    for ev in analysis.events:
        curve = ev.settlement.curve(rec.time)
        if np.isfinite(curve).any():
            ax.plot(rec.time, 1e3 * curve, color="r", ls="--", lw=1.2)
        if ev.settlement.t_e is not None:
            ax.axvline(ev.settlement.t_e, color="r", lw=0.8, ls=":")
            ax.annotate(
                r"$t_e$",
                (ev.settlement.t_e, 0.0),
                xycoords=("data", "axes fraction"),
                xytext=(3, 5),
                textcoords="offset points",
                color="r",
            )
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel("settlement (mm)")
    ax.set_title("settlement and two-segment fit (t_e: compaction slows)")


def front_plot(analysis: Analysis, ax: Axes) -> None:
    """Front trajectories (centred and online) with the fitted lines and t_i, t_f."""
    rec = analysis.record
    ax.plot(rec.time, rec.surface_height, color="k", lw=1.0, label="surface")
    ax.plot(rec.time, analysis.front_height, color="tab:blue", lw=1.2, label="front (centred)")
    ax.plot(
        rec.time,
        analysis.front_height_online,
        color="tab:blue",
        lw=0.8,
        ls=":",
        label="front (online, causal)",
    )
    ax.plot(rec.time, analysis.front_fit_curve(), color="r", ls="--", lw=1.5, label="fit")
    for ev in analysis.events:
        if ev.fit.found:
            ax.plot([ev.fit.t_i, ev.fit.t_f], [ev.fit.z_start, ev.fit.z_end], "rs", ms=4)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(HEIGHT_LABEL)
    ax.set_ylim(0.0, 1.1 * max(float(np.nanmax(rec.surface_height)), rec.layer_height))
    ax.set_title("compaction front ($t_i$, $t_f$ marked)")
    ax.legend(fontsize="small")


def make_figures(analysis: Analysis, plots_dir: str | Path) -> list[Path]:
    """Write every figure of an analysis as PNG into `plots_dir`.

    Parameters
    ----------
    analysis : Analysis
        From `liqsim.analysis.analyze`.
    plots_dir : str or Path
        Created if missing.

    Returns
    -------
    list of Path
        settling_velocity.png, horizontal_velocity.png, pressure_ratio.png,
        pressure_profiles.png, pressure_depths.png, settlement.png, front.png.
    """
    out = Path(plots_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise LiqsimError(f"Could not create the plots directory `{out}`: {exc}.") from None
    jobs = (
        ("settling_velocity.png", 1, lambda axes: settling_map(analysis, axes[0])),
        ("horizontal_velocity.png", 2, lambda axes: horizontal_velocity_maps(analysis, axes)),
        ("pressure_ratio.png", 1, lambda axes: pressure_ratio_map(analysis, axes[0])),
        ("pressure_profiles.png", 1, lambda axes: pressure_profiles_plot(analysis, axes[0])),
        ("pressure_depths.png", 1, lambda axes: pressure_depths_plot(analysis, axes[0])),
        ("settlement.png", 1, lambda axes: settlement_plot(analysis, axes[0])),
        ("front.png", 1, lambda axes: front_plot(analysis, axes[0])),
    )
    written = []
    for name, rows, draw in jobs:
        fig, axes = _figure(rows)
        draw(axes)
        path = out / name
        try:
            fig.savefig(path, dpi=110)
        except OSError as exc:
            raise LiqsimError(f"Could not write the figure `{path}`: {exc}.") from None
        written.append(path)
    return written
