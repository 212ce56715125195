"""Interrupt a run at sample boundaries and resume it: the result equals a straight run's.

In-process runs of the tiny scene (hpp and dpp) over a three-event schedule; the
interruption is a real SIGINT sent by a callback after a given number of samples, so the
signal handler, the checkpoint, the published partial file and the resume are all the
production paths. The depth-time fields must agree bit for bit.
"""

from __future__ import annotations

import signal

import netCDF4
import numba
import numpy as np
import pytest
import scipy
import xarray as xr
from conftest import tiny_spec_dict

from liqsim import __version__
from liqsim.config import build_spec
from liqsim.errors import LiqsimError
from liqsim.output.packing_io import packing_revision, read_packing
from liqsim.output.variables import VARIABLES
from liqsim.provenance import source_revision
from liqsim.simulation import Callback, Interrupted, Simulation
from liqsim.stops import StopEvent

# an `until` event (its FrontStop history is checkpointed), a rest, a second shaking;
# 1189 steps per sample, so the fluid cadence (5 steps in dpp) is mid-way at checkpoints
SCHEDULE = [
    {"waveform": "one_minus_cos", "amplitude": 4.31e-3, "frequency": 3.8, "duration": 0.05,
     "until": {"front_height": 0.95}},
    {"rest": 0.02},
    {"waveform": "sine", "amplitude": 2.0e-3, "frequency": 5.0, "duration": 0.03},
]  # fmt: skip
# interruptions (samples recorded so far, the t = 0 sample included): 3 is inside event 0,
# 6 its last sample (event boundary), 8 the last sample of the rest
STOPS = {"hpp": [3, 6, 8], "dpp": [4, 6]}
# attributes that legitimately differ between two runs of the same spec
RUN_DEPENDENT = {"wall_seconds", "packing"}


def _spec(mode: str, checkpoint_interval: float = 300.0):
    d = tiny_spec_dict(
        fluid={"mode": mode, "permeability": 6.1e-11},
        shaking=SCHEDULE,
        output={"interval": 0.01, "checkpoint_interval": checkpoint_interval},
    )
    return build_spec(d)


def _signal_after(n_samples: int, signum: int = signal.SIGINT) -> Callback:
    def send(sim: Simulation) -> None:
        if sim.n_samples == n_samples:
            # raise_signal, not os.kill: os.kill may deliver to another of the process's
            # threads (numba's pool), whose handler can land after this sample's check
            signal.raise_signal(signum)

    return Callback("test-signal", send)


def _fields(path) -> dict[str, np.ndarray]:
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_mask(False)
        out = {name: np.array(nc[name][:]) for name in ("time", "z")}
        out.update({v.name: np.array(nc[v.name][:]) for v in VARIABLES})
        out["attrs"] = {k: nc.getncattr(k) for k in nc.ncattrs()}
    return out


def assert_same_result(a: dict, b: dict) -> None:
    for name in a:
        if name != "attrs":
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    assert set(a["attrs"]) == set(b["attrs"])
    for key, value in a["attrs"].items():
        if key not in RUN_DEPENDENT:
            np.testing.assert_array_equal(value, b["attrs"][key], err_msg=key)


@pytest.fixture(scope="module", params=["hpp", "dpp"])
def straight(request, tmp_path_factory):
    """An uninterrupted run: (mode, its result fields)."""
    mode = request.param
    out = tmp_path_factory.mktemp(f"straight-{mode}") / "straight.nc"
    Simulation(_spec(mode), out, quiet=True).run()
    return mode, _fields(out)


def test_interrupted_and_resumed_equals_straight(straight, tmp_path):
    mode, reference = straight
    out = tmp_path / "resumed.nc"
    ckpt = tmp_path / "resumed.ckpt.h5"
    handler = signal.getsignal(signal.SIGINT)
    for k, at in enumerate(STOPS[mode]):
        # the checkpoint interval may change on resume; nothing else may
        sim = Simulation(_spec(mode, 300.0 + k), out, quiet=True, resume=k > 0)
        sim.add_callback(_signal_after(at))
        with pytest.raises(Interrupted) as info:
            sim.run()
        assert info.value.signum == signal.SIGINT
        assert "--resume" in str(info.value)
        assert signal.getsignal(signal.SIGINT) is handler  # restored after the run
        # the partial result is readable, marked incomplete, holds the samples so far
        partial = _fields(out)
        assert partial["attrs"]["completed"] == 0
        assert len(partial["time"]) == at
        np.testing.assert_array_equal(partial["u_sz"], reference["u_sz"][:at])
        assert ckpt.is_file() and not (tmp_path / "resumed.nc.part").exists()
    Simulation(_spec(mode), out, quiet=True, resume=True).run()
    result = _fields(out)
    assert result["attrs"]["completed"] == 1
    assert not ckpt.exists()  # a finished run removes its checkpoint
    assert_same_result(reference, result)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["resumed.nc"]


def test_same_spec_same_result_and_versions_recorded(straight, tmp_path):
    mode, reference = straight
    if mode != "hpp":
        pytest.skip("one mode is enough")
    out = tmp_path / "again.nc"
    Simulation(_spec(mode), out, quiet=True).run()
    assert_same_result(reference, _fields(out))
    attrs = reference["attrs"]
    assert attrs["liqsim_version"] == __version__
    assert attrs["source_revision"] == source_revision()
    # the packing came from this session's cache, prepared by this source
    assert attrs["packing_source_revision"] == packing_revision(attrs["packing"])
    assert attrs["packing_source_revision"] == source_revision()
    # and it is the cached packing, bit for bit
    assert attrs["packing_fingerprint"] == read_packing(attrs["packing"])[0].fingerprint()
    assert attrs["numba_version"] == numba.__version__
    assert attrs["numpy_version"] == np.__version__
    assert attrs["scipy_version"] == scipy.__version__
    assert attrs["threads"] == numba.get_num_threads()


def test_resume_refuses_a_changed_spec_and_a_missing_checkpoint(tmp_path):
    out = tmp_path / "r.nc"
    with pytest.raises(LiqsimError, match="r.ckpt.h5"):
        Simulation(_spec("hpp"), out, quiet=True, resume=True).run()
    sim = Simulation(_spec("hpp"), out, quiet=True)
    sim.add_callback(_signal_after(2, signal.SIGTERM))
    with pytest.raises(Interrupted) as info:
        sim.run()
    assert info.value.signum == signal.SIGTERM
    changed = _spec("hpp")
    changed.shaking[2].amplitude = 3.0e-3
    with pytest.raises(LiqsimError, match=r"r\.ckpt\.h5.*shaking\.2\.amplitude"):
        Simulation(changed, out, quiet=True, resume=True).run()
    # the refusal changed nothing: the checkpoint still resumes
    xr.open_dataset(out).close()
    Simulation(_spec("hpp"), out, quiet=True, resume=True).run()
    assert _fields(out)["attrs"]["completed"] == 1
    # resuming a finished run is a no-op
    Simulation(_spec("hpp"), out, quiet=True, resume=True).run()
    assert _fields(out)["attrs"]["completed"] == 1


def test_a_run_resumed_under_other_code_names_both_revisions(tmp_path, monkeypatch):
    out = tmp_path / "r.nc"
    sim = Simulation(_spec("hpp"), out, quiet=True)
    sim.add_callback(_signal_after(3))
    with pytest.raises(Interrupted):
        sim.run()
    started = source_revision()
    monkeypatch.setattr("liqsim.checkpointing.source_revision", lambda: "f" * 40 + "+dirty")
    Simulation(_spec("hpp"), out, quiet=True, resume=True).run()
    attrs = _fields(out)["attrs"]
    assert attrs["completed"] == 1
    assert attrs["source_revision"] == f"{started}, resumed with {'f' * 40}+dirty"
    # the packing's own revision is the one the interrupted run recorded
    assert attrs["packing_source_revision"] == started


def test_a_stop_requested_in_the_sample_that_ends_an_event_stops_at_that_sample(tmp_path):
    """A callback that ends the event (StopEvent) skips the in-loop signal check; the stop
    must still come at this sample's event boundary, and the resumed run must go on with
    the next event exactly as a straight run does."""

    def end_event_at(n: int, signum: int | None = None) -> Callback:
        def func(sim: Simulation) -> None:
            if sim.n_samples == n:
                if signum is not None:
                    signal.raise_signal(signum)
                raise StopEvent("test: event ended")

        return Callback("test-end-event", func)

    straight = tmp_path / "straight.nc"
    sim = Simulation(_spec("hpp"), straight, quiet=True)
    sim.add_callback(end_event_at(3))
    sim.run()
    out = tmp_path / "stopped.nc"
    sim = Simulation(_spec("hpp"), out, quiet=True)
    sim.add_callback(end_event_at(3, signal.SIGTERM))
    with pytest.raises(Interrupted):
        sim.run()
    partial = _fields(out)
    assert partial["attrs"]["completed"] == 0 and len(partial["time"]) == 3
    Simulation(_spec("hpp"), out, quiet=True, resume=True).run()
    assert_same_result(_fields(straight), _fields(out))


def _interrupt_on(threads: int, out, mode: str = "dpp") -> None:
    """A run on `threads` numba threads, interrupted after 3 samples (a checkpoint)."""
    numba.set_num_threads(threads)
    sim = Simulation(_spec(mode), out, quiet=True)
    sim.add_callback(_signal_after(3))
    with pytest.raises(Interrupted):
        sim.run()


def _resume_seeing_threads(out, mode: str = "dpp") -> tuple[int, set[int]]:
    """Resume as a sweep does: the numba threads of the set-up's rebuild, and those the
    run's samples saw."""
    seen: list[int] = []
    sim = Simulation(
        _spec(mode), out, quiet=True, resume=True, progress_label="s18", threads_may_change=True
    )
    setup = sim.setup
    at_setup: list[int] = []

    def spied(*args, **kwargs):
        at_setup.append(numba.get_num_threads())
        return setup(*args, **kwargs)

    sim.setup = spied
    sim.add_callback(Callback("threads", lambda s: seen.append(numba.get_num_threads())))
    sim.run()
    return at_setup[0], set(seen)


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two numba threads")
def test_a_resume_never_uses_more_threads_than_its_caller_allows(tmp_path, capsys):
    """A sweep worker's share of the cores is a cap: a checkpoint written on two threads,
    resumed where one is allowed, runs on one (saying so in the file) or refuses, but never
    takes the second thread back from the other worker."""
    out = tmp_path / "r.nc"
    cap = numba.get_num_threads()
    try:
        _interrupt_on(2, out)
        numba.set_num_threads(1)  # what limit_threads does in a two-worker sweep
        with pytest.raises(LiqsimError, match="it ran on 2 threads, this process allows 1"):
            Simulation(_spec("dpp"), out, quiet=True, resume=True).run()
        capsys.readouterr()
        # the set-up is rebuilt as it was built (its relaxation sums by thread count, and
        # the restore checks it bit for bit; a 2,000-grain layer differs), the loop capped
        assert _resume_seeing_threads(out) == (2, {1})
        assert numba.get_num_threads() == 1  # the caller's setting is restored
        # the sweep's log says so, under the case's label
        assert "s18: resuming on 1 thread(s), not the checkpoint's 2" in capsys.readouterr().err
    finally:
        numba.set_num_threads(cap)
    attrs = _fields(out)["attrs"]
    assert attrs["completed"] == 1
    assert attrs["threads"] == 1 and attrs["threads_history"] == "2,1"


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two numba threads")
def test_a_resume_on_more_allowed_threads_keeps_the_checkpoints_count(tmp_path, capsys):
    """The other way round stays bit for bit: a one-thread checkpoint resumes on one thread
    where more are allowed, and the file records no change."""
    out = tmp_path / "r.nc"
    cap = numba.get_num_threads()
    try:
        _interrupt_on(1, out)
        numba.set_num_threads(2)
        capsys.readouterr()
        assert _resume_seeing_threads(out) == (1, {1})
        assert "resuming on" not in capsys.readouterr().err
    finally:
        numba.set_num_threads(cap)
    attrs = _fields(out)["attrs"]
    assert attrs["threads"] == 1 and "threads_history" not in attrs
