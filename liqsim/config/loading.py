"""Load a run spec: schema defaults -> YAML file -> `--set` overrides, with readable errors."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError, SpecError


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping from `path`, raising a user error for missing or malformed files."""
    p = Path(path)
    if not p.is_file():
        raise LiqsimError(f"Spec file `{path}` does not exist or is not a file.")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise LiqsimError(f"Spec file `{path}` is not valid YAML: {exc}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise LiqsimError(
            f"Spec file `{path}` must hold a mapping of sections (name, seed, model, grains, "
            f"...), not a {type(data).__name__}."
        )
    return data


def parse_override(item: str) -> tuple[str, Any]:
    """Split `key.path=value`; the value is parsed as YAML (numbers, booleans, null, lists)."""
    if "=" not in item:
        raise LiqsimError(f"Override `{item}` must have the form key.path=value.")
    key, raw = item.split("=", 1)
    key = key.strip()
    if not key:
        raise LiqsimError(f"Override `{item}` has an empty key.")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        value = raw
    return key, value


def apply_override(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """Set `key` (dotted path; list items by index) in a copy of `data`.

    A section the spec leaves out is first filled with its defaults, so that
    ``shaking.0.frequency=9.32`` also works on a spec that keeps the default schedule.
    """
    out = copy.deepcopy(data)
    parts = key.split(".")
    node: Any = out
    default: Any = _defaults_dump()
    for depth, part in enumerate(parts):
        if isinstance(node, dict) and part not in node and depth < len(parts) - 1:
            if isinstance(default, dict) and isinstance(default.get(part), dict | list):
                node[part] = copy.deepcopy(default[part])
        if isinstance(default, dict):
            default = default.get(part)
        elif isinstance(default, list) and part.lstrip("-").isdigit():
            idx = int(part)
            default = default[idx] if -len(default) <= idx < len(default) else None
        else:
            default = None
        last = depth == len(parts) - 1
        if isinstance(node, list):
            try:
                idx = int(part)
            except ValueError:
                raise SpecError(key, value, f"`{part}` must be a list index.") from None
            if not -len(node) <= idx < len(node):
                raise SpecError(
                    key, value, f"index {idx} is out of range; the list has {len(node)} items."
                )
            if last:
                node[idx] = value
            else:
                node = node[idx]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                if node.get(part) is None:
                    node[part] = {}
                node = node[part]
        else:
            prefix = ".".join(parts[:depth])
            raise SpecError(key, value, f"`{prefix}` is a value, not a section.")
    return out


def _defaults_dump() -> dict[str, Any]:
    return RunSpec().model_dump(mode="json")


def _allowed_keys(loc: tuple) -> list[str] | None:
    """Field names allowed at the parent location of an 'extra' error."""
    model: Any = RunSpec
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part) if isinstance(model, type) else None
        if field is None:
            return None
        ann = field.annotation
        candidates = [a for a in getattr(ann, "__args__", (ann,)) if isinstance(a, type)]
        sub = next((c for c in candidates if issubclass(c, BaseModel)), None)
        if sub is None:
            inner = [
                a
                for arg in getattr(ann, "__args__", ())
                for a in getattr(arg, "__args__", (arg,))
                if isinstance(a, type) and issubclass(a, BaseModel)
            ]
            if not inner:
                return None
            sub = inner[0]
        model = sub
    return list(model.model_fields)


def format_validation_error(exc: ValidationError, data: dict[str, Any]) -> str:
    """One paragraph per problem: the dotted key, the value given, what is allowed."""
    lines = []
    seen = set()
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p[:1].isupper()))
        # drop pydantic's union-branch tags such as 'function-after[...]'
        loc = tuple(p for p in loc if not (isinstance(p, str) and "[" in p))
        key = ".".join(str(p) for p in loc) or "(spec)"
        if key in seen:
            continue
        seen.add(key)
        value = err.get("input")
        if err["type"] == "extra_forbidden":
            allowed = _allowed_keys(loc)
            hint = f" Allowed keys here: {', '.join(allowed)}." if allowed else ""
            lines.append(f"Unknown key `{key}` (value {value!r}).{hint}")
        else:
            msg = err["msg"].removeprefix("Value error, ")
            if isinstance(value, dict) and len(repr(value)) > 120:
                value = "{...}"
            lines.append(f"Invalid value for `{key}`: {value!r}. {msg}.")
    return " ".join(lines)


def build_spec(data: dict[str, Any], overrides: list[str] | None = None) -> RunSpec:
    """Validate a spec mapping after applying `--set` overrides; raise a user error on failure."""
    for item in overrides or []:
        key, value = parse_override(item)
        data = apply_override(data, key, value)
    try:
        spec = RunSpec.model_validate(data)
    except ValidationError as exc:
        raise LiqsimError(format_validation_error(exc, data)) from None
    from liqsim.config.checks import derived_problems  # checks -> derived -> schema

    problem = derived_problems(spec)
    if problem is not None:
        raise LiqsimError(problem)
    return spec


def load_spec(path: str | Path, overrides: list[str] | None = None) -> RunSpec:
    """Load and validate a run spec from YAML, applying `--set key.path=value` overrides.

    Parameters
    ----------
    path : str or Path
        YAML run spec (sections of docs/interfaces.md).
    overrides : list of str, optional
        ``key.path=value`` items; list entries by index (``shaking.0.frequency=9.32``).

    Returns
    -------
    RunSpec
        The resolved spec. Relative file paths inside it (packing, record files) are resolved
        against the spec file's folder.
    """
    data = read_yaml(path)
    spec = build_spec(data, overrides)
    base = Path(path).resolve().parent
    return resolve_paths(spec, base)


def resolve_paths(spec: RunSpec, base: Path) -> RunSpec:
    """Make relative input-file paths in the spec absolute against `base`."""
    if spec.layer.packing and not Path(spec.layer.packing).is_absolute():
        spec.layer.packing = str(base / spec.layer.packing)
    for ev in spec.shaking:
        if getattr(ev, "file", None) and not Path(ev.file).is_absolute():
            ev.file = str(base / ev.file)
    if spec.front.calibration and not Path(spec.front.calibration).is_absolute():
        spec.front.calibration = str(base / spec.front.calibration)
    return spec


def spec_to_yaml(spec: RunSpec) -> str:
    """The full resolved spec as YAML (stored in every result file's `config` attribute)."""
    return yaml.safe_dump(spec.model_dump(mode="json"), sort_keys=False)
