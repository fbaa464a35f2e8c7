"""`anyskill eval ...`: evaluation, and the human rating study (`anyskill eval study make|aggregate`).

The main mode `anyskill eval INPUT... --out DIR` takes free positional inputs, which argparse cannot
mix with sub-actions, so the `eval` parser passes its arguments through untouched and `main`
dispatches: `study ...` goes to the study parser, anything else to the rollout evaluation.
Nothing heavy is imported here; the cores load in the actions.
"""

from __future__ import annotations

import argparse

from anyskill_cli.config import add_dataclass_flags, flags_to_overrides, load_config, parse_set
from anyskill_cli.errors import AnyskillError
from anyskill_cli.eval.aggregate import AggregateConfig
from anyskill_cli.eval.study import StudyConfig

DESCRIPTION = ("Evaluate policies and motion files, and run blinded human rating studies (paper sec. 4.2).\n\n"
               "  anyskill eval study make VIDEOS_OR_EVAL_DIRS... --out STUDY\n"
               "  anyskill eval study aggregate RATINGS.csv... --key STUDY/key.json [--out DIR]\n"
               "  anyskill eval suite SUITE.toml [--check-inputs]   (show what a suite file evaluates)\n\n"
               "An INPUT literally named study or suite is written ./study or ./suite.\n"
               "See eval/README.md for the study folder, the eval_info.json layout and suite files.")


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register `eval`; its arguments are parsed by `main` (prefix '+' so no '-' flag is taken here)."""
    parser = subparsers.add_parser("eval", help="evaluation and the human rating study (eval study make|aggregate)",
                                   add_help=False, prefix_chars="+")
    parser.add_argument("argv", nargs=argparse.REMAINDER)
    parser.set_defaults(func=main)
    return parser


def build_study_parser() -> argparse.ArgumentParser:
    """`anyskill eval study make|aggregate` and their flags (generated from the configs)."""
    parser = argparse.ArgumentParser(prog="anyskill eval study", description="Blinded human rating study: "
                                     "make the offline rating page, then aggregate the raters' CSVs.")
    sub = parser.add_subparsers(dest="study_command", metavar="ACTION")
    make = sub.add_parser(
        "make", help="blinded videos, rater orders, attention checks, the offline rating page and a key file",
        description="Build a study folder: share/ (the rating page and blinded videos, for raters) and key.json "
                    "(ids -> methods, kept apart). Inputs: evaluation folders with an eval_info.json, eval_info.json "
                    "files, or .mp4/.webm videos with --text (and --method).")
    make.add_argument("inputs", metavar="VIDEOS_OR_EVAL_DIRS", nargs="+")
    make.add_argument("--out", required=True, metavar="STUDY", help="study folder to create")
    make.add_argument("--config", metavar="TOML", help="TOML file with study settings")
    make.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting")
    add_dataclass_flags(make, StudyConfig, skip=("inputs", "out"))
    make.set_defaults(func=cmd_make)

    agg = sub.add_parser(
        "aggregate", help="per method and criterion mean, bootstrap interval, agreement, flagged raters",
        description="Aggregate the CSVs downloaded from the rating page into the paper's Table 1 layout "
                    "(Markdown, CSV and JSON with --out).")
    agg.add_argument("ratings", metavar="RATINGS.csv", nargs="+")
    agg.add_argument("--key", required=True, metavar="KEY", help="the study's key.json (or its study folder)")
    agg.add_argument("--config", metavar="TOML", help="TOML file with aggregate settings")
    agg.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting")
    add_dataclass_flags(agg, AggregateConfig, skip=("ratings", "key"))
    agg.set_defaults(func=cmd_aggregate)
    return parser


def build_suite_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="anyskill eval suite", description="Parse and validate a suite file "
                                     "(eval/README.md) and list its methods, texts and inputs.")
    parser.add_argument("file", metavar="SUITE.toml")
    parser.add_argument("--check-inputs", action="store_true", help="also require every input to exist")
    parser.set_defaults(func=cmd_suite)
    return parser


def cmd_suite(args: argparse.Namespace) -> int:
    from anyskill_cli.eval.suite import check_inputs, load_suite

    suite = load_suite(args.file)
    if args.check_inputs:
        check_inputs(suite)
    print(f"{suite.name}: {len(suite.methods)} methods x {len(suite.texts)} texts"
          + (f" - {suite.description}" if suite.description else ""))
    if suite.settings:
        print("settings: " + ", ".join(f"{k} = {v!r}" for k, v in suite.settings.items()))
    for m in suite.methods:
        kind = m.kind or "inferred"
        print(f"  {m.name} ({kind}, {len(m.entries)} inputs)")
        for e in m.entries[:3]:
            print(f"    {e.text.id}: {e.input}")
        if len(m.entries) > 3:
            print(f"    ... and {len(m.entries) - 3} more")
    return 0


def cmd_make(args: argparse.Namespace) -> int:
    from anyskill_cli.eval.study import run

    overrides = {**parse_set(args.set), **flags_to_overrides(args, StudyConfig), "inputs": args.inputs, "out": args.out}
    result = run(load_config(StudyConfig, args.config, overrides))
    print(result.summary())
    return 0


def cmd_aggregate(args: argparse.Namespace) -> int:
    from anyskill_cli.eval.aggregate import run

    overrides = {**parse_set(args.set), **flags_to_overrides(args, AggregateConfig), "ratings": args.ratings,
                 "key": args.key}
    result, table = run(load_config(AggregateConfig, args.config, overrides))
    print(table, end="")
    if result["raters"] and all(r["flagged"] for r in result["raters"].values()) and not result["keep_flagged"]:
        print("every rater is flagged, so the table is empty; see the reasons above or pass --keep-flagged")
    if args.out:
        print(f"wrote {args.out}/table.md, table.csv, aggregate.json")
    return 0


def run_rollout_eval(argv: list[str]) -> int:
    """`anyskill eval INPUT... --out DIR` (rollouts, CLIP_S, physics metrics, videos)."""
    raise AnyskillError("eval INPUT...: the rollout evaluation is not available yet; "
                        "`anyskill eval study make|aggregate` is (see `anyskill eval --help`)")


def main(args: argparse.Namespace) -> int:
    """Dispatch `anyskill eval ARGS...`: help, the study actions, or the rollout evaluation."""
    argv = list(args.argv)
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: anyskill eval INPUT... --out DIR | anyskill eval study {make,aggregate} ... | anyskill eval suite FILE\n")
        print(DESCRIPTION)
        return 0
    if argv[0] in ("study", "suite"):
        parser = build_study_parser() if argv[0] == "study" else build_suite_parser()
        sub_args = parser.parse_args(argv[1:])
        if not getattr(sub_args, "func", None):
            parser.print_help()
            return 0
        return int(sub_args.func(sub_args) or 0)
    return run_rollout_eval(argv)
