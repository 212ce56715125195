"""The threaded force loop (chunks + deferred cross-chunk reactions) equals the serial one."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import tiny_spec_dict

from liqsim.bench import tile
from liqsim.config import build_spec
from liqsim.grains.kernels import chunk_plan, compute_forces
from liqsim.model import Model
from liqsim.preparation import load_or_prepare


@pytest.fixture(scope="module")
def big_state():
    spec = build_spec(tiny_spec_dict(fluid={"mode": "dry"}))
    state, _, _ = load_or_prepare(spec)
    return spec, tile(state, 48)  # ~2,500 grains: above the threading threshold


def _forces(model, n_chunks, threads, mu_r=0.0):
    s = model.state
    n, k = s.n_total, s.nbr.shape[0]
    bounds, cross = chunk_plan(s.start, s.nbr, s.n_mobile, n_chunks)
    out = [np.empty(n) for _ in range(3)]
    fn, ft = np.zeros(k), np.zeros(k)
    compute_forces(
        s.x, s.z, s.vx, s.vz, s.w, s.vx, s.vz, s.w, s.r, s.inv_m, s.mass, s.volume, model.ext_fx,
        model.ext_fz, s.start, s.nbr, s.xi.copy(), fn, ft, bounds, cross, np.zeros(k),
        np.zeros(k), np.zeros(k), s.n_mobile, s.width, model.kn, model.kt, model.gamma, 0.0,
        model.mu, mu_r, model.dt, 9.81, 0.0, 0.0,
        *out, threads,
    )  # fmt: skip
    return out, cross


@pytest.mark.parametrize("n_chunks", [2, 4])
@pytest.mark.parametrize("mu_r", [0.0, 0.1])
def test_threaded_chunks_match_serial(big_state, n_chunks, mu_r):
    spec, state = big_state
    model = Model(spec, state, mode="dry", water_level=0.0)
    if mu_r:  # rolling torques need relative rotation: the cross-chunk ones are checked too
        state.w[: state.n_mobile] = np.random.default_rng(1).normal(0.0, 1.0, state.n_mobile)
    (fx1, fz1, tq1), _ = _forces(model, 1, False, mu_r)
    (fx2, fz2, tq2), cross = _forces(model, n_chunks, True, mu_r)
    assert cross.size > 0  # the deferred reactions are exercised
    scale = np.abs(fz1[: state.n_mobile]).max()
    for a, b in ((fx1, fx2), (fz1, fz2)):
        np.testing.assert_allclose(b[: state.n_mobile], a[: state.n_mobile], atol=1e-12 * scale)
    np.testing.assert_allclose(tq2[: state.n_mobile], tq1[: state.n_mobile],
                               atol=1e-12 * scale * state.r.max())  # fmt: skip


def test_threaded_run_is_reproducible(big_state):
    spec, state0 = big_state
    runs = []
    for _ in range(2):
        state = tile(state0, 1)
        model = Model(spec, state, mode="dry", water_level=0.0)
        model.set_event(spec.shaking[0])
        model.advance(200)
        runs.append(state.x.copy())
    np.testing.assert_array_equal(runs[0], runs[1])
