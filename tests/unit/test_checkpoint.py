"""Checkpoint pieces: exact HDF5 round trips, atomic replacement, the model's state capture,
the result writer's publish protocol, FrontStop history, spec comparison, cost refusal."""

from __future__ import annotations

import math

import h5py
import netCDF4
import numpy as np
import pytest
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.config.checks import check_resources, resource_problems
from liqsim.errors import LiqsimError
from liqsim.fluid.solvers import solver_names
from liqsim.output import checkpoint as ckpt_io
from liqsim.output.checkpoint import (
    checkpoint_path,
    read_checkpoint,
    read_tree,
    write_checkpoint,
    write_tree,
)
from liqsim.output.netcdf import (
    SAMPLE_VARIABLES,
    ResultWriter,
    part_path,
    read_result_head,
    read_samples,
)
from liqsim.simulation import FrontStop, Simulation, spec_differences


def _tree() -> dict:
    return {
        "f64": np.linspace(0.0, 1.0, 7),
        "i32": np.arange(5, dtype=np.int32),
        "i64": np.arange(3, dtype=np.int64),
        "flags": np.array([True, False]),
        "empty": np.zeros((0, 4)),
        "zero_d": np.array(2.5),
        "matrix": np.arange(12.0).reshape(3, 4),
        "t": 0.1 + 0.2,
        "n": 7,
        "yes": True,
        "name": "tiny",
        "nothing": None,
        "nan": math.nan,
        "inf": -math.inf,
        "digests": ["abc", None],
        "sub": {"deeper": {"x": np.array([1e-300, 1e300])}, "k": 3, "none": None},
    }


def test_tree_round_trip_is_exact(tmp_path):
    tree = _tree()
    with h5py.File(tmp_path / "t.h5", "w") as f:
        write_tree(f, tree)
    with h5py.File(tmp_path / "t.h5", "r") as f:
        back = read_tree(f)
    assert set(back) == set(tree)
    for key in ("f64", "i32", "i64", "flags", "empty", "zero_d", "matrix"):
        assert back[key].dtype == tree[key].dtype and back[key].shape == tree[key].shape
        np.testing.assert_array_equal(back[key], tree[key])
    assert back["t"] == tree["t"] and type(back["t"]) is float
    assert back["n"] == 7 and type(back["n"]) is int
    assert back["yes"] is True and back["name"] == "tiny" and back["nothing"] is None
    assert math.isnan(back["nan"]) and back["inf"] == -math.inf
    assert back["digests"] == ["abc", None]
    assert back["sub"]["k"] == 3 and back["sub"]["none"] is None
    np.testing.assert_array_equal(back["sub"]["deeper"]["x"], tree["sub"]["deeper"]["x"])


def test_unsupported_values_are_refused_not_dropped(tmp_path):
    with h5py.File(tmp_path / "t.h5", "w") as f, pytest.raises(TypeError, match="odd"):
        write_tree(f, {"odd": object()})


def test_checkpoint_is_replaced_atomically(tmp_path, monkeypatch):
    path = tmp_path / "out.ckpt.h5"
    write_checkpoint(path, {"a": np.arange(3.0)}, {"samples_written": 3})
    real = ckpt_io.write_tree

    def failing(group, tree):
        real(group, {"a": np.arange(4.0)})
        raise KeyboardInterrupt  # a hard stop in the middle of the write

    monkeypatch.setattr(ckpt_io, "write_tree", failing)
    with pytest.raises(KeyboardInterrupt):
        write_checkpoint(path, {"a": np.arange(4.0)}, {"samples_written": 4})
    monkeypatch.undo()
    back = read_checkpoint(path)
    assert back["samples_written"] == 3
    np.testing.assert_array_equal(back["a"], np.arange(3.0))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.ckpt.h5"]


def test_read_checkpoint_errors_name_the_file(tmp_path):
    with pytest.raises(LiqsimError, match="nope.ckpt.h5.*does not exist"):
        read_checkpoint(tmp_path / "nope.ckpt.h5")
    junk = tmp_path / "junk.ckpt.h5"
    junk.write_bytes(b"not hdf5")
    with pytest.raises(LiqsimError, match="junk.ckpt.h5"):
        read_checkpoint(junk)
    other = tmp_path / "other.ckpt.h5"
    with h5py.File(other, "w") as f:
        f.attrs["format"] = "something else"
    with pytest.raises(LiqsimError, match="not a liqsim checkpoint"):
        read_checkpoint(other)


def test_checkpoint_path_sits_beside_the_result(tmp_path):
    assert checkpoint_path(tmp_path / "runs" / "out.nc") == tmp_path / "runs" / "out.ckpt.h5"
    assert part_path(tmp_path / "out.nc") == tmp_path / "out.nc.part"


def _sample(nz: int, k: float) -> dict:
    """One sample of every (time, z) and (time,) variable of the table, all equal to k."""
    row = {}
    for v in SAMPLE_VARIABLES:
        shape = (nz,) if "z" in v.dims else ()
        row[v.name] = np.full(shape, k, dtype=np.int32 if v.dtype == "i4" else float)
    return row


def test_writer_publishes_whole_files_only(tmp_path):
    out = tmp_path / "out.nc"
    z = np.array([0.01, 0.03])
    w = ResultWriter(out, z, np.array([2.0, 1.0]), {"config": "x", "deborah": None})
    assert not out.exists()  # nothing at the result path before the first publish
    w.append([0.0, 0.1], [_sample(2, 0), _sample(2, 1)])
    w.publish({"wall_seconds": 1.5})
    head = read_result_head(out)
    assert head["n"] == 2 and head["completed"] == 0 and head["last_time"] == 0.1
    w.append([0.2], [_sample(2, 2)])
    assert read_result_head(out)["n"] == 2  # the published snapshot does not move
    w.close(completed=True, attrs={"steps": 3})
    assert not part_path(out).exists()
    head = read_result_head(out)
    assert head["n"] == 3 and head["completed"] == 1
    times, block = read_samples(out, 2)
    np.testing.assert_array_equal(times, [0.0, 0.1])
    assert block["grain_count"].dtype == np.int32
    np.testing.assert_array_equal(block["u_sz"], [[0, 0], [1, 1]])
    with netCDF4.Dataset(out) as nc:
        assert nc.steps == 3 and math.isnan(nc.deborah)
    with pytest.raises(LiqsimError, match="holds 3 samples, expected 5"):
        read_samples(out, 5)


def test_writer_discard_keeps_the_published_file(tmp_path):
    out = tmp_path / "out.nc"
    w = ResultWriter(out, np.array([0.01]), np.array([1.0]), {"config": "x"})
    w.append([0.0], [_sample(1, 0)])
    w.publish()
    w.append([0.1], [_sample(1, 1)])
    w.discard()
    assert not part_path(out).exists()
    assert read_result_head(out)["n"] == 1


def test_front_stop_history_round_trip():
    fs = FrontStop(0.5, every=3)
    assert FrontStop.from_state(fs.state()).times == []
    fs.times = [0.1, 0.2]
    fs.u_sz = [np.array([1.0, 2.0]), np.array([3.0, 4.0])]
    back = FrontStop.from_state(fs.state())
    assert (back.fraction, back.every, back.times) == (0.5, 3, [0.1, 0.2])
    np.testing.assert_array_equal(np.array(back.u_sz), np.array(fs.u_sz))


def test_spec_differences_ignore_only_the_checkpoint_interval():
    from liqsim.config.loading import spec_to_yaml

    a = build_spec(tiny_spec_dict())
    b = build_spec(tiny_spec_dict(output={"interval": 0.01, "checkpoint_interval": 5.0}))
    assert spec_differences(spec_to_yaml(a), spec_to_yaml(b)) == []
    c = build_spec(tiny_spec_dict(seed=2, contact={"kn": 2e5, "restitution": 0.5}))
    diff = spec_differences(spec_to_yaml(a), spec_to_yaml(c))
    assert "seed" in diff and "contact.kn" in diff and "contact.kt" in diff


# cg_lagged_lu keeps an older matrix's factorization as its preconditioner, which the fluid
# state does not include: its resumed runs agree to the solver tolerance only (see
# docs/reliability.md), so it is not among the bit-for-bit options
NOT_BIT_EXACT = {"cg_lagged_lu"}
FLUID_OPTIONS = [(name, "backward_euler") for name in solver_names() if name not in NOT_BIT_EXACT]
FLUID_OPTIONS += [("cholesky_banded", "crank_nicolson")]


def _dpp_spec(solver: str, scheme: str):
    fluid = {"mode": "dpp", "permeability": 6.1e-11, "linear_solver": solver, "scheme": scheme}
    return build_spec(tiny_spec_dict(fluid=fluid))


@pytest.fixture(params=FLUID_OPTIONS, ids=lambda p: "-".join(p))
def dpp_sim(request, tmp_path):
    """A dpp tiny simulation after set-up, advanced across a few fluid updates."""
    solver, scheme = request.param
    spec = _dpp_spec(solver, scheme)
    sim = Simulation(spec, tmp_path / "m.nc", quiet=True)
    sim.setup()
    sim.model.set_event(spec.shaking[0])
    sim.model.advance(1001)
    sim.model.sample(sim.bin_height, sim.n_bins)
    return spec, sim


def _plain_attrs(model) -> dict:
    return {k: v for k, v in vars(model).items() if k not in model._CHECKPOINT_MEMBERS}


def test_model_state_round_trip_continues_bit_for_bit(dpp_sim, tmp_path):
    spec, sim = dpp_sim
    model = sim.model
    state = model.checkpoint_state()
    names = set(state["scalars"]) | set(state["arrays"])
    needed = {"t", "steps_done", "wall_x", "wall_u", "max_overlap", "n_rebuilds", "_fn", "_ft",
              "ext_fx", "ext_fz", "_since_update", "_wall_at_update", "_x_mean", "_z_mean",
              "_t_mean"}  # fmt: skip
    assert needed <= names, needed - names
    assert model._since_update != 0  # mid-way through the fluid cadence
    assert {"x", "ax", "aw", "disp_x", "x_ref", "wall_ref", "start", "nbr", "xi"} <= set(
        state["grains"]
    )
    # through a file, into a model rebuilt from the same packing
    write_checkpoint(tmp_path / "m.ckpt.h5", {"model": state}, {})
    saved = read_checkpoint(tmp_path / "m.ckpt.h5")["model"]
    other = Simulation(spec, tmp_path / "o.nc", quiet=True)
    other.setup()
    other.model.restore_state(saved)
    mine, theirs = _plain_attrs(model), _plain_attrs(other.model)
    assert set(mine) == set(theirs)
    for k, v in mine.items():
        np.testing.assert_array_equal(v, theirs[k], err_msg=k)
    for k, v in model.state.to_dict().items():
        np.testing.assert_array_equal(v, getattr(other.model.state, k), err_msg=k)
    for k, v in model.fluid.state().items():
        np.testing.assert_array_equal(v, other.model.fluid.state()[k], err_msg=k)
    # both continue identically (a fluid update falls inside the advance)
    for m in (model, other.model):
        m.advance(777)
    for k in ("x", "z", "vx", "vz", "w", "ax", "xi"):
        np.testing.assert_array_equal(getattr(model.state, k), getattr(other.model.state, k))
    np.testing.assert_array_equal(model.fluid.pressure, other.model.fluid.pressure)
    np.testing.assert_array_equal(model.ext_fz, other.model.ext_fz)


def test_cost_and_memory_refusal_give_the_estimate(tmp_path):
    tiny = build_spec(tiny_spec_dict())
    assert resource_problems(tiny, tmp_path / "o.nc") == []
    long = build_spec(tiny_spec_dict(shaking=[{"rest": 1.0e7}]))
    (msg,) = resource_problems(long, tmp_path / "o.nc", disk_bytes=10**15)
    assert "grain-steps" in msg and "days" in msg and "`shaking`" in msg
    with pytest.raises(LiqsimError, match="--force"):
        check_resources(long, tmp_path / "o.nc")
    (msg,) = resource_problems(tiny, tmp_path / "o.nc", memory_bytes=10_000)
    assert "memory" in msg and "`layer.width`" in msg
    (msg,) = resource_problems(tiny, tmp_path / "o.nc", disk_bytes=1000)
    assert "result file" in msg and "`output.interval`" in msg
