"""FluidCoupling end to end on grain lattices: sources, drained gradient, balance, state."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import FluidCoupling, UnstableTimeStepError, kozeny_carman, make_grid

D_GRAIN = 0.01
BETA, ETA, ALPHA = 4.5e-10, 1.0e-3, 1.0e-5
INTERVAL = 1.0e-4  # s


def lattice(width: float, height: float):
    """Square lattice of touching grains on z = k d ≤ height; the k = 0 row is the wall."""
    xs = (np.arange(round(width / D_GRAIN)) + 0.5) * D_GRAIN
    zs = np.arange(1, int(height / D_GRAIN + 1e-9) + 1) * D_GRAIN
    xm, zm = (a.ravel() for a in np.meshgrid(xs, zs))
    x = np.concatenate([xm, xs])
    z = np.concatenate([zm, np.zeros_like(xs)])
    return x, z, np.full(x.size, D_GRAIN / 2), xm.size


def coupling(scheme: str = "quasi_static", height: float = 0.2, **kw) -> tuple:
    grid = make_grid(0.2, height, 0.02, D_GRAIN)
    c = FluidCoupling(grid, compressibility=BETA, viscosity=ETA, alpha=ALPHA, scheme=scheme, **kw)
    return (c, *lattice(0.2, height - D_GRAIN))  # top grain row one diameter below water


def test_packing_at_rest_or_shaken_rigidly_makes_no_pressure() -> None:
    """No motion, or every grain (wall included) translating horizontally together: P' = 0
    and zero seepage force, to round-off."""
    c, x, z, r, nm = coupling("backward_euler")
    zero = np.zeros_like(x)
    c.update(INTERVAL, x, z, r, zero, zero, None, None, nm)
    assert np.all(c.pressure == 0.0)
    c.update(INTERVAL, x, z, r, np.full_like(x, 3e-6), zero, None, None, nm)
    assert np.max(np.abs(c.pressure)) < 1e-9
    fx, fz = np.ones_like(x), np.ones_like(x)
    c.seepage_forces(x, z, r, nm, fx, fz)
    assert np.max(np.abs(fx)) < 1e-15 and np.max(np.abs(fz)) < 1e-15


@pytest.mark.parametrize("scheme", ["quasi_static", "backward_euler"])
def test_uniform_settling_gives_the_drained_gradient(scheme: str) -> None:
    """Mobile grains settling at u over a resting wall: between the wall row and the surface
    the pressure gradient is u η/κ (docs/physics.md §4, u_sz = (κ/η) ∂P'/∂z), κ the lattice's
    Kozeny–Carman value. Quasi-static: rel. 1e-10; backward Euler after 12 updates of
    1e-4 s: rel. 1e-6 (the slowest mode, λ1 ≈ (π/2H)² D ≈ 3e4 s⁻¹, decays by
    (1 + λ1 Δt)⁻¹ ≈ 0.25 per update, so the start-up transient is down to ~1e-7)."""
    c, x, z, r, nm = coupling(scheme)
    u = -2.0e-3
    disp_z = np.zeros_like(x)
    disp_z[:nm] = u * INTERVAL
    for _ in range(1 if scheme == "quasi_static" else 12):
        c.update(INTERVAL, x, z, r, np.zeros_like(x), disp_z, None, None, nm)
    kappa = kozeny_carman(1 - np.pi / 6, (D_GRAIN / 2) ** 2, ALPHA)
    np.testing.assert_allclose(c.porosity[:-1], 1 - np.pi / 6, rtol=1e-12)
    slope = np.diff(c.pressure, axis=0)[1:-1] / c.grid.dz
    tol = 1e-10 if scheme == "quasi_static" else 1e-6
    np.testing.assert_allclose(slope, u * ETA / kappa, rtol=tol)
    assert c.pressure[0, 0] > 0  # excess pressure carries the settling grains
    # the grains feel it: upward seepage force on every mobile grain in the water
    fx, fz = np.zeros_like(x), np.zeros_like(x)
    c.seepage_forces(x, z, r, nm, fx, fz)
    assert np.all(fz[:nm][z[:nm] > c.grid.dz] > 0)


@pytest.mark.parametrize("scheme", ["backward_euler", "crank_nicolson", "quasi_static"])
def test_fluid_volume_balance_with_random_grain_motion(scheme: str) -> None:
    """Random displacements: the bookkeeping of `balance()` closes, outflow = solid source −
    storage rate (rel. 1e-10). The solver defines the outflow as the residual of the top
    row's balance, so this holds whatever the source is; that the outflow is the volume the
    skeleton actually lost is checked against the grains in the next test."""
    c, x, z, r, nm = coupling(scheme)
    rng = np.random.default_rng(4)
    for _ in range(5):
        dx = rng.normal(0, 1e-6, x.size)
        dz = rng.normal(-5e-7, 1e-6, x.size)
        dx[nm:] = 0.0
        dz[nm:] = 0.0
        c.update(INTERVAL, x, z, r, dx, dz, None, None, nm)
        b = c.balance()
        scale = np.sum(np.abs(c.source)) * c.grid.thickness
        assert abs(b["outflow"] - (b["solid_source"] - b["storage_rate"])) < 1e-10 * scale
        assert np.all(np.isfinite(c.pressure)) and np.all(c.pressure[-1] == 0.0)


def _solid_top(z: np.ndarray, r: np.ndarray, nm: int) -> float:
    """Height of the top of the mobile grains (m): where the skeleton ends."""
    return float(np.max(z[:nm] + r[:nm]))


@pytest.mark.parametrize(
    ("scheme", "updates", "tol"), [("quasi_static", 1, 1e-10), ("backward_euler", 30, 1e-8)]
)
@pytest.mark.parametrize("settle", [-2.0e-3, 1.0e-3])  # compaction, dilation (m/s at the top)
def test_outflow_is_the_skeletons_volume_loss(scheme: str, updates: int, tol: float, settle):
    """Grains move at random below the top row (vertical and horizontal, per grain) while
    the top row moves down (or up) by `settle` × interval. The skeleton's volume change is
    read off the grains, independently of the grid: the top of the grain layer moves by
    Δh, so the layer of width L loses L t (−Δh)/interval of volume per unit time (t the slab
    thickness), and in the steady drained state that is the fluid expelled through the
    water level. Quasi-static: rel. 1e-10; backward Euler after 30 updates (the slowest
    mode decays by 0.25 per update): rel. 1e-8."""
    c, x, z, r, nm = coupling(scheme)
    rng = np.random.default_rng(12)
    dx = np.zeros_like(x)
    dz = np.zeros_like(x)
    top_row = np.isclose(z, z[:nm].max()) & (np.arange(x.size) < nm)
    inner = (np.arange(x.size) < nm) & ~top_row
    dx[:nm] = rng.normal(0.0, 1e-6, nm)
    dz[inner] = rng.normal(-3e-7, 1e-6, int(inner.sum()))
    dz[top_row] = settle * INTERVAL
    delta_h = _solid_top(z + dz, r, nm) - _solid_top(z, r, nm)
    assert delta_h == pytest.approx(settle * INTERVAL, rel=1e-12)
    loss = -c.grid.width * c.grid.thickness * delta_h / INTERVAL  # m³/s
    for _ in range(updates):
        c.update(INTERVAL, x, z, r, dx, dz, None, None, nm)
    assert c.balance()["outflow"] == pytest.approx(loss, rel=tol)


def test_velocities_used_when_no_displacement_is_given() -> None:
    c1, x, z, r, nm = coupling()
    c2 = coupling()[0]
    vz = np.zeros_like(x)
    vz[:nm] = -1e-3
    c1.update(INTERVAL, x, z, r, None, None, np.zeros_like(x), vz, nm)
    c2.update(INTERVAL, x, z, r, np.zeros_like(x), vz * INTERVAL, None, None, nm)
    np.testing.assert_allclose(c1.pressure, c2.pressure, rtol=1e-12, atol=0)
    with pytest.raises(ValueError, match="disp_x or vx"):
        c1.update(INTERVAL, x, z, r, None, None, None, None, nm)


def test_state_round_trip_reproduces_the_run() -> None:
    """A coupling restored from `state()` gives bitwise the same forces and next update."""
    c, x, z, r, nm = coupling("crank_nicolson")
    rng = np.random.default_rng(9)
    disps = [rng.normal(-1e-7, 1e-7, (2, x.size)) for _ in range(3)]
    for d in disps[:2]:
        c.update(INTERVAL, x, z, r, d[0], d[1], None, None, nm)
    restored = coupling("crank_nicolson")[0]
    restored.load_state(c.state())
    f1 = [np.zeros_like(x) for _ in range(4)]
    c.seepage_forces(x, z, r, nm, f1[0], f1[1])
    restored.seepage_forces(x, z, r, nm, f1[2], f1[3])
    np.testing.assert_array_equal(f1[0], f1[2])
    np.testing.assert_array_equal(f1[1], f1[3])
    for cc in (c, restored):
        cc.update(INTERVAL, x, z, r, disps[2][0], disps[2][1], None, None, nm)
    np.testing.assert_array_equal(c.pressure, restored.pressure)
    assert restored.time == pytest.approx(3 * INTERVAL)
    bad = c.state()
    bad["pressure"] = np.zeros((2, 2))
    with pytest.raises(ValueError, match="pressure"):
        restored.load_state(bad)


def test_reused_coefficients_stay_within_their_tolerance() -> None:
    """Grains settling slowly and rattling: with `coefficient_tolerance` the matrix is
    rebuilt only when some node's φ or κ has left the band (here 7 of 40 updates), the φ,
    κ in use lie within the band of the exact ones at every update, and P' stays within
    the tolerance (relative to max |P'|; measured 3e-4) of refreshing at every update."""
    tol = 5.0e-3
    exact, x0, z0, r, nm = coupling("backward_euler", coefficient_tolerance=0.0)
    reused = coupling("backward_euler", coefficient_tolerance=tol)[0]
    rng = np.random.default_rng(11)
    x, z = x0.copy(), z0.copy()
    worst = 0.0
    for _ in range(40):
        dx = rng.normal(0.0, 2e-6, x.size)
        dz = rng.normal(-1e-6, 2e-6, x.size)  # a slow settlement plus rattling
        dx[nm:] = 0.0
        dz[nm:] = 0.0
        x += dx
        z[:nm] = np.maximum(z[:nm] + dz[:nm], D_GRAIN / 2)
        for c in (exact, reused):
            c.update(INTERVAL, x, z, r, dx, dz, None, None, nm)
        np.testing.assert_array_equal(reused.porosity, exact.porosity)
        k_used, phi_used = reused.permeability, reused.coefficient_porosity
        assert np.all(np.abs(exact.permeability - k_used) <= tol * k_used)
        assert np.all(np.abs(exact.porosity - phi_used) <= tol * phi_used)
        scale = np.max(np.abs(exact.pressure))
        worst = max(worst, np.max(np.abs(reused.pressure - exact.pressure)) / scale)
    assert exact.timings["n_coefficient_updates"] == 40
    assert 1 < reused.timings["n_coefficient_updates"] < 20
    assert worst <= tol


def test_explicit_scheme_refuses_a_coupling_interval_above_its_bound() -> None:
    c, x, z, r, nm = coupling("explicit")
    zero = np.zeros_like(x)
    with pytest.raises(UnstableTimeStepError, match="allow_unstable"):
        c.update(INTERVAL, x, z, r, zero, zero, None, None, nm)
    assert c.stable_dt_explicit() < INTERVAL


def test_profiles_are_row_means_and_zero_above_water() -> None:
    c, x, z, r, nm = coupling()
    dz = np.zeros_like(x)
    dz[:nm] = -1e-7
    c.update(INTERVAL, x, z, r, np.zeros_like(x), dz, None, None, nm)
    g = c.grid
    p, dp = c.profiles(np.concatenate([g.z_nodes, [g.water_level + 0.01]]))
    np.testing.assert_allclose(p[:-1], c.pressure.mean(axis=1), rtol=1e-12)
    np.testing.assert_allclose(dp[:-1], c.grad_z.mean(axis=1), rtol=1e-12)
    assert p[-1] == 0.0 and dp[-1] == 0.0
    mid = 0.5 * (g.z_nodes[3] + g.z_nodes[4])
    p_mid, _ = c.profiles(np.array([mid]))
    assert p_mid[0] == pytest.approx(0.5 * (p[3] + p[4]), rel=1e-12)
