"""Damaged clip files: one line naming the file in every command that reads clips, never a traceback."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import numpy as np
import pytest

from anyskill_cli import cli
from anyskill_cli.errors import InputFileError
from anyskill_cli.motion.clipfile import load_clip, save_clip

from conftest import BUNDLED, REPO


def truncate_half(path: Path) -> None:
    with open(path, "r+b") as fh:
        fh.truncate(path.stat().st_size // 2)


@pytest.fixture
def damaged_library(tmp_path, bundled_library) -> Path:
    """A copy of the bundled library with walk.npz cut to half its size."""
    lib = tmp_path / "lib"
    shutil.copytree(bundled_library, lib)
    truncate_half(lib / "clips" / "walk.npz")
    return lib


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    return lines[0]


@pytest.mark.parametrize("damage", ["half", "tenth", "nine_tenths", "flipped", "empty"])
def test_load_clip_names_a_damaged_file(tmp_path, bundled_library, damage):
    path = tmp_path / "walk.npz"
    data = (bundled_library / "clips" / "walk.npz").read_bytes()
    n = len(data)
    if damage == "flipped":  # bytes overwritten inside the compressed arrays
        data = data[: n // 2] + bytes(b ^ 0xFF for b in data[n // 2: n // 2 + 64]) + data[n // 2 + 64:]
    else:
        data = data[: {"half": n // 2, "tenth": n // 10, "nine_tenths": 9 * n // 10, "empty": 0}[damage]]
    path.write_bytes(data)
    with pytest.raises(InputFileError, match="walk.npz"):
        load_clip(path)


def test_validate_reports_a_damaged_clip_and_checks_the_others(damaged_library, capsys):
    wave = damaged_library / "clips" / "wave.npz"
    clip = load_clip(wave)
    clip.dof_pos[:, 0] = 3.0  # abdomen x beyond its 60-degree range
    save_clip(clip, wave)
    assert cli.main(["motions", "validate", str(damaged_library)]) == 2
    out, err = capsys.readouterr()
    assert "walk.npz" in out and "damaged" in out
    assert "wave: " in out and "outside their ranges" in out  # checked after the damaged one
    assert "2 of 13 clips invalid" in one_line(err)


def test_motions_info_names_the_damaged_file(damaged_library, capsys):
    assert cli.main(["motions", "info", str(damaged_library)]) == 2
    assert "walk.npz" in one_line(capsys.readouterr().err)


def test_render_names_the_damaged_file_and_writes_nothing(damaged_library, tmp_path, capsys):
    out = tmp_path / "video" / "walk.mp4"
    assert cli.main(["motions", "render", str(damaged_library / "clips" / "walk.npz"), "--out", str(out)]) == 2
    assert "walk.npz" in one_line(capsys.readouterr().err)
    assert not out.parent.exists()


def test_train_llc_names_the_damaged_file_and_writes_nothing(damaged_library, tmp_path, capsys):
    pytest.importorskip("torch")
    run = tmp_path / "run"
    code = cli.main(["train-llc", "--motions", str(damaged_library), "--config", str(REPO / "pipelines" / "llc_tiny.toml"),
                     "--out", str(run), "--quiet"])
    assert code == 2
    assert "walk.npz" in one_line(capsys.readouterr().err)
    assert not run.exists()


def test_library_index_without_a_file_key_is_one_line(damaged_library, capsys):
    index = damaged_library / "library.toml"
    index.write_text(index.read_text().replace('file = "clips/idle.npz"\n', "", 1))
    assert cli.main(["motions", "info", str(damaged_library)]) == 2
    assert "library.toml" in one_line(capsys.readouterr().err)


@pytest.mark.parametrize("mask,mode", [(0o022, 0o644), (0o077, 0o600)])
def test_clip_files_honour_the_umask(tmp_path, mask, mode):
    old = os.umask(mask)
    try:
        assert cli.main(["retarget", str(BUNDLED / "wave.bvh"), "--out", str(tmp_path / "lib"), "--quiet", "--jobs", "1"]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "lib" / "clips" / "wave.npz").stat().st_mode) == mode
    assert np.isfinite(load_clip(tmp_path / "lib" / "clips" / "wave.npz").dof_pos).all()


def test_motions_info_names_a_damaged_report(tmp_path, bundled_library, capsys):
    lib = tmp_path / "lib"
    shutil.copytree(bundled_library, lib)
    truncate_half(lib / "report.json")
    assert cli.main(["motions", "info", str(lib)]) == 2
    assert "report.json" in one_line(capsys.readouterr().err)
