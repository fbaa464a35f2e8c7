"""`anyskill info`: versions, the working GL backend, devices and CLIP weights. Never raises."""

from __future__ import annotations

import argparse
import importlib.metadata as md
import os
import platform
from pathlib import Path


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("info", help="print versions, the GL backend that works, devices and CLIP weight status")
    p.add_argument("--no-probe", action="store_true", help="skip the (subprocess) rendering probe")
    p.set_defaults(func=main)
    return p


def _version(dist: str) -> str:
    try:
        return md.version(dist)
    except md.PackageNotFoundError:
        return "not installed"
    except Exception as exc:  # noqa: BLE001 - info must never fail
        return f"unknown ({exc})"


def main(args: argparse.Namespace) -> int:
    from anyskill_cli import __version__

    print(f"anyskill        {__version__}")
    print(f"python          {platform.python_version()} ({platform.machine()}, {os.cpu_count()} cpus)")
    for dist in ("numpy", "mujoco", "torch", "pybullet", "opencv-python-headless", "open_clip_torch", "imageio-ffmpeg", "trimesh", "mcap", "PyYAML"):
        print(f"{dist:15s} {_version(dist)}")
    if not args.no_probe:
        try:
            from anyskill_cli.render.gl import BACKENDS, probe

            from concurrent.futures import ThreadPoolExecutor

            with ThreadPoolExecutor(len(BACKENDS)) as pool:  # probes run side by side
                results = list(pool.map(lambda b: probe(b, timeout=15.0)[0], BACKENDS))
            working = [b for b, ok in zip(BACKENDS, results) if ok]
            chosen = os.environ.get("MUJOCO_GL")
            print(f"gl backends     {', '.join(working) or 'none (install Mesa: libegl1 libgl1-mesa-dri libosmesa6)'}"
                  + (f" (MUJOCO_GL={chosen})" if chosen else ""))
        except Exception as exc:  # noqa: BLE001
            print(f"gl backends     probe failed: {exc}")
    # Importing torch takes seconds; the NVIDIA driver's proc entry tells whether a GPU is there.
    gpus = sorted(p.name for p in Path("/proc/driver/nvidia/gpus").glob("*")) if Path("/proc/driver/nvidia/gpus").is_dir() else []
    print(f"devices         cpu ({os.cpu_count()} cores)" + (f", {len(gpus)} NVIDIA GPU(s)" if gpus else ", no GPU"))
    print("clip weights    not used yet (train-hlc / eval are not implemented in this version)")
    return 0
