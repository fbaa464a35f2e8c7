"""Where the test suite finds real mocap, what it says about it, and what CI runs.

Each case runs pytest in a throwaway copy: DIR/repo/tests/conftest.py (this repository's) and a
small test that needs mocap, with or without DIR/shared/mocap beside it.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO

NEEDS = '''
from conftest import needs_mocap, MOCAP

@needs_mocap
def test_reads_mocap():
    assert (MOCAP / "README.md").is_file()

def test_fixture(mocap_dir):
    assert (mocap_dir / "README.md").is_file()
'''


@pytest.fixture
def sandbox(tmp_path) -> Path:
    tests = tmp_path / "repo" / "tests"
    tests.mkdir(parents=True)
    shutil.copy(REPO / "tests" / "conftest.py", tests / "conftest.py")
    (tests / "test_needs.py").write_text(NEEDS)
    return tmp_path


def pytest_in(sandbox: Path, *flags: str, **env: str) -> subprocess.CompletedProcess:
    clean = {k: v for k, v in os.environ.items() if k not in ("ANYSKILL_MOCAP", "ANYSKILL_REQUIRE_MOCAP", "PYTEST_ADDOPTS")}
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *flags, "tests"],
                          cwd=sandbox / "repo", env={**clean, **env}, capture_output=True, text=True, timeout=120)


def add_mocap(folder: Path) -> Path:
    folder.mkdir(parents=True)
    (folder / "README.md").write_text("index\n")
    return folder


def test_mocap_beside_the_repository_is_found_and_named(sandbox):
    mocap = add_mocap(sandbox / "shared" / "mocap")
    res = pytest_in(sandbox)
    assert res.returncode == 0, res.stdout
    assert f"real mocap: {mocap.resolve()} (from ../shared/mocap beside the repository)" in res.stdout
    assert res.stdout.count("real mocap:") == 1
    assert "2 passed" in res.stdout


def test_environment_variable_wins(sandbox):
    add_mocap(sandbox / "shared" / "mocap")
    other = add_mocap(sandbox / "elsewhere")
    res = pytest_in(sandbox, "-v", ANYSKILL_MOCAP=str(other))
    assert res.returncode == 0, res.stdout
    assert f"real mocap: {other.resolve()} (from $ANYSKILL_MOCAP)" in res.stdout
    assert res.stdout.count("real mocap:") == 1  # in the header under -v, not again at the end


def test_missing_mocap_skips_with_the_reason(sandbox):
    res = pytest_in(sandbox, "-rs")
    assert res.returncode == 0, res.stdout
    assert "2 skipped" in res.stdout
    assert "the tests that need it are skipped" in res.stdout
    assert re.search(r"SKIPPED .*real mocap not found at .*shared/mocap", res.stdout)


def test_a_wrong_environment_variable_is_not_replaced_by_the_default(sandbox):
    add_mocap(sandbox / "shared" / "mocap")
    res = pytest_in(sandbox, "-rs", ANYSKILL_MOCAP=str(sandbox / "typo"))
    assert "2 skipped" in res.stdout and "typo" in res.stdout


def test_required_mocap_that_is_missing_fails(sandbox):
    res = pytest_in(sandbox, ANYSKILL_REQUIRE_MOCAP="1")
    assert res.returncode == 1, res.stdout
    assert "2 errors" in res.stdout, res.stdout  # failed at setup, by the mocap_dir fixture
    assert "ANYSKILL_REQUIRE_MOCAP=1" in res.stdout


def test_ci_runs_the_readme_test_command_and_requires_mocap():
    ci = (REPO / ".ci" / "run").read_text()
    readme = (REPO / "README.md").read_text()
    command = re.search(r"Tests \(.*?```bash\n(.*?)\n```", readme, re.S).group(1).strip()
    assert command.endswith("python -m pytest -rs")
    assert command in ci
    assert "ANYSKILL_REQUIRE_MOCAP=1" in ci
    assert "/work" not in (REPO / "tests" / "conftest.py").read_text()  # no machine path


def test_llm_test_server_prints_no_traceback(tmp_path):
    """The LLM timeout test's server answers after its client gave up; that must stay silent."""
    wait = tmp_path / "test_wait.py"
    wait.write_text("import time\n\ndef test_wait():\n    time.sleep(1.0)  # time for a late handler to write\n")
    clean = {k: v for k, v in os.environ.items() if k != "PYTEST_ADDOPTS"}
    res = subprocess.run([sys.executable, "-m", "pytest", "-s", "-q", "-p", "no:cacheprovider",
                          "tests/test_prompts_llm.py::test_timeout_is_retried_then_reported", str(wait)],
                         cwd=REPO, env=clean, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "Traceback" not in res.stdout + res.stderr and "BrokenPipeError" not in res.stdout + res.stderr
