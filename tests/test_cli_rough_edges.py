"""Smaller things a new user meets: --help descriptions, `info`'s torch line, `bench sim` under load."""

from __future__ import annotations

import json
import re

import pytest

from anyskill_cli import cli
from anyskill_cli.commands import info


def help_of(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as exc:
        cli.main([*argv, "--help"])
    assert exc.value.code == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("argv", [("info",), ("motions", "info"), ("motions", "validate"), ("motions", "render"),
                                  ("bench", "sim"), ("bench", "retarget"), ("bench", "llc")])
def test_help_has_a_description(capsys, argv):
    text = help_of(capsys, *argv)
    usage, _, rest = text.partition("\n\n")
    description = rest.split("\noptions:")[0].split("\npositional arguments:")[0]
    assert len(description.split()) >= 8, text  # a sentence, not just the usage line


def test_info_shows_torch_with_its_build_and_gpu_line(capsys):
    pytest.importorskip("torch")
    import torch

    assert cli.main(["info", "--no-probe"]) == 0
    out = capsys.readouterr().out
    line = next(l for l in out.splitlines() if l.startswith("torch "))
    assert torch.__version__ in line  # with its local tag (+cpu, +cu...) when the build has one
    assert re.search(r"\((CPU-only|CUDA [\d.]+|ROCm [\d.]+) build", line), line
    assert re.search(r"^torch on GPU +\S", out, re.M), out
    assert re.search(r"^devices +cpu \(\d+ cores, (native bf16|no native bf16: precision auto trains in fp32)\)", out, re.M), out


def test_torch_line_names_the_pypi_cuda_build_and_its_size():
    assert "CPU-only" in info._torch_line({"version": "2.5.1+cpu", "cuda": None, "hip": None})
    line = info._torch_line({"version": "2.5.1", "cuda": "12.4", "hip": None})
    assert "CUDA 12.4 build" in line and "6 GB" in line
    assert info._torch_line({"version": None}) == "not installed"


def test_torch_gpu_probe_answers():
    pytest.importorskip("torch")
    import torch

    answer = info.torch_gpu()
    assert answer.startswith("yes" if torch.cuda.is_available() else "no"), answer


def bench_sim(capsys, monkeypatch, load: tuple[float, float, float]) -> tuple[dict, str]:
    pytest.importorskip("mujoco")
    monkeypatch.setattr("os.getloadavg", lambda: load)
    monkeypatch.setattr("os.cpu_count", lambda: 2)
    assert cli.main(["bench", "sim", "--envs", "2", "--steps", "2", "--repeats", "1", "--pybullet-envs", "0"]) == 0
    out, err = capsys.readouterr()
    return json.loads(out.strip().splitlines()[-1]), out + err


def test_bench_sim_warns_when_the_machine_is_busy(capsys, monkeypatch):
    figures, text = bench_sim(capsys, monkeypatch, (1.8, 1.5, 1.2))
    assert figures["busy"] is True and figures["load_average"]["before"] == [1.8, 1.5, 1.2]
    assert "load average (1, 5, 15 min): 1.8, 1.5, 1.2 before" in text
    assert "warning: the machine is busy (load average 1.80 over 2 cores" in text


def test_bench_sim_quiet_machine_gets_no_warning(capsys, monkeypatch):
    figures, text = bench_sim(capsys, monkeypatch, (0.1, 0.2, 0.3))
    assert figures["busy"] is False and "warning" not in text


def test_bench_llc_compare_with_an_unknown_revision_says_so(bundled_library, capsys):
    code = cli.main(["bench", "llc", "--motions", str(bundled_library), "--configs", "tiny",
                     "--compare", "no-such-revision-xyz"])
    err = capsys.readouterr().err
    assert code != 0 and "--compare no-such-revision-xyz" in err and "commit of this repository" in err


def test_bench_llc_new_set_reaches_only_the_new_side(bundled_library, capsys, monkeypatch, tmp_path):
    """--new-set: a setting against the same code without it, both sides alternating."""
    from anyskill_cli.bench import llc

    seen = []

    def fake(tree, name, motions, updates, overrides):
        seen.append((tree, dict(overrides)))
        return {"steps_per_s": 100.0 * (1 + int(overrides.get("enc_frame_stride", 1))), "steps_per_s_after_first": None,
                "env_only_steps_per_s": 1000.0}

    monkeypatch.setattr(llc, "_bench_in", fake)
    monkeypatch.setattr(llc, "_worktree", lambda rev, tmp: str(tmp_path / "old"))
    assert cli.main(["bench", "llc", "--motions", str(bundled_library), "--configs", "cpu", "--compare", "HEAD",
                     "--rounds", "2", "--set", "num_envs=8", "--new-set", "enc_frame_stride=3"]) == 0
    out = capsys.readouterr().out
    assert [o for t, o in seen if t == str(tmp_path / "old")] == [{"num_envs": "8"}] * 2
    assert [o for t, o in seen if t != str(tmp_path / "old")] == [{"num_envs": "8", "enc_frame_stride": "3"}] * 2
    assert "this code with enc_frame_stride=3" in out and " 2.00 " in out  # 400 / 200
    assert cli.main(["bench", "llc", "--motions", str(bundled_library), "--new-set", "enc_frame_stride=3"]) == 2
    assert "--new-set applies to this code's side of --compare REV" in capsys.readouterr().err


def test_progress_into_a_log_writes_a_line_per_interval_and_stays_quiet_for_short_jobs(monkeypatch):
    """A job under nohup writes its progress as plain lines, not carriage-return redraws."""
    import io

    from anyskill_cli import progress as progress_mod

    clock = [0.0]
    monkeypatch.setattr(progress_mod.time, "perf_counter", lambda: clock[0])
    log = io.StringIO()  # not a terminal
    with progress_mod.Progress(100, "fit", unit="step", stream=log, log_every=60.0) as bar:
        for _ in range(100):
            clock[0] += 1.5  # 150 s in all: lines at 60 s and 120 s, and one at the end
            bar.update(1)
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue()
    assert len(lines) == 3, lines
    assert lines[0].startswith("fit: 40.0% (40 of 100 step)"), lines[0]
    assert lines[-1].startswith("fit: 100.0% (100 of 100 step)"), lines[-1]

    short = io.StringIO()
    with progress_mod.Progress(10, "fit", stream=short, log_every=60.0) as bar:
        for _ in range(10):
            clock[0] += 1.0
            bar.update(1)
    assert short.getvalue() == ""
    capped = io.StringIO()  # a job stopped by a time limit: the ETA is the time left, not the count's
    with progress_mod.Progress(1000, "fit", stream=capped, log_every=60.0, time_limit=100.0) as bar:
        for _ in range(70):
            clock[0] += 1.0
            bar.update(1)
    assert capped.getvalue().splitlines()[0].endswith("eta 40s"), capped.getvalue()
    quiet = io.StringIO()  # told to be quiet: nothing, however long
    with progress_mod.Progress(10, "fit", stream=quiet, enabled=False) as bar:
        for _ in range(10):
            clock[0] += 100.0
            bar.update(1)
    assert quiet.getvalue() == ""
