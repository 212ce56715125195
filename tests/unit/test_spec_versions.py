"""Keys added to the spec keep old packings, results and checkpoints valid at their defaults."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from conftest import tiny_spec_dict

from liqsim.checkpointing import spec_differences
from liqsim.config import build_spec, load_spec
from liqsim.config.loading import spec_to_yaml, with_defaults
from liqsim.preparation import packing_key
from liqsim.sweep.results import config_differences

REPO = Path(__file__).resolve().parents[2]


# contact keys added after results and packings existed, with a non-default value each
ADDED_CONTACT_KEYS = {"tangential_damping_ratio": 0.5, "rolling_friction": 0.1}


def _without_key(spec, key: str) -> str:
    data = yaml.safe_load(spec_to_yaml(spec))
    del data["contact"][key]  # as written before the key existed
    return yaml.safe_dump(data, sort_keys=False)


@pytest.mark.parametrize("key", ADDED_CONTACT_KEYS)
def test_a_spec_stored_before_an_added_contact_key_still_matches(key):
    spec = build_spec(tiny_spec_dict())
    old = _without_key(spec, key)
    assert spec_differences(old, spec_to_yaml(spec)) == []
    assert config_differences(old, spec) == []
    contact = {**tiny_spec_dict()["contact"], key: ADDED_CONTACT_KEYS[key]}
    changed = build_spec({**tiny_spec_dict(), "contact": contact})
    assert spec_differences(old, spec_to_yaml(changed)) == [f"contact.{key}"]


@pytest.mark.parametrize("key", ADDED_CONTACT_KEYS)
def test_the_packing_key_leaves_out_an_added_contact_key_at_its_default(key):
    base = tiny_spec_dict()
    spec = build_spec(base)
    changed = build_spec({**base, "contact": {**base["contact"], key: ADDED_CONTACT_KEYS[key]}})
    assert packing_key(spec) != packing_key(changed)
    # scene B's packing was cached under this key before either option existed (2026-12-15);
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
