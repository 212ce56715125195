"""Linear-solver and scheme registries: lookup errors, accuracy, factorization reuse."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.errors import LiqsimError
from liqsim.fluid import (
    PressureSolver,
    make_grid,
    make_scheme,
    make_solver,
    scheme_names,
    solver_names,
)
from liqsim.fluid.pressure import MatrixPattern, face_transmissibilities


def test_registries_hold_the_documented_names() -> None:
    assert set(solver_names()) >= {"splu", "cg", "cholesky_banded"}
    assert scheme_names() == ("backward_euler", "crank_nicolson", "explicit", "quasi_static")


@pytest.mark.parametrize(
    ("factory", "key"), [(make_solver, "fluid.linear_solver"), (make_scheme, "fluid.scheme")]
)
def test_unknown_name_is_a_value_error_listing_the_names(factory, key) -> None:
    with pytest.raises(ValueError) as info:
        factory("umfpack-please")
    msg = str(info.value)
    assert key in msg and "umfpack-please" in msg
    names = solver_names() if factory is make_solver else scheme_names()
    assert all(name in msg for name in names)
    assert isinstance(info.value, LiqsimError)  # the CLI prints it without a traceback


def test_pressure_solver_rejects_unknown_names() -> None:
    g = make_grid(0.2, 0.1, 0.02, 0.01)
    with pytest.raises(ValueError, match="splu"):
        PressureSolver(g, compressibility=1e-9, viscosity=1e-3, linear_solver="nope")


def random_system(seed: int = 0, kappa_factor: np.ndarray | float = 1.0):
    """A BE matrix with strongly varying coefficients (κ over 4 decades), and a rhs."""
    g = make_grid(0.4, 0.3, 0.02, 0.01)
    rng = np.random.default_rng(seed)
    kappa = 10 ** rng.uniform(-12, -8, g.shape) * kappa_factor
    tx, tz = face_transmissibilities(g, kappa, 1e-3)
    storage = (4.5e-10 * rng.uniform(0.3, 0.99, g.shape) * g.node_area)[:-1].ravel()
    a = MatrixPattern(g).matrix(storage / 1e-4, 1.0, tx, tz)
    return a, rng.standard_normal(a.shape[0])


@pytest.mark.parametrize("name", solver_names())
def test_each_solver_solves_a_variable_coefficient_system(name: str) -> None:
    a, b = random_system()
    assert abs(a - a.T).max() == 0.0  # the assembled matrix is exactly symmetric
    x = make_solver(name).solve(a, b, np.zeros_like(b))
    assert np.linalg.norm(a @ x - b) <= 1e-10 * np.linalg.norm(b)


@pytest.mark.parametrize("name", ["splu", "cholesky_banded"])
def test_direct_solvers_refactorize_only_when_values_change(name: str) -> None:
    a, b = random_system()
    s = make_solver(name)
    s.solve(a, b)
    s.solve(a, 2 * b)
    assert s.n_factorizations == 1 and s.n_solves == 2
    a.data *= 1.5
    x = s.solve(a, b)
    assert s.n_factorizations == 2
    assert np.linalg.norm(a @ x - b) <= 1e-10 * np.linalg.norm(b)


def test_lagged_lu_cg_reuses_an_old_factorization_and_refactors_when_it_stops_helping() -> None:
    """Coefficients changed by ~1e-3: no new factorization, ≤ 6 iterations, residual 1e-10.
    Changed by a factor 30 over half the grid: still solved to 1e-10 and the factorization
    is rebuilt (now or before the next solve)."""
    s = make_solver("cg_lagged_lu")
    a, b = random_system()
    s.solve(a, b)
    assert s.n_factorizations == 1
    rng = np.random.default_rng(1)
    shape = (16, 20)
    a2, _ = random_system(kappa_factor=1 + 1e-3 * rng.standard_normal(shape))
    x = s.solve(a2, b, np.zeros_like(b))
    assert s.n_factorizations == 1 and 1 <= s.last_iterations <= 6
    assert np.linalg.norm(a2 @ x - b) <= 1e-10 * np.linalg.norm(b)
    factor = np.ones(shape)
    factor[:8] = 30.0
    a3, _ = random_system(kappa_factor=factor)
    x = s.solve(a3, b)
    assert np.linalg.norm(a3 @ x - b) <= 1e-10 * np.linalg.norm(b)
    s.solve(a3, b)
    assert s.n_factorizations == 2 and s.last_iterations <= 1


@pytest.mark.parametrize(("width", "height", "band"), [(0.8, 0.28, 29), (0.4, 1.44, 20)])
def test_banded_cholesky_numbers_the_unknowns_for_the_narrower_band(width, height, band):
    """Scene A's wide, shallow grid (40 x 14 cells, row-wise half-bandwidth 40) is
    renumbered to a band of 29; scene B's tall one (20 x 72) keeps its row-wise 20. The
    solution is the same either way, to round-off."""
    g = make_grid(width, height, 0.02, 0.01)
    rng = np.random.default_rng(1)
    kappa = 10 ** rng.uniform(-12, -10, g.shape)
    tx, tz = face_transmissibilities(g, kappa, 1e-3)
    storage = (4.5e-10 * rng.uniform(0.3, 0.99, g.shape) * g.node_area)[:-1].ravel()
    a = MatrixPattern(g).matrix(storage / 1e-4, 1.0, tx, tz)
    b = rng.standard_normal(a.shape[0])
    s = make_solver("cholesky_banded")
    x = s.solve(a, b)
    assert s._factor.shape[1] - 1 == band
    assert np.linalg.norm(a @ x - b) <= 1e-12 * np.linalg.norm(b)
    factor, perm = s.current_factor(a)
    assert sorted(perm) == list(range(a.shape[0]))
    from liqsim.fluid.solvers import band_cholesky_solve_permuted

    np.testing.assert_array_equal(band_cholesky_solve_permuted(factor, perm, b), x)


def test_banded_cholesky_keeps_its_factor_after_a_failed_factorization():
    """A matrix that is not positive definite (another pattern) raises and leaves the
    factor and numbering of the last good matrix in use."""
    import scipy.sparse as sp

    n = 10
    a1 = sp.diags([4.0] * n) - sp.diags([1.0] * (n - 1), 1) - sp.diags([1.0] * (n - 1), -1)
    a1 = sp.lil_matrix(a1)
    a1[0, n - 1] = a1[n - 1, 0] = -1.0  # periodic: renumbered to a narrower band
    a1 = sp.csr_matrix(a1)
    b = np.arange(1.0, n + 1)
    s = make_solver("cholesky_banded")
    x = s.solve(a1, b)
    assert np.linalg.norm(a1 @ x - b) <= 1e-12 * np.linalg.norm(b)
    a2 = sp.csr_matrix(sp.diags([-1.0] * n))
    with pytest.raises(np.linalg.LinAlgError):
        s.solve(a2, b)
    x = s.solve(a1, b)
    assert np.linalg.norm(a1 @ x - b) <= 1e-12 * np.linalg.norm(b)


def test_band_cholesky_factor_is_the_dense_cholesky_factor():
    """The column-wise band factor holds L of A = L Lᵀ: against numpy's dense Cholesky of
    a random SPD band matrix (n = 60, u = 7, diagonally dominant) to 1e-13 of max |L|, and
    a solve with it gives A x = b to 1e-13. A matrix with a negative pivot is refused."""
    from liqsim.fluid.solvers import band_cholesky, band_cholesky_solve

    rng = np.random.default_rng(5)
    n, u = 60, 7
    dense = np.zeros((n, n))
    for d in range(1, u + 1):
        off = -rng.uniform(0.1, 1.0, n - d)
        dense += np.diag(off, -d) + np.diag(off, d)
    dense += np.diag(np.abs(dense).sum(axis=1) + rng.uniform(0.5, 1.0, n))
    band = np.zeros((n, u + 1))
    for d in range(u + 1):
        band[: n - d, d] = np.diag(dense, -d)
    assert band_cholesky(band)
    lower = np.linalg.cholesky(dense)
    for d in range(u + 1):
        np.testing.assert_allclose(
            band[: n - d, d], np.diag(lower, -d), rtol=0, atol=1e-13 * np.abs(lower).max()
        )
    b = rng.standard_normal(n)
    x = band_cholesky_solve(band, b)
    assert np.linalg.norm(dense @ x - b) <= 1e-13 * np.linalg.norm(b)
    bad = np.zeros((n, u + 1))
    bad[:, 0] = 1.0
    bad[3, 0] = -1.0
    assert not band_cholesky(bad)


def test_one_kernel_backward_euler_step_is_the_general_path_bit_for_bit():
    """Scene A's grid, backward Euler with `cholesky_banded`: the one-kernel step (a scalar
    top pressure) and the general path (the same zero top pressure given per column) give
    the same P', storage change and outflow bit for bit, over three steps with new
    coefficients before the third (the kernel path then factorizes first), and both
    factorize exactly twice."""
    g = make_grid(0.8, 0.28, 0.02, 0.01)
    rng = np.random.default_rng(4)
    solvers = [
        PressureSolver(g, compressibility=4.5e-10, viscosity=1e-3, linear_solver="cholesky_banded")
        for _ in range(2)
    ]
    p = [np.zeros(g.shape), np.zeros(g.shape)]
    phi = rng.uniform(0.40, 0.46, g.shape)
    kappa = 10 ** rng.uniform(-11, -10, g.shape)
    for step in range(3):
        if step != 1:
            for s in solvers:
                s.set_coefficients(phi, kappa)
            kappa = kappa * (1 + 0.01 * rng.standard_normal(g.shape))
        source = 1e-7 * rng.standard_normal(g.shape)
        p[0] = solvers[0].step(p[0], 1e-4, source, 0.0)
        p[1] = solvers[1].step(p[1], 1e-4, source, np.zeros(g.nx))
        np.testing.assert_array_equal(p[0], p[1])
        np.testing.assert_array_equal(
            solvers[0].last_storage_change, solvers[1].last_storage_change
        )
        np.testing.assert_array_equal(solvers[0].last_outflow, solvers[1].last_outflow)
    assert [s.linear_solver.n_factorizations for s in solvers] == [2, 2]
    assert np.abs(p[0]).max() > 0.0
