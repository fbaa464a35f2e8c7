"""Image encoding speed: humanoid-clip against OpenCLIP ViT-B-32 with random weights, in one run.

Both encode the same random uint8 frames, each at its own input size (humanoid-clip 112 px,
ViT-B-32 224 px, CLIP-preprocessed), timed on alternating rounds so load from other processes
hits both alike; the ratio is the number to read.
"""

from __future__ import annotations

import time

import numpy as np


def _rate(fn, images: np.ndarray, seconds: float) -> float:
    fn(images[:4])  # warm-up (allocations, lazy init)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        fn(images)
        n += len(images)
    return n / (time.perf_counter() - t0)


def run_bench(model: str = "default", batch: int = 64, seconds: float = 10.0, threads: int = 1) -> str:
    import torch

    from anyskill_cli.reward.humanoid_clip import load
    from anyskill_cli.reward.openclip import preprocess as clip_preprocess

    torch.set_num_threads(threads)
    import open_clip

    ours = load(model)
    vit = open_clip.create_model("ViT-B-32", pretrained=None).eval()
    rng = np.random.default_rng(0)
    small = rng.integers(0, 256, (batch, ours.image_size, ours.image_size, 3), dtype=np.uint8)
    big = rng.integers(0, 256, (batch, 224, 224, 3), dtype=np.uint8)

    def vit_fn(x):
        with torch.no_grad():
            return vit.encode_image(clip_preprocess(x, 224))

    rates: dict[str, list[float]] = {"ours": [], "vit": []}
    for _ in range(2):  # alternate so a burst of outside load does not favour one side
        rates["ours"].append(_rate(ours.encode_images, small, seconds / 2))
        rates["vit"].append(_rate(vit_fn, big, seconds / 2))
    a, b = float(np.mean(rates["ours"])), float(np.mean(rates["vit"]))
    return (f"image encoding, batch {batch}, {threads} thread(s), fp32:\n"
            f"  {ours.name} ({ours.image_size} px)   {a:8.1f} images/s\n"
            f"  OpenCLIP ViT-B-32 random weights (224 px)   {b:8.1f} images/s\n"
            f"  ratio {a / b:.1f}x")
