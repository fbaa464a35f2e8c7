"""`anyskill eval ...`: evaluation, and the human rating study (`anyskill eval study make|aggregate`).

Actions: `study make|aggregate`, `suite FILE`, and `run INPUT...`, the rollout evaluation, which is
also the default: `anyskill eval INPUT... --out DIR` is `anyskill eval run INPUT... --out DIR`
(an INPUT literally named study, suite or run is written ./study). The default works through
`_DefaultAction`, so the whole command stays one argparse tree whose flags the tests can walk.
Nothing heavy is imported here; the cores load in the actions.
"""

from __future__ import annotations

import argparse

from anyskill_cli.config import add_dataclass_flags, config_class, flags_to_overrides, load_config, parse_set

# Stage configs per action, whose every field the action's flags reach (tests/test_cli_config_flags.py).
CONFIG = {"run": "anyskill_cli.stages.evaluate:EvalConfig",
          "study": {"make": "anyskill_cli.eval.study:StudyConfig",
                    "aggregate": "anyskill_cli.eval.aggregate:AggregateConfig"}}
DEFAULT_ACTION = "run"

DESCRIPTION = ("Evaluate policies and motion files, and run blinded human rating studies (paper sec. 4.2).\n\n"
               "  anyskill eval INPUT... --out DIR              (the same as `anyskill eval run ...`)\n"
               "  anyskill eval study make VIDEOS_OR_EVAL_DIRS... --out STUDY\n"
               "  anyskill eval study aggregate RATINGS.csv... --key STUDY/key.json [--out DIR]\n"
               "  anyskill eval suite SUITE.toml [--check-inputs]   (show what a suite file evaluates)\n\n"
               "An INPUT named like an action (run, study, suite) is written ./study and so on.\n"
               "See eval/README.md for the study folder, the eval_info.json layout and suite files.")


class _AnyName(dict):
    """Sub-action table that accepts any first word, so argparse hands unknown ones to the action."""

    def __contains__(self, name: object) -> bool:
        return True


class _DefaultAction(argparse._SubParsersAction):
    """Sub-actions where a first word that names none of them starts the default action instead."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._name_parser_map = self.choices = _AnyName()

    def add_parser(self, name: str, **kwargs) -> argparse.ArgumentParser:
        # argparse refuses a name already "in" the table, which _AnyName claims of every name
        self._name_parser_map = self.choices = dict(self._name_parser_map)
        try:
            return super().add_parser(name, **kwargs)
        finally:
            self._name_parser_map = self.choices = _AnyName(self._name_parser_map)

    def __call__(self, parser, namespace, values, option_string=None):
        if values and not dict.__contains__(self._name_parser_map, values[0]):
            values = [DEFAULT_ACTION, *values]
        super().__call__(parser, namespace, values, option_string)


def _help(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register `eval` and its actions."""
    parser = subparsers.add_parser("eval", help="evaluation and the human rating study (eval study make|aggregate)",
                                   description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.set_defaults(func=lambda args: _help(parser))
    sub = parser.add_subparsers(dest="eval_command", metavar="ACTION", action=_DefaultAction)
    add_rollout_parser(sub)
    add_study_parser(sub)
    add_suite_parser(sub)
    return parser


def add_rollout_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """`anyskill eval [run] INPUT... --out DIR`: roll out and score policies and motion files."""
    run = sub.add_parser("run", help="(the default) roll out and score INPUT...: CLIP_S, retrieval, physics, videos",
                         description="Roll out train-hlc runs (their own text), train-llc runs or exported controllers "
                         "(one row per clip, under its latent, with the fidelity to the clip; --text) or replay motion "
                         "files (--text) with "
                         "the evaluation camera; CLIP_S per scorer with 95%% bootstrap intervals, text retrieval "
                         "against the evaluation set, physics and motion metrics, state checks. Writes "
                         "OUT/eval_info.json, OUT/summary.md and OUT/summary.csv (one row per method); "
                         "--export-videos DIR writes captioned H.264 videos for `eval study make`.")
    run.add_argument("inputs", metavar="INPUT", nargs="+",
                     help="train-hlc or train-llc run folders, exported controllers, or motion files (.npz)")
    run.add_argument("--text", dest="texts", action="append", metavar="TEXT",
                     help="instruction of the motion-file and controller inputs (one for all, or repeat once per input)")
    run.add_argument("--reward-model", dest="reward_models", action="append", metavar="NAME",
                     help="scorer for CLIP_S (repeatable; without it: the offline humanoid-clip model and OpenCLIP ViT-B-32 when "
                          "its weights are here)")
    add_dataclass_flags(run, config_class(CONFIG["run"]), skip=("inputs", "texts", "reward_models"))
    run.set_defaults(func=cmd_run)
    return run


def cmd_run(args: argparse.Namespace) -> int:
    from anyskill_cli.stages.evaluate import EvalConfig, run

    overrides = flags_to_overrides(args, EvalConfig)
    res = run(load_config(EvalConfig, None, overrides))
    print(res.summary())
    return 0


def add_study_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """`anyskill eval study make|aggregate` and their flags (generated from the configs)."""
    study_cfg = config_class(CONFIG["study"]["make"])
    agg_cfg = config_class(CONFIG["study"]["aggregate"])
    parser = sub.add_parser("study", help="blinded human rating study: make the offline page, aggregate the CSVs",
                            description="Blinded human rating study: make the offline rating page, then aggregate "
                                        "the raters' CSVs (eval/README.md).")
    parser.set_defaults(func=lambda args: _help(parser))
    actions = parser.add_subparsers(dest="study_command", metavar="ACTION")
    make = actions.add_parser(
        "make", help="blinded videos, rater orders, attention checks, the offline rating page and a key file",
        description="Build a study folder: share/ (the rating page and blinded videos, for raters) and key.json "
                    "(ids -> methods, kept apart). Inputs: evaluation folders with an eval_info.json, eval_info.json "
                    "files, or .mp4/.webm videos with --text (and --method).")
    make.add_argument("inputs", metavar="VIDEOS_OR_EVAL_DIRS", nargs="+")
    make.add_argument("--out", required=True, metavar="STUDY", help="study folder to create")
    make.add_argument("--config", metavar="TOML", help="TOML file with study settings")
    make.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting")
    add_dataclass_flags(make, study_cfg, skip=("inputs", "out"))
    make.set_defaults(func=cmd_make)

    agg = actions.add_parser(
        "aggregate", help="per method and criterion mean, bootstrap interval, agreement, flagged raters",
        description="Aggregate the CSVs downloaded from the rating page into the paper's Table 1 layout "
                    "(Markdown, CSV and JSON with --out).")
    agg.add_argument("ratings", metavar="RATINGS.csv", nargs="+")
    agg.add_argument("--key", required=True, metavar="KEY", help="the study's key.json (or its study folder)")
    agg.add_argument("--config", metavar="TOML", help="TOML file with aggregate settings")
    agg.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting")
    add_dataclass_flags(agg, agg_cfg, skip=("ratings", "key"))
    agg.set_defaults(func=cmd_aggregate)
    return parser


def add_suite_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser("suite", help="evaluate a whole table from a suite file (with --out), or list it",
                            description="Parse and validate a suite file (eval/README.md) and list its methods, "
                                        "texts and inputs; with --out, evaluate every method on its texts as "
                                        "`anyskill eval` does (the suite's [settings], then --set) and write one "
                                        "table: a row per method and text, and a mean row per method.")
    parser.add_argument("file", metavar="SUITE.toml")
    parser.add_argument("--check-inputs", action="store_true", help="also require every input to exist")
    parser.add_argument("--out", metavar="DIR", help="evaluate the suite into DIR (eval_info.json, summary.md/csv)")
    parser.add_argument("--export-videos", metavar="DIR", help="with --out: captioned videos for `eval study make`")
    parser.add_argument("--plot", action="store_true", help="with --out: also draw DIR/summary.png")
    parser.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one `anyskill eval` setting")
    parser.set_defaults(func=cmd_suite)
    return parser


def cmd_suite(args: argparse.Namespace) -> int:
    from anyskill_cli.eval.suite import check_inputs, load_suite

    suite = load_suite(args.file)
    if args.check_inputs or args.out:
        check_inputs(suite)
    if args.out:
        from anyskill_cli.stages.evaluate import EvalConfig, run, suite_methods

        overrides = {**suite.settings, **parse_set(args.set), "out": args.out, "inputs": [],
                     "export_videos": args.export_videos or suite.settings.get("export_videos", ""),
                     "plot": bool(args.plot or suite.settings.get("plot", False))}
        res = run(load_config(EvalConfig, None, overrides), suite_methods(suite))
        print(res.summary())
        return 0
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
    from anyskill_cli.eval.study import StudyConfig, run

    overrides = {**parse_set(args.set), **flags_to_overrides(args, StudyConfig), "inputs": args.inputs, "out": args.out}
    result = run(load_config(StudyConfig, args.config, overrides))
    print(result.summary())
    return 0


def cmd_aggregate(args: argparse.Namespace) -> int:
    from anyskill_cli.eval.aggregate import AggregateConfig, run

    overrides = {**parse_set(args.set), **flags_to_overrides(args, AggregateConfig), "ratings": args.ratings,
                 "key": args.key}
    result, table = run(load_config(AggregateConfig, args.config, overrides))
    print(table, end="")
    if result["raters"] and all(r["flagged"] for r in result["raters"].values()) and not result["keep_flagged"]:
        print("every rater is flagged, so the table is empty; see the reasons above or pass --keep-flagged")
    if args.out:
        print(f"wrote {args.out}/table.md, table.csv, aggregate.json")
    return 0
