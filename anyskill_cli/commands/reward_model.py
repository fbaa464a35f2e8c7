"""`anyskill reward-model make-data|train|eval|score|export|bench`: the offline humanoid-clip reward model."""

from __future__ import annotations

import argparse
import sys

from anyskill_cli.config import add_dataclass_flags, flags_to_overrides, load_config, parse_set

# Stage configs per action, whose every field the flags reach (tests/test_cli_config_flags.py).
CONFIG = {"make-data": "anyskill_cli.reward.humanoid_clip.make_data:MakeDataConfig",
          "train": "anyskill_cli.reward.humanoid_clip.train:TrainConfig"}


def add_parser(sub) -> argparse.ArgumentParser:
    from anyskill_cli.reward.humanoid_clip.make_data import MakeDataConfig
    from anyskill_cli.reward.humanoid_clip.train import TrainConfig

    p = sub.add_parser(
        "reward-model",
        help="humanoid-clip, an offline image-text reward model: make captioned renders, train, evaluate, score clips",
        description="Train and use humanoid-clip, a small image-text model for the humanoid (frozen MiniLM text tower, "
        "small CNN image tower), usable as --reward-model humanoid-clip:default or humanoid-clip:RUN_DIR.",
    )
    rs = p.add_subparsers(dest="reward_command", metavar="SUBCOMMAND")

    md = rs.add_parser("make-data", help="render captioned frames (procedural poses + motion clips) into MCAP shards",
                       description="Render frames with random cameras, lights and floors, caption them from their geometry, "
                       "and write DATA/dataset.json + DATA/shards/*.mcap. Rerun with the same flags to continue.")
    add_dataclass_flags(md, MakeDataConfig, skip=("progress", "motions"))
    md.add_argument("--motions", action="append", default=None, metavar="LIB",
                    help="motion library (from `anyskill retarget`) to take frames from; repeatable")
    md.add_argument("--quiet", action="store_true", help="no progress bar")
    md.set_defaults(func=make_data)

    tr = rs.add_parser("train", help="train humanoid-clip on a dataset (symmetric InfoNCE, learned temperature)",
                       description="Writes RUN/config.json, metrics.jsonl, text_cache.*, checkpoints/latest.pt|json. "
                       "Ctrl-C saves a checkpoint; --resume continues it.")
    tr.add_argument("data", metavar="DATA", help="dataset folder from `anyskill reward-model make-data`")
    add_dataclass_flags(tr, TrainConfig, skip=("data", "progress"))
    tr.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override any config key")
    tr.add_argument("--quiet", action="store_true", help="no progress bar")
    tr.set_defaults(func=train)

    ev = rs.add_parser("eval", help="recall@1/@5 against chance, per caption family, on a motion library or a dataset's held-out frames")
    ev.add_argument("model", metavar="MODEL", help="default, a train run directory, or a checkpoint")
    src = ev.add_mutually_exclusive_group(required=True)
    src.add_argument("--motions", metavar="LIB", help="motion library to render and caption")
    src.add_argument("--data", metavar="DATA", help="dataset folder: evaluate on its held-out frames")
    src.add_argument("--zero-shot", action="store_true",
                     help="instructions in wording the captioner never uses, against rendered canonical poses")
    ev.add_argument("--frames", type=int, default=600, help="frames rendered from --motions (default 600)")
    ev.add_argument("--procedural-only", action="store_true",
                    help="with --data: only the held-out procedural poses (not frames of clips whose neighbours trained)")
    ev.add_argument("--seed", type=int, default=0, help="seed of the frame choice and the random cameras")
    ev.add_argument("--style", choices=("describe", "command"), default="describe",
                    help="query wording: 'a person with ...' or an instruction (default describe)")
    ev.add_argument("--out", metavar="DIR", help="write DIR/eval.json")
    ev.add_argument("--quiet", action="store_true", help="no progress bar")
    ev.set_defaults(func=evaluate)

    sc = rs.add_parser("score", help="mean similarity of each clip's rendered frames to each text (which text fits best)")
    sc.add_argument("model", metavar="MODEL", help="default, a train run directory, or a checkpoint")
    sc.add_argument("clips", nargs="+", metavar="CLIP", help="motion clips (.npz) or library folders")
    sc.add_argument("--text", action="append", required=True, metavar="T", help="a description; repeatable")
    sc.add_argument("--stride", type=int, default=3, help="score every STRIDE-th frame (default 3: 10 per second)")
    sc.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    sc.set_defaults(func=score)

    ex = rs.add_parser("export", help="write a run's weights as an inference-only model folder (fp16 model.pt + model.json)")
    ex.add_argument("run", metavar="RUN", help="train run directory")
    ex.add_argument("--out", required=True, metavar="DIR", help="model folder to write")
    ex.set_defaults(func=export)

    be = rs.add_parser("bench", help="image encoding speed of a humanoid-clip model against OpenCLIP ViT-B-32 (random weights)")
    be.add_argument("model", metavar="MODEL", nargs="?", default="default")
    be.add_argument("--batch", type=int, default=64, help="images per call (default 64)")
    be.add_argument("--seconds", type=float, default=10.0, help="time spent on each model (default 10)")
    be.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    be.set_defaults(func=bench)
    p.set_defaults(func=lambda args: (p.print_help(), 0)[1])
    return p


def _scorer(model: str):
    from anyskill_cli.reward.humanoid_clip import load

    return load(model)


def make_data(args: argparse.Namespace) -> int:
    from anyskill_cli.reward.humanoid_clip.make_data import MakeDataConfig, run

    overrides = flags_to_overrides(args, MakeDataConfig)
    if args.motions:
        overrides["motions"] = args.motions
    overrides["progress"] = not args.quiet
    res = run(load_config(MakeDataConfig, None, overrides))
    print(res.summary())
    return 0


def train(args: argparse.Namespace) -> int:
    from anyskill_cli.reward.humanoid_clip.train import TrainConfig, run

    overrides = {**flags_to_overrides(args, TrainConfig), **parse_set(args.set), "data": args.data}
    overrides["progress"] = not args.quiet
    res = run(load_config(TrainConfig, None, overrides), argv=["anyskill"] + sys.argv[1:])
    print(res.summary())
    return 130 if res.interrupted else 0


def evaluate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from anyskill_cli.reward.humanoid_clip import dataset
    from anyskill_cli.reward.humanoid_clip.captioner import CAPTIONER_VERSION
    from anyskill_cli.reward.humanoid_clip.evaluate import family_recall, format_recall, render_library, write_json

    scorer = _scorer(args.model)
    if args.zero_shot:
        from anyskill_cli.reward.humanoid_clip.evaluate import format_path_profile, format_zero_shot, path_profile, zero_shot

        res = zero_shot(scorer)
        res.update(model=scorer.name, version=scorer.version, path=path_profile(scorer))
        print(f"{scorer.name} ({scorer.version}): zero-shot instructions against {len(res['poses'])} canonical poses")
        print(format_zero_shot(res))
        print(format_path_profile(res["path"]))
        if args.out:
            write_json(Path(args.out) / "zero_shot.json", res)
            print(f"  {Path(args.out) / 'zero_shot.json'}")
        return 0
    if args.motions:
        frames = render_library(args.motions, args.frames, scorer.image_size, args.seed, progress=not args.quiet)
        where = f"{len(frames)} frames rendered from {args.motions}"
    else:
        frames = list(dataset.iter_frames(args.data, split="heldout", captioner_version=CAPTIONER_VERSION, labels_only=True))
        if args.procedural_only:
            frames = [f for f in frames if f.source == "procedural"]
        where = f"{len(frames)} held-out {'procedural ' if args.procedural_only else ''}frames of {args.data}"
    res = family_recall(scorer, frames, style=args.style)
    res.update(model=scorer.name, version=scorer.version, source=args.motions or args.data, captioner=CAPTIONER_VERSION)
    print(f"{scorer.name} ({scorer.version}) on {where}; queries: held-out wordings, style {args.style}")
    print(format_recall(res))
    if args.out:
        write_json(Path(args.out) / "eval.json", res)
        print(f"  {Path(args.out) / 'eval.json'}")
    return 0


def score(args: argparse.Namespace) -> int:
    from pathlib import Path

    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.reward.humanoid_clip.evaluate import clip_similarity, expand_clips, format_scores, write_json

    clips = expand_clips(args.clips)
    if any(not t.strip() for t in args.text):
        raise AnyskillError('--text: a description is empty; give one, e.g. --text "raise both arms above the head"')
    scorer = _scorer(args.model)
    for t in args.text:
        n = scorer.count_tokens(t)
        if n > scorer.max_tokens:  # scored anyway, on what the tokenizer keeps
            print(f"anyskill reward-model score: warning: --text {t[:30]!r}... has {n} tokens; {scorer.name} reads "
                  f"only the first {scorer.max_tokens}", file=sys.stderr)
    table = clip_similarity(scorer, clips, args.text, stride=max(1, args.stride))
    print(f"{scorer.name} ({scorer.version}): mean cosine similarity of rendered frames to each text")
    print(format_scores(table, args.text))
    if args.json:
        write_json(Path(args.json), {"model": scorer.name, "version": scorer.version, "texts": args.text, "scores": table})
        print(f"  {args.json}")
    return 0


def export(args: argparse.Namespace) -> int:
    from anyskill_cli.reward.humanoid_clip.scorer import export as do_export

    path = do_export(args.run, args.out)
    print(f"exported {args.run} to {path} ({path.stat().st_size / 1e6:.1f} MB) and {path.with_suffix('.json')}")
    return 0


def bench(args: argparse.Namespace) -> int:
    from anyskill_cli.reward.humanoid_clip.bench import run_bench

    print(run_bench(args.model, args.batch, args.seconds, args.threads))
    return 0
