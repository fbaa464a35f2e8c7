"""Evaluation suites: one TOML file naming the methods, inputs and texts of a whole table.

    suite = load_suite("eval/table1.toml")            # parsed and validated, paths resolved
    for method in suite.methods:
        for entry in method.entries:                  # (input path, text id, text)
            ...
    check_inputs(suite)                               # every input exists, else one-line error

The format (`anyskill-eval-suite`, version 1) is documented in eval/README.md. Relative paths are
resolved against `root` (itself relative to the suite file's folder; default that folder).
Inputs may hold `{id}`, `{slug}` and `{index}`, filled in per text, so one line names a policy per
instruction; an input without them is evaluated against every text (an LLC run, a reference clip).
"""

from __future__ import annotations

import re
import string
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from anyskill_cli.config import read_toml
from anyskill_cli.errors import AnyskillError, InputFileError

FORMAT_NAME = "anyskill-eval-suite"
FORMAT_VERSION = 1
TOP_KEYS = ("format", "version", "name", "description", "root", "texts", "settings", "methods")
TEXT_KEYS = ("file", "first", "ids", "list")
METHOD_KEYS = ("name", "inputs", "kind", "texts", "description")
KINDS = ("hlc", "llc", "motion")
PLACEHOLDERS = ("id", "slug", "index")


@dataclass(frozen=True)
class SuiteText:
    id: str
    text: str
    index: int  # 1-based position in the suite's text list


@dataclass(frozen=True)
class SuiteEntry:
    input: Path
    text: SuiteText


@dataclass
class SuiteMethod:
    name: str
    kind: str | None  # None: `anyskill eval` infers it from the input
    entries: list[SuiteEntry]
    description: str = ""


@dataclass
class Suite:
    path: Path
    name: str
    description: str
    root: Path
    texts: list[SuiteText]
    settings: dict[str, Any]
    methods: list[SuiteMethod] = field(default_factory=list)


def slug(text: str, width: int = 60) -> str:
    """A file-name form of a text: lower case, runs of other characters as '-'."""
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:width].rstrip("-") or "text"


def _unknown(path: Path, where: str, keys: Any, known: tuple[str, ...]) -> None:
    extra = sorted(set(keys) - set(known))
    if extra:
        raise InputFileError(path, f"{where}unknown key(s) {', '.join(extra)} (known: {', '.join(known)})")


def _str_list(path: Path, where: str, value: Any) -> list[str]:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) and v.strip() for v in value):
        raise InputFileError(path, f"{where} must be a non-empty list of strings")
    return [v.strip() for v in value]


def _texts(path: Path, root: Path, table: Any) -> list[SuiteText]:
    if not isinstance(table, dict):
        raise InputFileError(path, '[texts] is missing; name a prompt file (file = "prompts/eval.yaml") or a list')
    _unknown(path, "[texts]: ", table, TEXT_KEYS)
    if ("file" in table) == ("list" in table):
        raise InputFileError(path, "[texts] needs exactly one of file (a prompt file) or list (the texts themselves)")
    if "list" in table:
        if "first" in table or "ids" in table:
            raise InputFileError(path, "[texts]: first and ids select from a file; leave them out with list")
        items = [(f"text-{i:03d}", t) for i, t in enumerate(_str_list(path, "[texts] list", table["list"]), 1)]
    else:
        from anyskill_cli.prompts.format import load_prompt_file

        if not isinstance(table["file"], str):
            raise InputFileError(path, "[texts] file must be a path string")
        prompts = load_prompt_file(root / table["file"]).prompts
        items = [(p.id or f"text-{i:03d}", p.text) for i, p in enumerate(prompts, 1) if p.weight > 0]
        if "ids" in table:
            by_id = dict(items)
            ids = _str_list(path, "[texts] ids", table["ids"])
            missing = [i for i in ids if i not in by_id]
            if missing:
                raise InputFileError(path, f"[texts] ids: {', '.join(missing)} not in {table['file']}; "
                                           f"see `anyskill prompts list {root / table['file']}`")
            items = [(i, by_id[i]) for i in ids]
        if "first" in table:
            first = table["first"]
            if not isinstance(first, int) or isinstance(first, bool) or not 1 <= first <= len(items):
                raise InputFileError(path, f"[texts] first = {first!r}: use a whole number from 1 to {len(items)}")
            items = items[:first]
    seen: dict[str, str] = {}
    for tid, text in items:
        key = re.sub(r"[^a-z0-9]+", " ", text.lower()).strip()
        if tid in seen.values() or key in seen:
            raise InputFileError(path, f"[texts]: {text!r} ({tid}) is listed twice")
        seen[key] = tid
    return [SuiteText(tid, text, i) for i, (tid, text) in enumerate(items, 1)]


def _placeholders(path: Path, where: str, template: str) -> set[str]:
    try:
        names = {f for _, f, _, _ in string.Formatter().parse(template) if f is not None}
    except ValueError as exc:
        raise InputFileError(path, f"{where}: {template!r} is not a valid template ({exc}); write braces as {{{{ }}}}") from None
    bad = names - set(PLACEHOLDERS)
    if bad:
        raise InputFileError(path, f"{where}: unknown placeholder {{{sorted(bad)[0]}}} in {template!r} (known: {{id}}, {{slug}}, {{index}})")
    return names


def _method(path: Path, root: Path, i: int, table: Any, texts: list[SuiteText]) -> SuiteMethod:
    where = f"[[methods]] {i + 1}"
    if not isinstance(table, dict):
        raise InputFileError(path, f"{where} must be a table with name and inputs")
    _unknown(path, f"{where}: ", table, METHOD_KEYS)
    name = table.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputFileError(path, f"{where} has no name")
    where = f"method {name!r}"
    kind = table.get("kind")
    if kind is not None and kind not in KINDS:
        raise InputFileError(path, f"{where}: kind {kind!r} is not one of {', '.join(KINDS)}")
    inputs = table.get("inputs")
    inputs = [inputs] if isinstance(inputs, str) else inputs
    inputs = _str_list(path, f"{where} inputs", inputs)
    mine = texts
    if "texts" in table:
        wanted = _str_list(path, f"{where} texts", table["texts"])
        by = {t.id: t for t in texts} | {t.text: t for t in texts}
        missing = [w for w in wanted if w not in by]
        if missing:
            raise InputFileError(path, f"{where} texts: {missing[0]!r} is not one of the suite's texts (give an id or the exact text)")
        mine = [by[w] for w in wanted]
    entries = []
    for template in inputs:
        _placeholders(path, where, template)
        for t in mine:
            filled = template.format(id=t.id, slug=slug(t.text), index=t.index)
            entries.append(SuiteEntry((root / filled).resolve() if not Path(filled).is_absolute() else Path(filled), t))
    return SuiteMethod(name.strip(), kind, entries, str(table.get("description", "")))


def load_suite(path: str | Path) -> Suite:
    """Parse and validate a suite file; the first problem is a one-line InputFileError."""
    p = Path(path)
    data = read_toml(p, "--suite")
    _unknown(p, "", data, TOP_KEYS)
    if data.get("format", FORMAT_NAME) != FORMAT_NAME:
        raise InputFileError(p, f"format {data['format']!r} is not {FORMAT_NAME!r}; is this an evaluation suite?")
    version = data.get("version", FORMAT_VERSION)
    if not isinstance(version, int) or version > FORMAT_VERSION:
        raise InputFileError(p, f"suite version {version!r} is newer than this anyskill reads ({FORMAT_VERSION}); upgrade anyskill")
    root_value = data.get("root", ".")
    if not isinstance(root_value, str):
        raise InputFileError(p, "root must be a path string (relative to the suite file's folder)")
    root = p.parent / root_value
    texts = _texts(p, root, data.get("texts"))
    settings = data.get("settings", {})
    if not isinstance(settings, dict) or any(isinstance(v, dict) for v in settings.values()):
        raise InputFileError(p, "[settings] must be one table of `anyskill eval` settings (key = value), without sub-tables")
    tables = data.get("methods")
    if not isinstance(tables, list) or not tables:
        raise InputFileError(p, 'no [[methods]]; add at least one: [[methods]] name = "..." inputs = ["..."]')
    methods = [_method(p, root, i, t, texts) for i, t in enumerate(tables)]
    names = [m.name for m in methods]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup:
        raise InputFileError(p, f"method {dup!r} is named twice; each row of the table needs its own name")
    return Suite(p, str(data.get("name", p.stem)), str(data.get("description", "")), root.resolve(), texts,
                 dict(settings), methods)


def check_inputs(suite: Suite) -> None:
    """Raise on the first input that does not exist, naming the method, the text and the path."""
    for m in suite.methods:
        missing = [e for e in m.entries if not e.input.exists()]
        if missing:
            e = missing[0]
            more = f" (and {len(missing) - 1} more of this method)" if len(missing) > 1 else ""
            raise AnyskillError(f"{suite.path}: method {m.name!r}, text {e.text.id}: input {e.input} not found{more}; "
                                "train or export it first, or fix its inputs line")
