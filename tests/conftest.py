"""Shared fixtures: the real mocap set and retargeted libraries built once per session.

The real mocap is `$ANYSKILL_MOCAP` when set, else `../shared/mocap` beside the repository (a
folder with the README that indexes the clips). Without it the tests that need it are skipped,
and the session header says so; `ANYSKILL_REQUIRE_MOCAP=1` (set by `.ci/run`) makes them fail.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BUNDLED = REPO / "motions" / "default"

# MuJoCo picks its GL backend when first imported; tests that render run after tests that only
# simulate, so choose a working offscreen backend (EGL or OSMesa) before any test imports MuJoCo.
from anyskill_cli.render.gl import ensure_backend  # noqa: E402

ensure_backend()


def _mocap_dir() -> tuple[Path | None, str]:
    """(the mocap folder or None, where it was looked for and why there)."""
    env = os.environ.get("ANYSKILL_MOCAP")
    # An explicit $ANYSKILL_MOCAP that is wrong is not replaced by the default: the user asked for it.
    where = Path(env).expanduser() if env else REPO.parent / "shared" / "mocap"
    how = "$ANYSKILL_MOCAP" if env else "../shared/mocap beside the repository"
    found = (where / "README.md").is_file()
    return (where.resolve() if found else None), (how if found else f"{where} ({how})")


MOCAP, MOCAP_SOURCE = _mocap_dir()
REQUIRE_MOCAP = os.environ.get("ANYSKILL_REQUIRE_MOCAP", "") not in ("", "0")
_MISSING = f"real mocap not found at {MOCAP_SOURCE} (no README.md there); set ANYSKILL_MOCAP or put it at ../shared/mocap"


def _mocap_line() -> str:
    if MOCAP is not None:
        return f"real mocap: {MOCAP} (from {MOCAP_SOURCE})"
    if REQUIRE_MOCAP:
        return f"real mocap: MISSING, and ANYSKILL_REQUIRE_MOCAP=1 makes the tests that need it fail ({_MISSING})"
    return f"real mocap: not found at {MOCAP_SOURCE}; the tests that need it are skipped (see -rs)"


def pytest_report_header(config) -> str:
    return _mocap_line()


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:
    # The header is not printed under -q (the project's default addopts); say it once at the end then.
    if config.get_verbosity() < 0:
        terminalreporter.write_line(_mocap_line())


@pytest.fixture(scope="session")
def mocap_dir() -> Path:
    if MOCAP is None:
        if REQUIRE_MOCAP:
            pytest.fail(f"ANYSKILL_REQUIRE_MOCAP=1: {_MISSING}", pytrace=False)
        pytest.skip(_MISSING)
    return MOCAP


# For tests that read MOCAP directly: skip or fail through the fixture above.
needs_mocap = pytest.mark.usefixtures("mocap_dir")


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


@pytest.fixture(scope="session")
def llc_run(bundled_library, tmp_path_factory) -> Path:
    """A one-update train-llc run on the bundled clips (llc_tiny.toml), for the stages built on a
    controller; tests only read it."""
    from anyskill_cli.cli import main

    out = tmp_path_factory.mktemp("llc") / "run"
    assert main(["train-llc", "--motions", str(bundled_library), "--config", str(REPO / "pipelines" / "llc_tiny.toml"),
                 "--out", str(out), "--set", "max_updates=1", "--quiet"]) == 0
    return out
