"""Typed stage configs: a dataclass per stage whose fields carry their help text.

`field(default, "help")` declares a field; `add_dataclass_flags` turns a config class into argparse
flags; `load_config` merges defaults < TOML file < `--set key=value` overrides and validates types.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tomllib
import typing
from pathlib import Path
from typing import Any, TypeVar

from anyskill_cli.errors import AnyskillError

T = TypeVar("T")


def field(default: Any, help: str, **kw: Any) -> Any:
    """A dataclass field with a help string (used for --help and docs)."""
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda d=default: json.loads(json.dumps(d)), metadata={"help": help}, **kw)
    return dataclasses.field(default=default, metadata={"help": help}, **kw)


def _field_types(cls: type) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def _coerce(name: str, value: Any, tp: Any, source: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin is typing.Union or (origin is not None and str(origin) == "<class 'types.UnionType'>"):
        if value is None and type(None) in args:
            return None
        tp = next(a for a in args if a is not type(None))
        origin = typing.get_origin(tp)
    try:
        if tp is bool:
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.lower() in ("1", "true", "yes", "on"):
                return True
            if isinstance(value, str) and value.lower() in ("0", "false", "no", "off"):
                return False
            raise ValueError(value)
        if tp is int:
            if isinstance(value, float) and not value.is_integer():
                raise ValueError(value)
            return int(value)
        if tp is float:
            return float(value)
        if tp is str:
            return str(value)
        if origin in (list, tuple):
            if isinstance(value, str):
                value = json.loads(value) if value.strip().startswith("[") else [v for v in value.split(",") if v]
            (inner,) = args[:1] or (Any,)
            return [(_coerce(name, v, inner, source) if inner is not Any else v) for v in value]
        if origin is dict:
            if isinstance(value, str):
                value = json.loads(value)
            return dict(value)
    except (ValueError, TypeError, json.JSONDecodeError):
        raise AnyskillError(f"{source}: '{name}' must be of type {getattr(tp, '__name__', tp)}, got {value!r}") from None
    return value


def parse_set(items: list[str] | None) -> dict[str, str]:
    """Parse `--set key=value` items into a dict (values stay strings until coerced)."""
    out: dict[str, str] = {}
    for item in items or []:
        if "=" not in item:
            raise AnyskillError(f"--set {item!r}: expected key=value, for example --set max_updates=2")
        key, value = item.split("=", 1)
        out[key.strip()] = value.strip()
    return out


def read_toml(path: str | Path, flag: str) -> dict[str, Any]:
    """Parse a user TOML file given with `flag`; a missing or malformed file is a one-line error."""
    from anyskill_cli.errors import InputFileError

    p = Path(path)
    if not p.is_file():
        raise AnyskillError(f"{flag} {p}: file not found")
    try:
        return tomllib.loads(p.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputFileError(p, f"not valid TOML ({exc})") from None


def load_config(cls: type[T], path: str | Path | None = None, overrides: dict[str, Any] | None = None) -> T:
    """Build a `cls` from its defaults, an optional TOML file, then overrides; unknown keys are errors."""
    types = _field_types(cls)
    values: dict[str, Any] = {}
    if path is not None:
        p = Path(path)
        data = read_toml(p, "--config")
        for key, value in _flatten(data).items():
            if key not in types:
                raise AnyskillError(f"{p}: unknown key '{key}' (known: {', '.join(sorted(types))})")
            values[key] = _coerce(key, value, types[key], str(p))
    for key, value in (overrides or {}).items():
        if key not in types:
            raise AnyskillError(f"--set {key}=...: unknown key '{key}' (known: {', '.join(sorted(types))})")
        values[key] = _coerce(key, value, types[key], f"--set {key}")
    cfg = cls(**values)
    validate = getattr(cfg, "validate", None)
    if callable(validate):
        validate()
    return cfg


def _flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """TOML tables are sections for readability only: [ppo] lr = 1 is the key 'lr'."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, dict) and key not in ("categories", "overrides"):
            out.update(_flatten(value, prefix))
        else:
            out[key] = value
    return out


def config_to_dict(cfg: Any) -> dict[str, Any]:
    return dataclasses.asdict(cfg)


def add_dataclass_flags(parser: argparse.ArgumentParser, cls: type, skip: tuple[str, ...] = ()) -> None:
    """Add `--field-name` flags for every scalar field of `cls` (default None: unset keeps the config's)."""
    types = _field_types(cls)
    for f in dataclasses.fields(cls):
        if f.name in skip:
            continue
        tp = types[f.name]
        flag = "--" + f.name.replace("_", "-")
        help_ = f.metadata.get("help", "")
        default = f.default if f.default is not dataclasses.MISSING else None
        default = "none" if default in (None, "") else default
        if tp is bool:
            parser.add_argument(flag, dest=f.name, default=None, action=argparse.BooleanOptionalAction, help=f"{help_} (default {default})")
        elif tp in (int, float, str) or typing.get_origin(tp) is typing.Union:
            parser.add_argument(flag, dest=f.name, default=None, metavar=f.name.upper(), help=f"{help_} (default {default})")


def flags_to_overrides(args: argparse.Namespace, cls: type) -> dict[str, Any]:
    return {f.name: getattr(args, f.name) for f in dataclasses.fields(cls) if getattr(args, f.name, None) is not None}
