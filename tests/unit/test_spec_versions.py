"""Keys added to the spec keep old packings, results and checkpoints valid at their defaults."""

from __future__ import annotations

from pathlib import Path

import yaml
from conftest import tiny_spec_dict

from liqsim.checkpointing import spec_differences
from liqsim.config import build_spec, load_spec
from liqsim.config.loading import spec_to_yaml, with_defaults
from liqsim.preparation import packing_key
from liqsim.sweep.results import config_differences

REPO = Path(__file__).resolve().parents[2]


def _without_dashpot_key(spec) -> str:
    data = yaml.safe_load(spec_to_yaml(spec))
    del data["contact"]["tangential_damping_ratio"]  # as written before the key existed
    return yaml.safe_dump(data, sort_keys=False)


def test_a_spec_stored_before_the_dashpot_key_still_matches():
    spec = build_spec(tiny_spec_dict())
    old = _without_dashpot_key(spec)
    assert spec_differences(old, spec_to_yaml(spec)) == []
    assert config_differences(old, spec) == []
    contact = {**tiny_spec_dict()["contact"], "tangential_damping_ratio": 0.5}
    dashpot = build_spec({**tiny_spec_dict(), "contact": contact})
    assert spec_differences(old, spec_to_yaml(dashpot)) == ["contact.tangential_damping_ratio"]


def test_the_packing_key_leaves_out_a_zero_dashpot():
    base = tiny_spec_dict()
    spec = build_spec(base)
    dashpot = build_spec({**base, "contact": {**base["contact"], "tangential_damping_ratio": 0.5}})
    assert packing_key(spec) != packing_key(dashpot)
    # scene B's packing was cached under this key before the option existed (2026-12-15);
    # a key that changes without a protocol change would orphan every cached packing
    assert packing_key(load_spec(REPO / "configs" / "scene_b.yaml")) == "57cf5e6e9995319a"


def test_with_defaults_leaves_an_unreadable_mapping_alone():
    odd = {"contact": {"kn": "soft"}}
    assert with_defaults(odd) is odd
    assert with_defaults("text") == "text"


def test_a_checkpoint_from_before_the_dashpot_resumes_with_it():
    """A model checkpointed before `gamma_t` existed restores into one that has it: the
    constant stays as constructed instead of being removed as a stray attribute."""
    from liqsim.model import Model
    from liqsim.preparation import load_or_prepare

    spec = build_spec(tiny_spec_dict())
    state, _, _ = load_or_prepare(spec)
    d = Model(spec, state).checkpoint_state()
    del d["scalars"]["gamma_t"]
    fresh = Model(spec, state)
    fresh.restore_state(d)
    assert fresh.gamma_t == 0.0
    fresh.advance(5)  # the kernels get every constant
