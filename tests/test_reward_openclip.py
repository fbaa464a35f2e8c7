"""OpenCLIP as a scorer: CLIP preprocessing against OpenCLIP's own transform on real rendered frames,
loading a weights file through the real code path (a small random model saved to disk), and the
missing-weights message (fast, offline, one line, nothing written)."""

from __future__ import annotations

import time

import numpy as np
import pytest
import torch

from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward import openclip as oc
from anyskill_cli.reward.base import load_scorer


def _frames(size: int, n: int = 3) -> np.ndarray:
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera

    q = np.zeros((n, 35))
    q[:, 2], q[:, 3] = 0.89, 1.0
    q[:, 7:] = np.random.default_rng(0).uniform(-0.5, 0.5, (n, 28))
    with BatchRenderer(size, size) as r:
        return r.render(q, Camera.hlc())


@pytest.mark.parametrize("size, tol", [(64, 1e-5), (96, 0.03)])
def test_preprocessing_matches_openclips_transform_on_rendered_frames(size, tol):
    import open_clip
    from PIL import Image

    oc.register_tiny()
    _, _, transform = open_clip.create_model_and_transforms("anyskill-tiny", pretrained=None)
    frames = _frames(size)
    ours = oc.preprocess(frames, 64)
    theirs = torch.stack([transform(Image.fromarray(f)) for f in frames])
    assert ours.shape == theirs.shape == (3, 3, 64, 64)
    # Same size: identical up to float rounding; resized: PIL's and torch's bicubic kernels differ slightly.
    assert (ours - theirs).abs().mean().item() < tol


def test_weights_file_loads_through_the_real_path(tmp_path, monkeypatch):
    rand = load_scorer("openclip-random:anyskill-tiny")
    path = tmp_path / "open_clip_pytorch_model.bin"
    torch.save(rand.model.state_dict(), path)
    monkeypatch.setenv("ANYSKILL_CLIP_WEIGHTS", str(path))
    real = load_scorer("openclip:anyskill-tiny/local")
    assert not real.is_random and real.name == "openclip:anyskill-tiny/local" and real.version != rand.version
    frames = _frames(64, 2)
    f_real, f_rand = real.encode_images(frames), rand.encode_images(frames)
    torch.testing.assert_close(f_real, f_rand)  # the saved weights, not new random ones
    assert torch.allclose(f_real.norm(dim=-1), torch.ones(2), atol=1e-4)
    t = real.encode_texts(["raise both arms", "squat"])
    assert t.shape == (2, real.feature_dim) and real.count_tokens("raise both arms") == 5
    path.write_bytes(b"not a checkpoint")
    with pytest.raises(AnyskillError, match="cannot load as OpenCLIP"):
        load_scorer("openclip:anyskill-tiny/local")


def test_missing_weights_say_what_where_and_how_fast(tmp_path, monkeypatch):
    for var in ("ANYSKILL_CLIP_WEIGHTS", "HF_HUB_CACHE"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv("HF_HOME", str(tmp_path / "hf"))
    t0 = time.perf_counter()
    with pytest.raises(AnyskillError) as exc:
        load_scorer("openclip:ViT-B-32/laion2b_s34b_b79k")
    assert time.perf_counter() - t0 < 5.0
    msg = str(exc.value)
    assert "\n" not in msg and "not on this machine" in msg and "--clip-weights" in msg
    assert "humanoid-clip:default" in msg and str(tmp_path) in msg  # where it looked, and the offline option
    assert list(tmp_path.iterdir()) == []  # nothing written, nothing downloaded


def test_unknown_kinds_and_names_are_one_line():
    with pytest.raises(AnyskillError, match="unknown reward model kind 'clap'"):
        load_scorer("clap:x")
    with pytest.raises(AnyskillError, match="MODEL/PRETRAINED"):
        load_scorer("openclip:ViT-B-32")
