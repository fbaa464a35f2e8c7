"""`anyskill prompts enhance|list|show|validate`: instruction files and their enhancement.

A thin layer: it parses arguments and calls `anyskill_cli.prompts`. Nothing heavy is imported here;
the CLIP tokenizer (and torch with it) loads only in the actions that count tokens.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from anyskill_cli.config import add_dataclass_flags, flags_to_overrides, load_config, parse_set
from anyskill_cli.errors import AnyskillError
from anyskill_cli.prompts.enhance import EnhanceConfig

# Stage configs per action, whose every field the action's flags reach (tests/test_cli_config_flags.py).
CONFIG = {"enhance": EnhanceConfig}


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register `prompts` and its actions."""
    parser = subparsers.add_parser(
        "prompts", help="instruction files: enhance, list, show, validate",
        description="Instruction files (YAML lists of {weight, text}, see prompts/README.md) and their "
                    "enhancement into specific, body-part-explicit sentences (paper sec. 4.3).")
    parser.set_defaults(func=lambda args: _help(parser))
    sub = parser.add_subparsers(dest="prompts_command", metavar="ACTION")

    enhance = sub.add_parser(
        "enhance", help="rewrite instructions with the rules (offline) or an LLM backend",
        description="Rewrite every instruction of IN into a specific, visual sentence that fits CLIP's 77 tokens. "
                    "Exit code 1 when some prompts failed (they keep their original text and are listed).")
    enhance.add_argument("input", metavar="IN", help="prompt file: YAML, or .txt with one instruction per line")
    enhance.add_argument("--out", required=True, metavar="OUT", help="enhanced prompt file to write (YAML)")
    enhance.add_argument("--config", metavar="TOML", help="TOML file with enhance settings")
    enhance.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting")
    add_dataclass_flags(enhance, EnhanceConfig, skip=("input", "out"))
    enhance.set_defaults(func=cmd_enhance)

    listing = sub.add_parser("list", help="table of the prompts in a file")
    listing.add_argument("file", metavar="FILE")
    listing.add_argument("--tokens", action="store_true", help="add a column with CLIP token counts")
    listing.set_defaults(func=cmd_list)

    show = sub.add_parser("show", help="one prompt with its original and enhanced forms")
    show.add_argument("file", metavar="FILE")
    show.add_argument("which", metavar="ID_OR_INDEX", help="an entry id, or its 0-based index as in `list`")
    show.set_defaults(func=cmd_show)

    validate = sub.add_parser(
        "validate", help="check prompt files; one line per problem, non-zero exit if any",
        description="Check YAML syntax, required fields, weights, duplicates and CLIP token lengths. "
                    "Without FILE, checks every file shipped in prompts/.")
    validate.add_argument("files", metavar="FILE", nargs="*")
    validate.add_argument("--no-tokens", action="store_true", help="skip the CLIP token-length check")
    validate.set_defaults(func=cmd_validate)
    return parser


def _help(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 0


def cmd_enhance(args: argparse.Namespace) -> int:
    from anyskill_cli.prompts.enhance import run

    overrides = {**parse_set(args.set), **flags_to_overrides(args, EnhanceConfig), "input": args.input,
                 "out": args.out}
    cfg = load_config(EnhanceConfig, args.config, overrides)
    result = run(cfg)
    print(result.summary())
    return 1 if result.failed else 0


def _clip(text: str, width: int) -> str:
    return text if len(text) <= width else text[: max(width - 3, 1)] + "..."


def cmd_list(args: argparse.Namespace) -> int:
    from anyskill_cli.prompts.format import load_prompt_file

    parsed = load_prompt_file(args.file)
    count = None
    if args.tokens:
        from anyskill_cli.prompts.tokens import count_tokens as count
    rows = [(str(i), p.id or "-", f"{p.weight:g}", p.method or "-", str(count(p.text)) if count else "", p.text)
            for i, p in enumerate(parsed.prompts)]
    header = ("#", "id", "weight", "method", "tokens" if count else "", "text")
    widths = [max(len(r[c]) for r in [header, *rows]) for c in range(5)]
    text_width = max(shutil.get_terminal_size((120, 24)).columns - sum(widths) - 2 * 5, 30)

    def line(row: tuple[str, ...]) -> str:
        cells = [row[c].rjust(widths[c]) if c in (0, 2, 4) else row[c].ljust(widths[c]) for c in range(5) if widths[c]]
        return "  ".join(cells + [_clip(row[5], text_width)])

    title = parsed.name or args.file
    print(f"{title}: {len(rows)} prompts" + (f" - {parsed.description}" if parsed.description else ""))
    print(line(header))
    for row in rows:
        print(line(row))
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    from anyskill_cli.prompts.format import FIELDS, load_prompt_file
    from anyskill_cli.prompts.tokens import count_tokens

    prompts = load_prompt_file(args.file).prompts
    index = next((i for i, p in enumerate(prompts) if p.id == args.which), None)
    if index is None and args.which.lstrip("-").isdigit():
        index = int(args.which)
        if not -len(prompts) <= index < len(prompts):
            raise AnyskillError(f"{args.file}: no entry {index}; the file has entries 0 to {len(prompts) - 1}")
        index %= len(prompts)
    if index is None:
        raise AnyskillError(f"{args.file}: no entry with id {args.which!r}; see `anyskill prompts list {args.file}`")
    p = prompts[index]
    data = p.to_dict()
    print(f"entry {index} of {args.file}")
    for key in FIELDS:
        if key in data:
            value = data[key]
            note = f"   ({count_tokens(value)} tokens)" if key in ("text", "original", "enhanced") else ""
            print(f"  {key + ':':10s}{value if key != 'weight' else f'{value:g}'}{note}")
    if p.original and p.enhanced and p.original != p.enhanced:
        print(f"  {'change:':10s}{p.original!r} -> {p.enhanced!r}")
    return 0


def _relative(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def cmd_validate(args: argparse.Namespace) -> int:
    from anyskill_cli.prompts.format import check_file, shipped_files

    files = args.files or [_relative(p) for p in shipped_files()]
    if not files:
        raise AnyskillError("no prompt files given and none shipped in prompts/")
    bad = 0
    for path in files:
        parsed, problems = check_file(path, check_tokens=not args.no_tokens)
        for problem in problems:
            print(problem, file=sys.stderr)
        if problems:
            bad += 1
        elif parsed is not None:
            enhanced = sum(1 for p in parsed.prompts if p.enhanced)
            print(f"{path}: ok, {len(parsed.prompts)} prompts ({enhanced} with an enhanced form)")
    if bad:
        print(f"{bad} of {len(files)} files have problems", file=sys.stderr)
    return 1 if bad else 0
