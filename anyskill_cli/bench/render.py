"""Batched offscreen rendering: frames per second at a given size (default 224 x 224, the CLIP input).

Renders N standing poses with random hinge angles (within +-0.3 rad) per call with the HLC camera,
plainly (the default) and with shadows, reflections and multisampling on, and prints frames/s for
each, side by side in one run. Rendering cost hardly depends on N: it is per frame.
"""

from __future__ import annotations

import argparse
import time


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", type=int, default=224, help="square image side in pixels")
    p.add_argument("--batch", type=int, default=32, help="poses per render call")
    p.add_argument("--calls", type=int, default=8, help="render calls per setting")


def poses(n: int, seed: int = 0):
    """(n, 35) standing characters with random hinge angles within +-0.3 rad."""
    import numpy as np

    q = np.zeros((n, 35))
    q[:, 2], q[:, 3] = 0.89, 1.0
    q[:, 7:] = np.random.default_rng(seed).uniform(-0.3, 0.3, (n, 28))
    return q


def measure(size: int, batch: int, calls: int, shadows: bool) -> float:
    """Frames per second of `calls` batched render calls of `batch` poses at size x size."""
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera

    q = poses(batch)
    with BatchRenderer(size, size, shadows=shadows, reflections=shadows, antialias=shadows) as r:
        r.render(q[:2], Camera.hlc())  # warm-up: context and textures
        t0 = time.perf_counter()
        for _ in range(calls):
            r.render(q, Camera.hlc())
        return batch * calls / (time.perf_counter() - t0)


def run(args: argparse.Namespace) -> dict:
    import os

    from anyskill_cli.render.gl import ensure_backend

    backend = ensure_backend()
    plain = measure(args.size, args.batch, args.calls, False)
    shaded = measure(args.size, args.batch, args.calls, True)
    print(f"offscreen rendering ({backend}, {os.cpu_count()} cpus), {args.size} x {args.size}, batch {args.batch}")
    print(f"  plain (default):                          {plain:7.1f} frames/s")
    print(f"  shadows, reflections and multisampling on: {shaded:7.1f} frames/s  (plain is {plain / shaded:.2f}x)")
    return {"render": {"size": args.size, "backend": backend, "fps": round(plain, 1), "fps_shadows": round(shaded, 1)}}
