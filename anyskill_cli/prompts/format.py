"""Instruction files: read, write, validate, and turn into (text, weight) lists for training.

A prompt file is YAML. The published AnySkill form is a list of {weight, text}, either bare or under
a top-level `texts:` key; both are read as-is. Our files add a header (`format`, `version`, `name`)
and optional per-entry fields; `prompts/README.md` documents every field.
"""

from __future__ import annotations

import dataclasses
import os
import random
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Sequence

from anyskill_cli.errors import InputFileError

FORMAT_NAME = "anyskill-prompts"
FORMAT_VERSION = 1
# Order in which fields are written; `text` and `weight` are the only required ones.
FIELDS = ("id", "weight", "text", "original", "enhanced", "category", "source", "method", "model", "error")
METHODS = ("manual", "rules", "llm", "none")
HEADER_KEYS = ("format", "version", "name", "description", "texts")


@dataclass
class Prompt:
    """One instruction. `text` is what training uses (the enhanced form when there is one)."""

    text: str
    weight: float = 1.0
    id: str | None = None
    original: str | None = None  # the instruction as first written
    enhanced: str | None = None  # its rewrite (equal to `text` once enhanced)
    category: str | None = None  # gesture, pose, locomotion, dance, sports, martial_arts, ...
    source: str | None = None  # where the original came from (anyskill, humanml3d, user, ...)
    method: str | None = None  # how `enhanced` was made: manual, rules, llm, none
    model: str | None = None  # LLM model name or rules version that made `enhanced`
    error: str | None = None  # why enhancement failed; `text` then keeps the original

    def to_dict(self) -> dict[str, Any]:
        """The entry as written to YAML: fields in FIELDS order, unset ones left out."""
        data = dataclasses.asdict(self)
        return {k: data[k] for k in FIELDS if data[k] is not None}


@dataclass
class PromptFile:
    """A parsed prompt file: its prompts plus the optional header."""

    prompts: list[Prompt]
    name: str | None = None
    description: str | None = None
    path: str | None = None


@dataclass(frozen=True)
class Problem:
    """One validation finding, printed as a single line."""

    path: str
    message: str
    index: int | None = None
    id: str | None = None
    line: int | None = None

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line is not None else self.path
        if self.index is not None:
            where += f": entry {self.index}"
            if self.id:
                where += f" (id {self.id})"
        return f"{where}: {self.message}"


def prompts_dir() -> Path:
    """The `prompts/` data folder (source tree, or <prefix>/share/anyskill when installed)."""
    from anyskill_cli.paths import data_dir

    return data_dir("prompts")


def shipped_files() -> list[Path]:
    """Every YAML prompt file shipped in `prompts/`, sorted by name."""
    return sorted(prompts_dir().glob("*.yaml"))


def _entry_lines(text: str) -> list[int]:
    """1-based line of each entry of the prompt list (empty when the layout is unexpected)."""
    import yaml

    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return []
    if isinstance(node, yaml.MappingNode):
        node = next((v for k, v in node.value if getattr(k, "value", None) == "texts"), None)
    if not isinstance(node, yaml.SequenceNode):
        return []
    return [item.start_mark.line + 1 for item in node.value]


def _parse(path: str, text: str) -> tuple[PromptFile | None, list[Problem]]:
    """Parse YAML text into a PromptFile, collecting every problem instead of stopping at the first."""
    import yaml

    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        reason = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        return None, [Problem(path, f"not valid YAML ({reason})", line=line)]
    name = description = None
    if isinstance(data, dict):
        problems = []
        fmt = data.get("format", FORMAT_NAME)
        if fmt != FORMAT_NAME:
            problems.append(Problem(path, f"format is {fmt!r}, expected {FORMAT_NAME!r}"))
        version = data.get("version", FORMAT_VERSION)
        if not isinstance(version, int) or version > FORMAT_VERSION:
            problems.append(Problem(path, f"format version {version!r} is newer than this anyskill reads "
                                          f"({FORMAT_VERSION}); upgrade anyskill"))
        for key in data:
            if key not in HEADER_KEYS:
                problems.append(Problem(path, f"unknown top-level key {key!r} (known: {', '.join(HEADER_KEYS)})"))
        if "texts" not in data:
            problems.append(Problem(path, "no 'texts:' list; a prompt file is a list of {weight, text} entries"))
        if problems:
            return None, problems
        name, description, data = data.get("name"), data.get("description"), data["texts"]
    if not isinstance(data, list):
        kind = "empty" if data is None else type(data).__name__
        return None, [Problem(path, f"expected a list of {{weight, text}} entries, found {kind}")]
    lines = _entry_lines(text)
    prompts: list[Prompt] = []
    problems: list[Problem] = []
    for i, entry in enumerate(data):
        line = lines[i] if i < len(lines) else None
        prompt, entry_problems = _parse_entry(path, i, entry, line)
        problems += entry_problems
        if prompt is not None:
            prompts.append(prompt)
    return PromptFile(prompts, name=name, description=description, path=path), problems


def _parse_entry(path: str, i: int, entry: Any, line: int | None) -> tuple[Prompt | None, list[Problem]]:
    def problem(msg: str) -> Problem:
        return Problem(path, msg, index=i, id=entry_id, line=line)

    entry_id = None
    if not isinstance(entry, dict):
        return None, [Problem(path, f"expected a mapping with 'weight' and 'text', found {type(entry).__name__}",
                              index=i, line=line)]
    entry_id = str(entry["id"]) if entry.get("id") is not None else None
    problems = [problem(f"unknown field {k!r} (known: {', '.join(FIELDS)})") for k in entry if k not in FIELDS]
    text = entry.get("text")
    if "text" not in entry:
        problems.append(problem("missing field 'text'"))
    elif not isinstance(text, str) or not text.strip():
        problems.append(problem(f"'text' must be a non-empty string, found {text!r}"))
    weight = entry.get("weight")
    if "weight" not in entry:
        problems.append(problem("missing field 'weight'"))
    elif isinstance(weight, bool) or not isinstance(weight, (int, float)) or weight != weight:
        problems.append(problem(f"'weight' must be a number, found {weight!r}"))
    elif weight < 0:
        problems.append(problem(f"negative weight {weight}; weights are relative sampling rates >= 0"))
    for key in FIELDS[3:]:
        value = entry.get(key)
        if value is not None and not isinstance(value, str):
            problems.append(problem(f"'{key}' must be a string, found {value!r}"))
    method = entry.get("method")
    if isinstance(method, str) and method not in METHODS:
        problems.append(problem(f"unknown method {method!r} (known: {', '.join(METHODS)})"))
    if problems:
        return None, problems
    values = {k: entry.get(k) for k in FIELDS}
    values["id"] = entry_id
    values["weight"] = float(weight)
    values["text"] = text.strip()
    return Prompt(**values), []


def _read_text(path: str | Path) -> str:
    p = Path(path)
    if not p.is_file():
        raise InputFileError(str(p), "file not found; pass a prompt YAML file such as prompts/quickstart.yaml")
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(str(p), f"cannot be read ({exc})") from None


def load_prompt_file(path: str | Path) -> PromptFile:
    """Read a prompt file (ours or the published form); raises InputFileError on the first problem."""
    parsed, problems = _parse(str(path), _read_text(path))
    if problems:
        first = problems[0]
        extra = f" (and {len(problems) - 1} more; run `anyskill prompts validate {path}`)" if len(problems) > 1 else ""
        where = f"entry {first.index}: " if first.index is not None else ""
        raise InputFileError(str(path), where + first.message + extra, line=first.line)
    assert parsed is not None
    return parsed


def read_prompts(path: str | Path) -> list[Prompt]:
    """The prompts of a file, in file order."""
    return load_prompt_file(path).prompts


def _normalize(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", " ", text.lower()).strip()


def validate_prompts(prompts: Sequence[Prompt], path: str, check_tokens: bool = True) -> list[Problem]:
    """File-level checks on parsed prompts: duplicates, all-zero weights, texts over CLIP's context."""
    problems: list[Problem] = []
    if not prompts:
        return [Problem(path, "no prompts in the file")]
    if all(p.weight == 0 for p in prompts):
        problems.append(Problem(path, "every weight is 0, so nothing can be sampled"))
    seen_ids: dict[str, int] = {}
    seen_texts: dict[str, int] = {}
    for i, p in enumerate(prompts):
        if p.id is not None:
            if p.id in seen_ids:
                problems.append(Problem(path, f"duplicate id (first used by entry {seen_ids[p.id]})", i, p.id))
            seen_ids.setdefault(p.id, i)
        key = _normalize(p.text)
        if key in seen_texts:
            problems.append(Problem(path, f"duplicate text (same as entry {seen_texts[key]}): {p.text!r}", i, p.id))
        seen_texts.setdefault(key, i)
    if check_tokens:
        from anyskill_cli.prompts.tokens import CONTEXT_LENGTH, count_tokens

        for i, p in enumerate(prompts):
            for name in ("text", "enhanced"):
                value = getattr(p, name)
                if value is None or (name == "enhanced" and value == p.text):
                    continue
                n = count_tokens(value)
                if n > CONTEXT_LENGTH:
                    problems.append(Problem(path, f"'{name}' is {n} CLIP tokens, over the {CONTEXT_LENGTH}-token "
                                                  f"context; shorten it or run `anyskill prompts enhance`", i, p.id))
    return problems


def check_file(path: str | Path, check_tokens: bool = True) -> tuple[PromptFile | None, list[Problem]]:
    """Parse and validate a file, returning every problem found (an empty list means it is valid)."""
    p = Path(path)
    if not p.is_file():
        return None, [Problem(str(p), "file not found")]
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        return None, [Problem(str(p), f"cannot be read ({exc})")]
    parsed, problems = _parse(str(p), text)
    if parsed is not None:
        problems += validate_prompts(parsed.prompts, str(p), check_tokens=check_tokens)
    return parsed, problems


def dump_prompt_file(prompts: Iterable[Prompt], name: str | None = None, description: str | None = None) -> str:
    """The YAML text of a prompt file in our format (one line per field, no wrapping)."""
    import yaml

    data: dict[str, Any] = {"format": FORMAT_NAME, "version": FORMAT_VERSION}
    if name:
        data["name"] = name
    if description:
        data["description"] = description
    data["texts"] = [p.to_dict() for p in prompts]
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=10_000, default_flow_style=False)


def write_atomic(path: str | Path, text: str) -> None:
    """Write `text` to `path` via a temporary file in the same folder, so no half-written file remains."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_prompt_file(path: str | Path, prompts: Iterable[Prompt], name: str | None = None,
                      description: str | None = None) -> None:
    """Write prompts in our format, atomically."""
    write_atomic(path, dump_prompt_file(prompts, name=name, description=description))


def _as_prompts(source: str | Path | Sequence[Prompt]) -> Sequence[Prompt]:
    return read_prompts(source) if isinstance(source, (str, Path)) else source


def training_texts(source: str | Path | Sequence[Prompt]) -> list[tuple[str, float]]:
    """(text, weight) pairs for training, in file order; entries with weight 0 are left out."""
    return [(p.text, p.weight) for p in _as_prompts(source) if p.weight > 0]


def sample_texts(source: str | Path | Sequence[Prompt], k: int, seed: int | random.Random | None = None) -> list[str]:
    """Draw `k` training texts with replacement, each with probability proportional to its weight."""
    pairs = training_texts(source)
    if not pairs:
        raise ValueError("no prompt has a positive weight")
    rng = seed if isinstance(seed, random.Random) else random.Random(seed)
    texts, weights = zip(*pairs)
    return rng.choices(texts, weights=weights, k=k)
