"""Source skeleton conventions (joint maps) as data, and their detection from joint names."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from anyskill_cli.errors import InputFileError

TABLE = Path(__file__).resolve().parent.parent / "data" / "conventions.toml"

SIDES = ("left", "right")
LIMB_ROLES = tuple(f"{s}_{p}" for s in SIDES for p in ("upper_arm", "lower_arm", "hand", "thigh", "shin", "foot"))
REQUIRED_ROLES = ("pelvis", "torso", "head") + LIMB_ROLES
OPTIONAL_ROLES = ("left_toe", "right_toe")


@dataclass(frozen=True)
class JointMap:
    """Role -> source joint index; toes may be a joint index or ('end', joint index)."""

    convention: str
    joints: dict[str, int]
    toes: dict[str, tuple[str, int]]  # side -> ("joint", j) | ("end", j)


def _norm(name: str) -> str:
    return name.split(":")[-1].strip().lower()


def load_tables(path: Path = TABLE) -> dict[str, dict]:
    return tomllib.loads(path.read_text())


def _resolve(table: dict, names: list[str], end_sites: dict[int, object]) -> tuple[dict[str, int], dict[str, tuple[str, int]], list[str]]:
    index = {_norm(n): j for j, n in enumerate(names)}
    joints: dict[str, int] = {}
    toes: dict[str, tuple[str, int]] = {}
    missing = []
    for role in REQUIRED_ROLES + OPTIONAL_ROLES:
        options = table.get(role)
        if options is None:
            if role in REQUIRED_ROLES:
                missing.append(role)
            continue
        options = [options] if isinstance(options, str) else list(options)
        found = None
        for opt in options:
            if opt.startswith("end:"):
                j = index.get(_norm(opt[4:]))
                if j is not None and j in end_sites:
                    found = ("end", j)
                    break
            elif _norm(opt) in index:
                found = ("joint", index[_norm(opt)])
                break
        if found is None:
            if role in REQUIRED_ROLES:
                missing.append(f"{role} ({' or '.join(options)})")
            continue
        if role in OPTIONAL_ROLES:
            toes[role.split("_")[0]] = found
        else:
            joints[role] = found[1]
    return joints, toes, missing


def detect(names: list[str], end_sites: dict[int, object], path: str, joint_map: dict | None = None) -> JointMap:
    """Pick the convention whose required joints are all present (or apply a user joint map)."""
    if joint_map is not None:
        joints, toes, missing = _resolve(joint_map, names, end_sites)
        if missing:
            raise InputFileError(path, f"the joint map does not resolve roles: {', '.join(missing)}; edit the [joint_map] table")
        return JointMap("user", joints, toes)
    best = None
    for conv, table in load_tables().items():
        joints, toes, missing = _resolve(table, names, end_sites)
        if not missing:
            return JointMap(conv, joints, toes)
        if best is None or len(missing) < len(best[1]):
            best = (conv, missing)
    hint = f"closest convention '{best[0]}' lacks {', '.join(best[1][:4])}" if best else "no conventions loaded"
    raise InputFileError(
        path,
        f"unknown skeleton convention ({hint}); pass --joint-map FILE with a [joint_map] table mapping the 15 roles to joint names",
    )


def read_joint_map(path: str | Path) -> dict:
    from anyskill_cli.config import read_toml

    p = Path(path)
    data = read_toml(p, "--joint-map")
    table = data.get("joint_map", data)
    unknown = set(table) - set(REQUIRED_ROLES) - set(OPTIONAL_ROLES)
    if unknown:
        raise InputFileError(p, f"unknown roles {sorted(unknown)}; valid roles: {', '.join(REQUIRED_ROLES + OPTIONAL_ROLES)}")
    return table
