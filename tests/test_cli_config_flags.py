"""Every field of every stage config reaches its command line (or is Python-only on purpose).

Commands declare their config as a module-level `CONFIG` ("module:Class", the class, or for
commands with actions a dict {action: config}); the test walks the real argparse tree, so a new
command or a new field is checked without touching this file.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import importlib
import typing
from pathlib import Path
from typing import Any, Optional

import pytest

from anyskill_cli import cli
from anyskill_cli.config import (_unwrap_optional, add_dataclass_flags, config_class, flags_to_overrides, load_config,
                                 nested_fields, parse_set)

from conftest import BUNDLED, REPO

# Fields a user sets only from Python, with the reason; (class name, field) -> why. An entry that
# becomes reachable from the command line fails the test, so this list cannot go stale.
PYTHON_ONLY: dict[tuple[str, str], str] = {
    ("MakeDataConfig", "progress"): "reward-model make-data --quiet turns it off",
    ("CollectStatesConfig", "progress"): "collect-states --quiet turns it off",
}

# Config dataclasses that are not the config of a command, with where their fields are reached.
NESTED: dict[str, str] = {
    # train-llc's [env] table (config.nested): each key is checked below as --set env.<key>=...
    "EnvConfig": "train-llc --set env.<key>=...",
}


def _leaf_parsers(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
    for action in subs:
        for name, child in action.choices.items():
            yield from _leaf_parsers(child, path + (name,))


def _stage_commands() -> list[tuple[tuple[str, ...], argparse.ArgumentParser, type]]:
    out = []
    for path, parser in _leaf_parsers(cli.build_parser()):
        module = importlib.import_module("anyskill_cli.commands." + path[0].replace("-", "_"))
        spec = getattr(module, "CONFIG", None)
        for name in path[1:]:  # {action: config}, or {action: {sub-action: config}}
            spec = spec.get(name) if isinstance(spec, dict) else spec
        spec = None if isinstance(spec, dict) else spec
        if spec is not None:
            out.append((path, parser, config_class(spec)))
    return out


STAGES = _stage_commands()


def _sample(tp: Any, default: Any) -> tuple[Any, list[str]]:
    """A value unlike the default, and how it is written on the command line."""
    tp = _unwrap_optional(tp)
    inner = (typing.get_args(tp) or (str,))[0]
    if tp is bool:
        return (not default), []
    if tp is int:
        v = 3 if default != 3 else 4
        return v, [str(v)]
    if tp is float:
        v = 0.375 if default != 0.375 else 0.25
        return v, [repr(v)]
    if tp is str:
        return "sample_value", ["sample_value"]
    origin = typing.get_origin(tp)
    if origin in (list, tuple):
        v = {int: [5, 6], float: [0.5, 1.5]}.get(inner, ["a", "b"])
        return v, [",".join(str(x) for x in v)]
    if origin is dict:
        return {"k": 1}, ['{"k": 1}']
    raise AssertionError(f"no sample for type {tp}")


def _default(f: dataclasses.Field) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    return f.default_factory() if f.default_factory is not dataclasses.MISSING else None


def _fill(parser: argparse.ArgumentParser, field_action: argparse.Action | None, tokens: list[str]) -> list[str]:
    """Positionals in order (the field's own with its sample), then required options."""
    argv: list[str] = []
    for a in parser._actions:
        if a.option_strings or isinstance(a, argparse._SubParsersAction):
            continue
        if a is field_action:
            argv += tokens
        else:
            argv += ["x"] if a.nargs in (None, "+", 1) else []
    for a in parser._actions:
        if a.option_strings and a.required and a is not field_action:
            argv += [a.option_strings[0], "x"]
    return argv


def _reach(path, parser, cls, f, tp) -> tuple[str, Any] | None:
    """(how, parsed value) when the field is reachable from this command line, else None."""
    value, tokens = _sample(tp, _default(f))
    action = next((a for a in parser._actions if a.dest == f.name), None)
    if action is not None:
        if action.option_strings:
            if isinstance(action, argparse.BooleanOptionalAction):
                flag = next(o for o in action.option_strings if o.startswith("--no-") != value)
                argv = _fill(parser, None, []) + [flag]
            elif isinstance(action, argparse._AppendAction):  # repeated flag, one value each (texts hold commas)
                argv = _fill(parser, None, []) + [t for v in tokens[0].split(",") for t in (action.option_strings[0], v)]
            else:
                argv = _fill(parser, None, []) + [action.option_strings[0], *tokens]
        else:
            tokens = tokens[0].split(",") if action.nargs in ("+", "*") else tokens
            argv = _fill(parser, action, tokens)
        args = cli.build_parser().parse_args([*path, *argv])
        cfg = load_config(cls, None, flags_to_overrides(args, cls), validate=False)
        return " ".join(argv), getattr(cfg, f.name)
    if any(a.dest == "set" for a in parser._actions):
        argv = _fill(parser, None, []) + ["--set", f"{f.name}={tokens[0] if tokens else str(value).lower()}"]
        args = cli.build_parser().parse_args([*path, *argv])
        cfg = load_config(cls, None, parse_set(args.set), validate=False)
        return " ".join(argv), getattr(cfg, f.name)
    return None


def test_stage_commands_are_found():
    names = {" ".join(p) for p, _, _ in STAGES}
    assert {"retarget", "play-llc", "prompts enhance"} <= names, names


def _reach_nested(path, parser, cls, name, sub_cls, exclude) -> list[str]:
    """Keys of a nested config that `--set name.key=value` does not set; [] when all are reached."""
    hints = typing.get_type_hints(sub_cls)
    missing = []
    for f in dataclasses.fields(sub_cls):
        if f.name in exclude:
            continue
        value, tokens = _sample(hints[f.name], _default(f))
        argv = _fill(parser, None, []) + ["--set", f"{name}.{f.name}={tokens[0] if tokens else str(value).lower()}"]
        args = cli.build_parser().parse_args([*path, *argv])
        cfg = load_config(cls, None, parse_set(args.set), validate=False)
        if getattr(getattr(cfg, name), f.name) != value:
            missing.append(f"{name}.{f.name}")
    return missing


@pytest.mark.parametrize("path,parser,cls", STAGES, ids=[" ".join(p) for p, _, _ in STAGES])
def test_every_config_field_reaches_the_command_line(path, parser, cls):
    hints = typing.get_type_hints(cls)
    missing, stale = [], []
    subs = nested_fields(cls)
    for name, (sub_cls, exclude) in subs.items():
        missing += _reach_nested(path, parser, cls, name, sub_cls, exclude)
    for f in dataclasses.fields(cls):
        if f.name in subs:
            continue
        got = _reach(path, parser, cls, f, hints[f.name])
        key = (cls.__name__, f.name)
        if got is None:
            if key not in PYTHON_ONLY:
                missing.append(f.name)
            continue
        if key in PYTHON_ONLY:
            stale.append(f.name)
        expected, _ = _sample(hints[f.name], _default(f))
        assert got[1] == expected, f"anyskill {' '.join(path)} {got[0]}: {f.name} = {got[1]!r}, expected {expected!r}"
    assert not missing, f"anyskill {' '.join(path)}: no flag reaches {cls.__name__}.{', '.join(missing)}"
    assert not stale, f"PYTHON_ONLY lists {cls.__name__}.{', '.join(stale)}, which the command line reaches now"


def _config_classes() -> set[str]:
    """Names of the @dataclass classes named *Config anywhere in the package (read, not imported)."""
    names = set()
    for path in (REPO / "anyskill_cli").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef) and node.name.endswith("Config"):
                decos = {ast.unparse(d).split("(")[0] for d in node.decorator_list}
                if decos & {"dataclass", "dataclasses.dataclass"}:
                    names.add(node.name)
    return names


def test_every_config_class_belongs_to_a_command():
    declared = {cls.__name__ for _, _, cls in STAGES}
    orphans = _config_classes() - declared - set(NESTED)
    assert not orphans, (f"config classes no command declares as CONFIG: {', '.join(sorted(orphans))}; "
                         "set CONFIG in its command module or add it to NESTED with where it is reached")
    assert {"RetargetConfig", "PlayLLCConfig", "EnhanceConfig"} <= declared


@dataclasses.dataclass
class _AllTypes:
    name: str | None = None
    count: Optional[int] = None
    ratio: float = 0.5
    flag: bool = True
    sizes: list[int] = dataclasses.field(default_factory=lambda: [1])
    extra: dict[str, Any] = dataclasses.field(default_factory=dict)


def test_flags_for_every_field_type():
    parser = argparse.ArgumentParser()
    add_dataclass_flags(parser, _AllTypes)
    args = parser.parse_args(["--name", "a", "--count", "4", "--ratio", "2", "--no-flag", "--sizes", "7,8", "--extra", '{"x": 1}'])
    cfg = load_config(_AllTypes, None, flags_to_overrides(args, _AllTypes))
    assert cfg == _AllTypes(name="a", count=4, ratio=2.0, flag=False, sizes=[7, 8], extra={"x": 1})
    assert load_config(_AllTypes, None, flags_to_overrides(parser.parse_args([]), _AllTypes)) == _AllTypes()


def test_a_field_type_without_a_flag_is_an_error_not_a_silent_skip():
    @dataclasses.dataclass
    class Odd:
        where: Path = Path(".")

    with pytest.raises(TypeError, match="Odd.where"):
        add_dataclass_flags(argparse.ArgumentParser(), Odd)


@pytest.mark.parametrize("path,parser,cls", STAGES, ids=[" ".join(p) for p, _, _ in STAGES])
def test_help_shows_one_default_per_option(path, parser, cls):
    for a in parser._actions:
        assert (a.help or "").lower().count("default") <= 1, f"anyskill {' '.join(path)} {a.option_strings}: {a.help}"


def _unknown_skeleton(tmp_path: Path) -> tuple[Path, Path]:
    """The bundled walk with every joint renamed, and a joint map that names them."""
    import re

    roles = {
        "pelvis": "Hips", "torso": "Spine1", "head": "Head",
        "left_upper_arm": "LeftArm", "left_lower_arm": "LeftForeArm", "left_hand": "LeftHand",
        "right_upper_arm": "RightArm", "right_lower_arm": "RightForeArm", "right_hand": "RightHand",
        "left_thigh": "LeftUpLeg", "left_shin": "LeftLeg", "left_foot": "LeftFoot", "left_toe": "LeftToeBase",
        "right_thigh": "RightUpLeg", "right_shin": "RightLeg", "right_foot": "RightFoot", "right_toe": "RightToeBase",
    }
    src = tmp_path / "walk.bvh"
    src.write_text(re.sub(r"^(\s*(?:ROOT|JOINT)\s+)(\S+)", lambda m: m.group(1) + "bone" + m.group(2),
                          (BUNDLED / "walk.bvh").read_text(), flags=re.M))
    jm = tmp_path / "map.toml"
    jm.write_text("[joint_map]\n" + "".join(f'{k} = "bone{v}"\n' for k, v in roles.items()))
    return src, jm


def test_retarget_joint_map_through_the_cli(tmp_path, capsys):
    src, jm = _unknown_skeleton(tmp_path)
    assert cli.main(["retarget", str(src), "--out", str(tmp_path / "a"), "--jobs", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--joint-map" in err and len(err.splitlines()) == 1, err
    assert not (tmp_path / "a").exists()  # the failed run left nothing behind
    assert cli.main(["retarget", str(src), "--out", str(tmp_path / "b"), "--jobs", "1", "--quiet", "--joint-map", str(jm)]) == 0
    import json

    report = json.loads((tmp_path / "b" / "report.json").read_text())
    assert report["clips"]["walk"]["convention"] == "user"


def test_retarget_categories_through_the_cli(tmp_path):
    import tomllib

    cats = tmp_path / "cats.toml"
    cats.write_text('[clips.walk]\nsecondary = "dance"\nweight = 3.0\n')
    out = tmp_path / "lib"
    assert cli.main(["retarget", str(BUNDLED / "walk.bvh"), str(BUNDLED / "idle.bvh"), "--out", str(out), "--jobs", "1",
                     "--quiet", "--categories", str(cats)]) == 0
    by_name = {c["name"]: c for c in tomllib.loads((out / "library.toml").read_text())["clips"]}
    assert by_name["walk"]["secondary"] == "dance"


def test_env_table_is_the_environments_config(tmp_path):
    """train-llc's [env] table reaches EnvConfig; misplaced, unknown and old-style keys are one-line errors."""
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import llc_env_config

    cfg = load_config(TrainLLCConfig, REPO / "pipelines" / "llc_cpu.toml", {"env.init_fall_prob": "0", "seed": "7"})
    env = llc_env_config(cfg)
    assert (env.init_fall_prob, env.recovery_steps, env.num_envs, env.seed) == (0.0, 60, cfg.num_envs, 7)
    bad = tmp_path / "bad.toml"
    for text, match in [("[env]\nnum_envs = 3\n", "set at the top level"),
                        ("[env]\nfall_prob = 0.5\n", r"\[env\].*unknown key 'fall_prob'"),
                        ("[ppo]\nenv_init_fall_prob = 0.5\n", r"--set env.init_fall_prob")]:
        bad.write_text(text)
        with pytest.raises(AnyskillError, match=match):
            load_config(TrainLLCConfig, bad)
    with pytest.raises(AnyskillError, match=r"--set env_num_threads.*env.num_threads"):
        load_config(TrainLLCConfig, None, {"env_num_threads": "1"})
    # Runs saved before the table (flat env_* keys, env_extra) still load, keys and all.
    old = dict(vars(TrainLLCConfig()), env_init_fall_prob=0.0, env_extra={"random_heading": False})
    old.pop("env")
    env = TrainLLCConfig.from_saved(old).env
    assert (env.init_fall_prob, env.random_heading) == (0.0, False)


@pytest.mark.parametrize("stage", ["train-llc", "train-hlc"])
def test_cuda_without_a_gpu_is_one_line_and_writes_nothing(stage, bundled_library, tmp_path, capsys):
    import torch

    if torch.cuda.is_available():
        pytest.skip("this machine has a GPU")
    out = tmp_path / "run"
    argv = ([stage, "--motions", str(bundled_library)] if stage == "train-llc" else
            [stage, "--llc", str(tmp_path), "--text", "raise both arms above the head"])
    assert cli.main(argv + ["--set", "device=cuda", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "device 'cuda' but torch sees no GPU" in err and len(err.splitlines()) == 1, err
    assert not out.exists()
