"""Load a run spec: schema defaults -> YAML file -> `--set` overrides, with readable errors."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from liqsim.config.schema import RunSpec, ShakeEvent
from liqsim.errors import LiqsimError, SpecError


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, but a key given twice in one mapping is an error (PyYAML
    would keep the last one silently)."""


def _unique_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, deep: bool = False):
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            line = seen.get(key)
        except TypeError:  # an unhashable key: PyYAML's own error follows
            continue
        if line is not None:
            again = key_node.start_mark.line
            where = f"line {line + 1}" if again == line else f"lines {line + 1} and {again + 1}"
            raise yaml.constructor.ConstructorError(
                None, None, f"the key `{key}` is given twice in one mapping ({where})"
            )
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping from `path`, raising a user error for missing or malformed files."""
    p = Path(path)
    if not p.is_file():
        raise LiqsimError(f"Spec file `{path}` does not exist or is not a file.")
    try:
        data = yaml.load(p.read_text(), Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader
    except yaml.YAMLError as exc:
        raise LiqsimError(f"Spec file `{path}` is not valid YAML: {exc}") from None
    if data is None:
        raise LiqsimError(
            f"Spec file `{path}` is empty (or holds only comments). Write the sections to "
            "change (name, seed, model, grains, layer, contact, fluid, shaking, time, output, "
            "front); a run of all defaults needs at least one key, e.g. `name: my-run`."
        )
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

    A list the spec leaves out is first filled with its defaults, so that
    ``shaking.0.frequency=9.32`` also works on a spec that keeps the default schedule; a
    section the spec leaves out starts empty, so that only the keys given count as set
    (a fidelity preset fills the knobs a spec leaves out, liqsim/config/fidelity.py).
    """
    out = copy.deepcopy(data)
    parts = key.split(".")
    node: Any = out
    default: Any = _defaults_dump()
    for depth, part in enumerate(parts):
        if isinstance(node, dict) and part not in node and depth < len(parts) - 1:
            if isinstance(default, dict) and isinstance(default.get(part), list):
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


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The pydantic models an annotation holds (through lists, unions, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in getattr(annotation, "__args__", ()) or ():
        out.extend(m for m in _models_in(arg) if m not in out)
    origin = getattr(annotation, "__origin__", None)
    if origin is not None and not getattr(annotation, "__args__", None):
        out.extend(_models_in(origin))
    return out


def _allowed_keys(loc: tuple) -> list[str] | None:
    """Field names allowed at the parent location of an 'extra' error."""
    models: list[type[BaseModel]] = [RunSpec]
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        fields = [m.model_fields[part] for m in models if part in m.model_fields]
        if not fields:
            return None
        models = [m for f in fields for m in _models_in(f.annotation)]
        if not models:
            return None
    return list(dict.fromkeys(k for m in models for k in m.model_fields))


def _is_tag(part: Any) -> bool:
    """A location part pydantic adds for a union branch or validator, not a spec key."""
    return isinstance(part, str) and (part[:1].isupper() or "[" in part or "-" in part)


def format_validation_error(exc: ValidationError, data: dict[str, Any]) -> str:
    """One sentence per problem: the dotted key, the value given, what is allowed.

    Errors of the branches of one union (``fluid.water_level``: `top` or a number) are
    joined into one sentence.
    """
    problems: dict[str, list[str]] = {}
    values: dict[str, Any] = {}
    unknown: list[str] = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not _is_tag(p))
        key = ".".join(str(p) for p in loc) or "(spec)"
        value = err.get("input")
        if err["type"] == "extra_forbidden":
            allowed = _allowed_keys(loc)
            hint = f" Allowed keys here: {', '.join(allowed)}." if allowed else ""
            unknown.append(f"Unknown key `{key}` (value {value!r}).{hint}")
            continue
        if err["type"] in ("model_type", "dict_type", "model_attributes_type"):
            allowed = _allowed_keys((*loc, "_"))
            keys = f" ({', '.join(allowed)})" if allowed else ""
            msg = f"`{key}` is a section: a mapping of its keys{keys}"
        elif err["type"] == "list_type":
            msg = "Input should be a list"
            if key == "shaking":
                msg += " of events ({waveform: ..., ...} or {rest: seconds})"
        else:
            msg = err["msg"].removeprefix("Value error, ")
        if isinstance(value, dict) and len(repr(value)) > 120:
            value = "{...}"
        values.setdefault(key, value)
        if msg not in problems.setdefault(key, []):
            problems[key].append(msg)
    lines = list(unknown)
    for key, msgs in problems.items():
        lines.append(f"Invalid value for `{key}`: {values[key]!r}. {'; or: '.join(msgs)}.")
    return " ".join(lines)


def build_spec(data: dict[str, Any], overrides: list[str] | None = None) -> RunSpec:
    """Validate a spec mapping after applying `--set` overrides; raise a user error on failure.

    Then the `fidelity` preset fills the fidelity knobs the mapping and the overrides leave
    out (liqsim/config/fidelity.py); a spec without `fidelity` is left as validated.
    """
    for item in overrides or []:
        key, value = parse_override(item)
        data = apply_override(data, key, value)
    try:
        spec = RunSpec.model_validate(data)
    except ValidationError as exc:
        raise LiqsimError(format_validation_error(exc, data)) from None
    from liqsim.config.fidelity import apply_preset  # fidelity -> derived -> schema

    # the preset fills the knobs the spec (YAML, overrides) leaves out
    spec._fidelity = apply_preset(spec)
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
    spec = resolve_paths(spec, base)
    check_input_files(spec)
    return spec


def record_motions(spec: RunSpec) -> list:
    """The wall motion (`liqsim.records.GroundMotion`) of each `record` event, else None.

    Raises
    ------
    LiqsimError
        A record file that is missing, unreadable or cannot be interpreted (the message
        names ``shaking.<k>.file`` and what the reader accepts).
    """
    from liqsim.records import load_motion

    return [
        load_motion(
            ev.file, ev.units, ev.start, ev.end, ev.scale, ev.scale_to_pga, key=f"shaking.{k}"
        )
        if isinstance(ev, ShakeEvent) and ev.waveform == "record"
        else None
        for k, ev in enumerate(spec.shaking)
    ]


# the signature that opens an HDF5 file (a packing from `liqsim prepare`)
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def _readable(key: str, path: str, what: str) -> bytes:
    """The first bytes of `path`; a user error naming `key` when it cannot be read."""
    p = Path(path)
    if not p.is_file():
        raise SpecError(key, path, f"No {what} there: the file does not exist or is not a file.")
    try:
        with p.open("rb") as f:
            return f.read(len(HDF5_SIGNATURE))
    except OSError as exc:
        raise SpecError(key, path, f"The {what} cannot be read ({exc.strerror or exc}).") from None


def check_input_files(spec: RunSpec) -> list:
    """Check the files a (path-resolved) spec reads before anything runs; return the motions.

    `layer.packing` (DEM) must be a readable HDF5 file (that it is a packing of this width
    and grain density is checked where packings are read), `front.calibration` (front
    model) a readable file, and every record file readable and interpretable
    (`record_motions`).
    """
    if spec.model == "dem" and spec.layer.packing:
        head = _readable("layer.packing", spec.layer.packing, "packing file")
        if head != HDF5_SIGNATURE:
            raise SpecError(
                "layer.packing",
                spec.layer.packing,
                "It is not an HDF5 file; a packing is written by `liqsim prepare SPEC -o "
                "PACKING.h5`.",
            )
    if spec.model == "front" and spec.front.calibration:
        _readable("front.calibration", spec.front.calibration, "calibration file")
    return record_motions(spec)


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


def with_defaults(data: Any) -> Any:
    """A stored spec mapping with the keys this version added filled at their defaults.

    So that a result or checkpoint written before a key existed compares equal to the
    same spec now (a new key's default keeps the old behaviour). A mapping this version
    cannot read is returned as it is.
    """
    if not isinstance(data, dict):
        return data
    try:
        return RunSpec.model_validate(data).model_dump(mode="json")
    except ValidationError:
        return data


def spec_to_yaml(spec: RunSpec) -> str:
    """The full resolved spec as YAML (stored in every result file's `config` attribute)."""
    return yaml.safe_dump(spec.model_dump(mode="json"), sort_keys=False)
