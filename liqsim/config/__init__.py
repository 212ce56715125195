"""Run specs: schema, loading with overrides, derived quantities."""

from liqsim.config.derived import Derived, derive
from liqsim.config.loading import build_spec, load_spec, spec_to_yaml
from liqsim.config.schema import RunSpec

__all__ = ["Derived", "RunSpec", "build_spec", "derive", "load_spec", "spec_to_yaml"]
