"""`anyskill prompts ...` through the real entry point."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from anyskill_cli.cli import main
from anyskill_cli.prompts.format import prompts_dir, read_prompts


def test_command_module_imports_nothing_heavy() -> None:
    code = ("import sys, anyskill_cli.commands.prompts; "
            "print(','.join(m for m in ('torch', 'open_clip', 'yaml') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[1])
    assert out.stdout.strip() == ""


def test_validate_shipped_files(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prompts", "validate"]) == 0
    out = capsys.readouterr().out
    assert "quickstart.yaml: ok, 3 prompts" in out and "eval.yaml: ok" in out


def test_validate_bad_file_exits_nonzero(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("- weight: -1\n  text: walk\n- weight: 1\n")
    assert main(["prompts", "validate", str(bad)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert f"{bad}:1: entry 0: negative weight -1; weights are relative sampling rates >= 0" in err
    assert f"{bad}:3: entry 1: missing field 'text'" in err


def test_list_and_show(capsys: pytest.CaptureFixture[str]) -> None:
    quick = str(prompts_dir() / "quickstart.yaml")
    assert main(["prompts", "list", quick]) == 0
    out = capsys.readouterr().out
    assert "quick-001" in out and "raise both arms" in out
    assert main(["prompts", "show", quick, "quick-002"]) == 0
    out = capsys.readouterr().out
    assert "original: wave the right hand" in out and "enhanced:" in out and "tokens)" in out
    assert main(["prompts", "show", quick, "0"]) == 0
    assert "quick-001" in capsys.readouterr().out


def test_user_errors_are_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    quick = str(prompts_dir() / "quickstart.yaml")
    assert main(["prompts", "show", quick, "nope"]) == 2
    assert main(["prompts", "list", str(tmp_path / "missing.yaml")]) == 2
    assert main(["prompts", "enhance", quick, "--out", str(tmp_path / "o.yaml"), "--backend", "llm"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("anyskill prompts: error: ") for line in err)
    assert "--llm-url" in err[2]
    assert not (tmp_path / "o.yaml").exists()


def test_enhance_rules_backend(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "in.txt"
    src.write_text("do yoga\nraise the left hand above the head\n")
    out = tmp_path / "out.yaml"
    assert main(["prompts", "enhance", str(src), "--out", str(out)]) == 0
    assert f"wrote {out}: 2 prompts, 1 rewritten, 1 kept" in capsys.readouterr().out
    prompts = read_prompts(out)
    assert prompts[0].original == "do yoga" and "left leg" in prompts[0].text and prompts[0].method == "rules"
    assert prompts[1].text == "raise the left hand above the head"
    assert main(["prompts", "validate", str(out)]) == 0
