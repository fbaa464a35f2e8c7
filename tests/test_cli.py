"""The command line as a user meets it: start-up time, errors, resume, rendering."""

import json
import os
import subprocess
import sys
import time

import pytest

from conftest import BUNDLED, REPO


def anyskill(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "anyskill_cli", *args], capture_output=True, text=True, cwd=kw.pop("cwd", REPO), **kw)


def test_help_is_instant_and_imports_nothing_heavy():
    code = "import sys, anyskill_cli.cli as c; p = c.build_parser(); print(sorted(m for m in ('torch', 'mujoco', 'pybullet', 'cv2', 'open_clip') if m in sys.modules))"
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True).stdout
    assert out.strip() == "[]"
    assert time.perf_counter() - t < 5.0
    res = anyskill("--help")
    assert res.returncode == 0 and "retarget" in res.stdout


def test_info_never_fails():
    res = anyskill("info", "--no-probe")
    assert res.returncode == 0 and "mujoco" in res.stdout
    assert "--llc default: shipped (arms_sides, bow, hands_on_head, hands_on_hips, idle, raise_arms, reach_forward, right_arm_up," in res.stdout


def test_the_shipped_controller_loads_and_acts():
    import numpy as np
    import torch

    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.motion.library import MotionLibrary

    llc = FrozenLLC.load("default")
    assert llc.is_default and list(MotionLibrary.load(llc.motions).names) == [
        "idle", "raise_arms", "squat", "wave", "arms_sides", "reach_forward", "bow", "twist", "hands_on_hips",
        "hands_on_head", "right_arm_up"]
    obs = np.random.default_rng(0).normal(size=(2, 223)).astype(np.float32)
    z = torch.nn.functional.normalize(torch.randn(2, llc.latent_dim), dim=-1)
    a = llc.act(obs, z)
    assert a.shape == (2, 28) and np.isfinite(a).all()


def test_bad_inputs_get_one_line_errors(tmp_path):
    res = anyskill("retarget", str(tmp_path / "missing.bvh"), "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "no such file" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    txt = tmp_path / "notes.txt"
    txt.write_text("hello")
    res = anyskill("retarget", str(txt), "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "not a motion file" in res.stderr
    res = anyskill("retarget", str(BUNDLED / "walk.bvh"), "--out", str(tmp_path / "o"), "--fps", "-3")
    assert res.returncode == 2 and "--fps" in res.stderr
    res = anyskill("motions", "info", str(tmp_path))
    assert res.returncode == 2 and "anyskill retarget" in res.stderr


def test_directory_run_continues_past_a_bad_file_and_resumes(tmp_path):
    src = tmp_path / "clips"
    src.mkdir()
    for name in ("walk", "wave"):
        (src / f"{name}.bvh").write_text((BUNDLED / f"{name}.bvh").read_text())
    (src / "broken.bvh").write_text((BUNDLED / "idle.bvh").read_text()[:3000])
    out = tmp_path / "lib"
    res = anyskill("retarget", str(src), "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    assert "broken.bvh" in res.stdout and "retargeted 2 clips" in res.stdout
    report = json.loads((out / "report.json").read_text())
    assert len(report["failed"]) == 1 and "broken.bvh" in report["failed"][0]["source"]
    stamp = (out / "clips" / "walk.npz").stat().st_mtime_ns
    res = anyskill("retarget", str(src), "--out", str(out), "--quiet")
    assert (out / "clips" / "walk.npz").stat().st_mtime_ns == stamp  # unchanged clips are reused
    res = anyskill("motions", "validate", str(out))
    assert res.returncode == 0 and "2 clips valid" in res.stdout
    res = anyskill("motions", "info", str(out))
    assert res.returncode == 0 and "walk" in res.stdout


def test_render_writes_browser_playable_h264(tmp_path, bundled_library):
    out = tmp_path / "wave.mp4"
    res = anyskill("motions", "render", str(bundled_library / "clips" / "wave.npz"), "--out", str(out), "--width", "160", "--height", "120")
    if res.returncode != 0 and "OpenGL" in res.stderr:
        pytest.skip("no offscreen OpenGL on this machine")
    assert res.returncode == 0, res.stderr
    import imageio_ffmpeg

    probe = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-i", str(out)], capture_output=True, text=True)
    assert "h264" in probe.stderr and "yuv420p" in probe.stderr
    assert not list(tmp_path.glob("*.partial.mp4"))


def test_bundled_clips_are_reproducible(tmp_path):
    env = dict(os.environ)
    code = (
        "import importlib.util, pathlib, sys;"
        f"spec = importlib.util.spec_from_file_location('g', r'{REPO / 'motions' / 'generate_default.py'}');"
        "g = importlib.util.module_from_spec(spec); spec.loader.exec_module(g);"
        f"g.OUT = pathlib.Path(r'{tmp_path}'); g.main()"
    )
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, env=env)
    for f in BUNDLED.glob("*.bvh"):
        assert (tmp_path / f.name).read_text() == f.read_text(), f"{f.name} differs: run python motions/generate_default.py"


def test_render_sheet_shows_each_clip_as_a_row(tmp_path, bundled_library):
    """`motions render --sheet`: six frames in one row; the frames differ (the clip moves)."""
    import cv2

    out = tmp_path / "wave.png"
    res = anyskill("motions", "render", str(bundled_library / "clips" / "wave.npz"), "--out", str(tmp_path / "w.mp4"),
                   "--width", "160", "--height", "120", "--sheet", str(out))
    if res.returncode != 0 and "OpenGL" in res.stderr:
        pytest.skip("no offscreen OpenGL on this machine")
    assert res.returncode == 0, res.stderr
    img = cv2.imread(str(out))
    assert img.shape == (240, 6 * 240, 3)
    tiles = [img[40:, k * 240:(k + 1) * 240].astype(float) for k in range(6)]
    assert max(abs(t - tiles[0]).mean() for t in tiles[1:]) > 0.2  # a still pose gives 0 (times are cropped off)
    assert not list(tmp_path.glob("*.tmp.png"))
