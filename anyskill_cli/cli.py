"""Entry point of the `anyskill` command.

Each subcommand lives in `anyskill_cli/commands/<name>.py` and exposes
`add_parser(subparsers) -> argparse.ArgumentParser` (which sets `func` via `set_defaults`).
Command modules import nothing heavy at module level, so `anyskill --help` stays instant.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading

from anyskill_cli import __version__
from anyskill_cli.errors import AnyskillError
from anyskill_cli.memory import keep_freed_memory

# (module under anyskill_cli.commands) in the order shown by --help.
COMMANDS = [
    "info",
    "retarget",
    "motions",
    "crosscheck",
    "train_llc",
    "play_llc",
    "train_hlc",
    "play_hlc",
    "collect_states",
    "finetune_projection",
    "prompts",
    "eval",
    "bench",
    "reward_model",
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="anyskill",
        description="Teach a simulated humanoid physical skills from motion capture and text.",
    )
    parser.add_argument("--version", action="version", version=f"anyskill {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"anyskill_cli.commands.{name}")
        except ModuleNotFoundError as exc:  # a command still being built is simply not offered
            if exc.name == f"anyskill_cli.commands.{name}":
                continue
            raise
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    previous = _stop_on_sigterm()
    keep_freed_memory()
    try:
        return int(args.func(args) or 0)
    except AnyskillError as exc:
        print(f"anyskill {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print(f"anyskill {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _stop_on_sigterm():
    """Make `kill` (SIGTERM) stop a command as Ctrl-C does, so that long jobs started in the
    background (where the shell has SIGINT ignored) say what they saved and how to resume.
    Returns the handler it replaced (None off the main thread, where none can be set)."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def _interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, _interrupt)
    return signal.SIG_DFL if previous is None else previous
