"""Typed stage configs: a dataclass per stage whose fields carry their help text.

`field(default, "help")` declares a field; `nested(Cls, "help")` a whole config of another part
(the environment inside a trainer), written as its own TOML table (`[env]`) and reached with
`--set env.key=value`; `add_dataclass_flags` turns a config class into argparse flags;
`load_config` merges defaults < TOML file < `--set key=value` overrides and validates types.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tomllib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

from anyskill_cli.errors import AnyskillError

T = TypeVar("T")


def field(default: Any, help: str, metavar: str | None = None, **kw: Any) -> Any:
    """A dataclass field with a help string (used for --help and docs); `metavar` names its value in
    --help (default: the field's name in capitals)."""
    meta = {"help": help, **({"metavar": metavar} if metavar else {})}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda d=default: json.loads(json.dumps(d)), metadata=meta, **kw)
    return dataclasses.field(default=default, metadata=meta, **kw)


def nested(cls: type, help: str, exclude: tuple[str, ...] = ()) -> Any:
    """A field holding a whole `cls` config. `exclude`: its fields the outer config sets itself
    (a trainer's num_envs and seed); they cannot be set inside the table and are not saved with it."""
    return dataclasses.field(default_factory=cls, metadata={"help": help, "nested": cls, "exclude": tuple(exclude)})


def nested_fields(cls: type) -> dict[str, tuple[type, tuple[str, ...]]]:
    """{field name: (its config class, excluded keys)} for the nested fields of `cls`."""
    return {f.name: (f.metadata["nested"], f.metadata["exclude"]) for f in dataclasses.fields(cls) if "nested" in f.metadata}


DEVICES = ("auto", "cpu", "cuda")
PRECISIONS = ("fp32", "bf16", "auto")


def resolve_device(device: str, stage: str) -> str:
    """A `device` setting ('auto', 'cpu' or 'cuda') -> the torch device to use: 'auto' is 'cuda' when
    torch sees a GPU, else 'cpu'; 'cuda' without one is a one-line error naming `stage`."""
    import torch

    if device == "cuda" and not torch.cuda.is_available():
        raise AnyskillError(f"{stage}: device 'cuda' but torch sees no GPU here (`anyskill info` shows the torch "
                            "build); use --set device=auto or cpu")
    if device != "auto":
        return device
    return "cuda" if torch.cuda.is_available() else "cpu"


def cpu_has_bf16() -> bool:
    """Whether the CPU computes bf16 natively (AVX512-BF16 or AMX). Without it bf16 autocast is
    emulated and slower than fp32 (measured on an AVX-512 CPU without it: ViT-B-32 at 1.9 img/s
    in bf16 against 6.7 in fp32; with it, about 3x faster than fp32)."""
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return "avx512_bf16" in flags or "amx_bf16" in flags


def resolve_precision(precision: str, device: Any) -> str:
    """A `precision` setting ('fp32', 'bf16' or 'auto') on a torch device -> 'fp32' or 'bf16': 'auto'
    is bf16 on a GPU that computes it and on a CPU that computes it natively (`cpu_has_bf16`), else fp32."""
    if precision != "auto":
        return precision
    if getattr(device, "type", str(device)) == "cuda":
        import torch

        return "bf16" if torch.cuda.is_bf16_supported() else "fp32"
    return "bf16" if cpu_has_bf16() else "fp32"


def _field_types(cls: type) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def _is_optional(tp: Any) -> bool:
    """`X | None` (types.UnionType) or `Optional[X]` / `Union[X, None]` (typing.Union)."""
    return typing.get_origin(tp) in (typing.Union, types.UnionType) and type(None) in typing.get_args(tp)


def _unwrap_optional(tp: Any) -> Any:
    """`X | None` -> X; other types unchanged. Unions of several real types are not config types."""
    if not _is_optional(tp):
        return tp
    rest = [a for a in typing.get_args(tp) if a is not type(None)]
    if len(rest) != 1:
        raise TypeError(f"config field type {tp} is a union of several types; use one type or `X | None`")
    return rest[0]


def _coerce(name: str, value: Any, tp: Any, source: str) -> Any:
    if _is_optional(tp):
        if value is None:
            return None
        tp = _unwrap_optional(tp)
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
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


def load_config(cls: type[T], path: str | Path | None = None, overrides: dict[str, Any] | None = None,
                validate: bool = True) -> T:
    """Build a `cls` from its defaults, an optional TOML file, then overrides; unknown keys are errors.

    A nested config (see `nested`) is its own TOML table and `--set name.key=value`; an override
    may also give it whole as a dict (a saved config). `validate=False` skips the classes' own
    `validate()` (the tests of flag plumbing use it)."""
    known = _field_types(cls)
    subs = nested_fields(cls)
    values: dict[str, Any] = {}
    inner: dict[str, dict[str, Any]] = {name: {} for name in subs}
    if path is not None:
        p = Path(path)
        data = dict(read_toml(p, "--config"))
        for name in subs:
            table = data.pop(name, {})
            if not isinstance(table, dict):
                raise AnyskillError(f"{p}: '{name}' must be a table ([{name}]), got {table!r}")
            for key, value in table.items():
                inner[name][key] = _nested_value(cls, name, key, value, f"{p}: [{name}]")
        try:
            flat = _flatten(data)
        except AnyskillError as exc:
            raise AnyskillError(f"{p}: {exc}") from None
        for key, value in flat.items():
            if key not in known or key in subs:
                raise AnyskillError(f"{p}: unknown key '{key}' {_hint(cls, key)}")
            values[key] = _coerce(key, value, known[key], str(p))
    for key, value in (overrides or {}).items():
        name, dot, sub = key.partition(".")
        if dot and name in subs:
            inner[name][sub] = _nested_value(cls, name, sub, value, f"--set {key}")
        elif key in subs and isinstance(value, dict):
            for k, v in value.items():
                if k not in subs[key][1]:  # a saved table may hold keys the outer config sets
                    inner[key][k] = _nested_value(cls, key, k, v, f"'{key}'")
        elif key in known and key not in subs:
            values[key] = _coerce(key, value, known[key], f"--set {key}")
        else:
            raise AnyskillError(f"--set {key}=...: unknown key '{key}' {_hint(cls, key)}")
    for name, (sub_cls, _) in subs.items():
        values[name] = sub_cls(**inner[name])
    cfg = cls(**values)
    if validate:
        for name in subs:
            check = getattr(values[name], "validate", None)
            if callable(check):
                check()
        check = getattr(cfg, "validate", None)
        if callable(check):
            check()
    return cfg


def _nested_value(cls: type, name: str, key: str, value: Any, source: str) -> Any:
    sub_cls, exclude = nested_fields(cls)[name]
    types_ = _field_types(sub_cls)
    if key in exclude:
        raise AnyskillError(f"{source}: '{key}' is set at the top level of this config, not in [{name}]")
    if key not in types_:
        allowed = sorted(k for k in types_ if k not in exclude)
        raise AnyskillError(f"{source}: unknown key '{key}' (known in [{name}]: {', '.join(allowed)})")
    return _coerce(f"{name}.{key}", value, types_[key], source)


def _hint(cls: type, key: str) -> str:
    """'(known: ...)', or where a key of a nested config lives when `key` names one as `name_key`."""
    for name, (sub_cls, exclude) in nested_fields(cls).items():
        rest = key[len(name) + 1:] if key.startswith(name + "_") else ""
        if rest and rest in _field_types(sub_cls) and rest not in exclude:
            return f"(it is '{rest}' in the [{name}] table: --set {name}.{rest}=...)"
    names = [k for k in _field_types(cls) if k not in nested_fields(cls)]
    names += [f"{n}.KEY" for n in nested_fields(cls)]
    return f"(known: {', '.join(sorted(names))})"


def _flatten(data: dict[str, Any], prefix: str = "", where: dict[str, str] | None = None) -> dict[str, Any]:
    """TOML tables are sections for readability only: [ppo] lr = 1 is the key 'lr'. A key set in two
    sections ([ppo] lr and [discriminator] lr) is an error, not a silent overwrite."""
    where = {} if where is None else where
    out: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, dict) and key not in ("categories", "overrides"):
            out.update(_flatten(value, f"{prefix}[{key}] ", where))
        else:
            section = prefix.strip() or "the top level"
            if key in where:
                raise AnyskillError(f"'{key}' is set in {where[key]} and again in {section}; a config key may "
                                    "appear once (sections only group keys)")
            where[key] = section
            out[key] = value
    return out


def config_to_dict(cfg: Any) -> dict[str, Any]:
    """The config as JSON-able data; a nested config is a dict without its excluded keys."""
    out = dataclasses.asdict(cfg)
    for name, (_, exclude) in nested_fields(type(cfg)).items():
        out[name] = {k: v for k, v in out[name].items() if k not in exclude}
    return out


def refuse_shape_changes(cfg: Any, saved: dict[str, Any], keys: tuple[str, ...]) -> None:
    """`--resume` with a `--set` that changes a setting fixing the shape of what the checkpoint
    holds (a layer's width, the number of envs): a one-line error before anything loads."""
    for key in keys:
        if key in saved and getattr(cfg, key) != saved[key]:
            raise AnyskillError(f"--set {key}: a resumed run keeps the shapes of its networks, buffers and envs "
                                f"({key} = {saved[key]}); start a new run to change it")


def _flag_help(help_: str, default: Any) -> str:
    # A help text that already says what an empty value means ("default: the run's library") keeps
    # its own wording; a second "(default none)" beside it would contradict it.
    if "default" in help_.lower():
        return help_
    shown = "none" if default in (None, "") else default
    return f"{help_} (default {shown})"


def add_dataclass_flags(parser: argparse.ArgumentParser, cls: type, skip: tuple[str, ...] = ()) -> None:
    """Add a `--field-name` flag for every field of `cls` not in `skip`.

    Every flag defaults to None, so an unset flag keeps the config's value (or the TOML file's).
    bool: --x / --no-x. int, float, str and `X | None` of those: one value. list: comma-separated
    or a JSON list. dict: a JSON object. Values are coerced and checked by `load_config`.
    """
    types_ = _field_types(cls)
    for f in dataclasses.fields(cls):
        if f.name in skip or "nested" in f.metadata:  # a nested config: --set name.key=value
            continue
        tp = _unwrap_optional(types_[f.name])
        origin = typing.get_origin(tp) or tp
        flag = "--" + f.name.replace("_", "-")
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = None
        help_ = _flag_help(f.metadata.get("help", ""), default)
        if tp is bool:
            parser.add_argument(flag, dest=f.name, default=None, action=argparse.BooleanOptionalAction, help=help_)
        elif tp in (int, float, str):
            parser.add_argument(flag, dest=f.name, default=None, metavar=f.metadata.get("metavar", f.name.upper()), help=help_)
        elif origin in (list, tuple):
            parser.add_argument(flag, dest=f.name, default=None, metavar="A,B,...", help=help_ + "; comma-separated or a JSON list")
        elif origin is dict:
            parser.add_argument(flag, dest=f.name, default=None, metavar="JSON", help=help_ + "; a JSON object")
        else:  # a new field type must be given a flag here, not skipped silently
            raise TypeError(f"{cls.__name__}.{f.name}: no command-line flag for type {tp}; extend add_dataclass_flags")


def config_class(spec: str | type) -> type:
    """A command's `CONFIG`: the class itself or "module:Class" (imported only when needed)."""
    if isinstance(spec, type):
        return spec
    import importlib

    module, _, name = spec.partition(":")
    return getattr(importlib.import_module(module), name)


def flags_to_overrides(args: argparse.Namespace, cls: type) -> dict[str, Any]:
    return {f.name: getattr(args, f.name) for f in dataclasses.fields(cls)
            if "nested" not in f.metadata and getattr(args, f.name, None) is not None}
