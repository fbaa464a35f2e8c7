"""The method description lives in the project, and everything that cites it points at a real section."""

from __future__ import annotations

import re
import subprocess

from conftest import REPO

METHOD = REPO / "docs" / "method.md"
SECTIONS = ["Overview", "The humanoid", "Motion data and retargeting", "Low-level controller",
            "High-level policy and the CLIP reward", "State projection", "Prompts and their enhancement",
            "Evaluation", "CPU rates"]


def tracked_text_files() -> list:
    try:
        names = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, capture_output=True,
                               text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file but build output
        names = [str(p.relative_to(REPO)) for p in REPO.rglob("*") if p.is_file() and ".egg-info" not in str(p)]
    out = []
    for name in names:
        path = REPO / name
        if path.suffix in (".py", ".md", ".toml", ".txt", ".yaml", ".yml", "") and path.is_file():
            try:
                out.append((name, path.read_text()))
            except UnicodeDecodeError:
                pass
    return out


def test_method_has_the_nine_numbered_sections():
    heads = re.findall(r"^## (\d+)\. (.+)$", METHOD.read_text(), re.M)
    assert [(int(n), t) for n, t in heads] == list(enumerate(SECTIONS, 1))


def test_nothing_points_outside_the_project():
    files = tracked_text_files()
    assert len(files) > 50
    offenders = [name for name, text in files if "DESIGN" + ".md" in text]
    assert not offenders, f"cite docs/method.md instead: {offenders}"
    assert "shared/" not in METHOD.read_text()


def test_every_citation_names_an_existing_section():
    cites = 0
    for name, text in tracked_text_files():
        for m in re.finditer(r"docs/method\.md`?,? sections? ([\d, and]+)", text):
            for n in re.findall(r"\d+", m.group(1)):
                cites += 1
                assert 1 <= int(n) <= len(SECTIONS), f"{name}: {m.group(0)}"
    assert cites >= 5
