"""Shared fixtures: the real mocap set (../shared/mocap) and retargeted libraries built once per session."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BUNDLED = REPO / "motions" / "default"


def _mocap_dir() -> Path | None:
    for c in (os.environ.get("ANYSKILL_MOCAP"), REPO.parent / "shared" / "mocap", Path("/work/shared/mocap")):
        if c and Path(c, "README.md").is_file():
            return Path(c)
    return None


MOCAP = _mocap_dir()
needs_mocap = pytest.mark.skipif(MOCAP is None, reason="real mocap not found (set ANYSKILL_MOCAP or put it at ../shared/mocap)")


@pytest.fixture(scope="session")
def mocap_dir() -> Path:
    if MOCAP is None:
        pytest.skip("real mocap not found (set ANYSKILL_MOCAP or put it at ../shared/mocap)")
    return MOCAP


@pytest.fixture(scope="session")
def full_library(tmp_path_factory, mocap_dir):
    """Every clip of ../shared/mocap retargeted once (about 30 s on 2 cores)."""
    from anyskill_cli.stages.retarget import RetargetConfig, run

    out = tmp_path_factory.mktemp("full_library")
    return run(RetargetConfig(inputs=[str(mocap_dir)], out=str(out), jobs=2), progress=False)


@pytest.fixture(scope="session")
def small_library(tmp_path_factory, mocap_dir) -> Path:
    """A walk, a wave and a bow from real mocap plus the bundled clips (a few seconds)."""
    from anyskill_cli.stages.retarget import RetargetConfig, run

    out = tmp_path_factory.mktemp("small_library")
    files = [
        mocap_dir / "cmu_bvh" / "07_05.bvh",
        mocap_dir / "bandai_bvh" / "dataset-2" / "dataset-2_wave-right-hand_normal_018.bvh",
        mocap_dir / "bandai_bvh" / "dataset-1" / "dataset-1_bow_normal_001.bvh",
    ]
    run(RetargetConfig(inputs=[str(f) for f in files], out=str(out), jobs=1), progress=False)
    return out


@pytest.fixture(scope="session")
def bundled_library(tmp_path_factory) -> Path:
    """The bundled default clips retargeted (no external data needed)."""
    from anyskill_cli.stages.retarget import RetargetConfig, run

    out = tmp_path_factory.mktemp("bundled_library")
    run(RetargetConfig(inputs=[str(BUNDLED)], out=str(out), jobs=1), progress=False)
    return out
