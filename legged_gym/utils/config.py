"""Typed dataclass configs: command-line overrides, YAML dump and load.

Every run's resolved config is a tree of dataclasses. `apply_overrides` takes
`key.sub=value` strings (values parsed as YAML, so `1e-3`, `[0.5, 1.25]` and
`true` work), `to_dict` / `dump_yaml` write it next to a run, `from_dict` reads
it back. Mistakes a user can make raise `ConfigError` with a message that names
the fix.
"""

import dataclasses
import difflib
import typing
from typing import Any, Iterable

import yaml

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.utils.errors import ConfigError


def _field_names(cfg) -> list[str]:
    return [f.name for f in dataclasses.fields(cfg)]


def _unknown(path: str, name: str, cfg) -> ConfigError:
    names = _field_names(cfg)
    close = difflib.get_close_matches(name, names, n=1)
    hint = f" Did you mean '{close[0]}'?" if close else f" Known fields: {', '.join(names)}."
    return ConfigError(f"Config has no field '{path}'.{hint}")


def _coerce(path: str, value: Any, current: Any) -> Any:
    """Convert a parsed YAML value to the type of the field it replaces."""
    if current is None or value is None:
        return value
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"'{path}' expects true or false, got {value!r}.")
        return value
    if isinstance(current, (int, float)) and not isinstance(current, bool):
        if isinstance(value, str):  # YAML 1.1 reads 1e-4 (no dot) as a string
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"'{path}' expects a number, got {value!r}.")
        if isinstance(current, int) and not float(value).is_integer():
            raise ConfigError(f"'{path}' expects an integer, got {value!r}.")
        return type(current)(value)
    if isinstance(current, (tuple, list)):
        if not isinstance(value, (tuple, list)) or len(value) != len(current):
            raise ConfigError(f"'{path}' expects a list of {len(current)} values, got {value!r}.")
        return type(current)(_coerce(f"{path}[{i}]", v, c) for i, (v, c) in enumerate(zip(value, current)))
    if isinstance(current, str) and not isinstance(value, str):
        return str(value)
    return value


def _example_of(node, leaf: str, path: str) -> Any:
    """A value of an Optional field's type (its current value is None), to convert against."""
    hint = typing.get_type_hints(type(node)).get(leaf)
    for kind in typing.get_args(hint) or (hint,):
        if kind in (float, int, str, bool):
            return kind()
    raise ConfigError(f"'{path}' cannot be set from the command line.")


def set_field(cfg, path: str, value: Any) -> None:
    """Set `cfg.<path>` (dotted) to `value`, converted to the field's type."""
    *parents, leaf = path.split(".")
    node, walked = cfg, []
    for name in parents:
        walked.append(name)
        if not dataclasses.is_dataclass(node) or name not in _field_names(node):
            raise _unknown(".".join(walked), name, node)
        node = getattr(node, name)
    if not dataclasses.is_dataclass(node) or leaf not in _field_names(node):
        raise _unknown(path, leaf, node)
    current = getattr(node, leaf)
    if current is None and value is not None:
        current = _example_of(node, leaf, path)
    if dataclasses.is_dataclass(current):
        if not isinstance(value, dict):
            raise ConfigError(f"'{path}' is a section; set one of its fields, e.g. '{path}.{_field_names(current)[0]}=...'.")
        for key, sub in value.items():
            set_field(current, key, sub)
        return
    setattr(node, leaf, _coerce(path, value, current))


def apply_overrides(cfg, overrides: Iterable[str]) -> None:
    """Apply `key.sub=value` strings to a config tree, in order."""
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"Override '{item}' must look like 'section.field=value'.")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as err:
            raise ConfigError(f"Override '{item}': value is not valid YAML ({err.problem}).") from None
        set_field(cfg, key.strip(), value)


def to_dict(cfg) -> dict:
    """Plain nested dict (tuples as lists) of a config tree, for YAML and rsl-rl."""
    def plain(value):
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        return value
    return plain(dataclasses.asdict(cfg))


def from_dict(cfg, data: dict) -> None:
    """Load values from a nested dict (e.g. a run's YAML) into a config tree."""
    if not isinstance(data, dict):
        raise ConfigError(f"Expected a mapping of config sections, got {type(data).__name__}.")
    for key, value in data.items():
        set_field(cfg, key, value)


ROOT_TOKEN = "{LEGGED_GYM_ROOT_DIR}"  # a path inside the checkout, in YAML: so that a run's configs load in any clone


def _rooted(value, old: str, new: str):
    """`value` with each string that starts with `old` starting with `new` instead, through dicts and lists."""
    if isinstance(value, dict):
        return {k: _rooted(v, old, new) for k, v in value.items()}
    if isinstance(value, list):
        return [_rooted(v, old, new) for v in value]
    if isinstance(value, str) and value.startswith(old):
        return new + value[len(old):]
    return value


def dump_yaml(cfg, path) -> None:
    with open(path, "w") as f:
        yaml.safe_dump(_rooted(to_dict(cfg), LEGGED_GYM_ROOT_DIR, ROOT_TOKEN), f, sort_keys=False)


def load_yaml(cfg, path) -> None:
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as err:
        raise ConfigError(f"Cannot read config '{path}': {err}. Delete or fix the file.") from None
    from_dict(cfg, _rooted(data or {}, ROOT_TOKEN, LEGGED_GYM_ROOT_DIR))
