"""The rating-study kit: `eval study make` and `eval study aggregate` round trip, blinding, bad input."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

from anyskill_cli.cli import main
from anyskill_cli.errors import AnyskillError
from anyskill_cli.eval import aggregate, study

METHODS = {"AnySkillFull": 3, "MotionCLIPbase": 3}
TEXTS = ["raise two arms", "dance and turn around", "coiling the arm, throw a ball"]


def write_video(path: Path, shade: int, frames: int = 6) -> Path:
    """A tiny H.264 clip of a moving square (no rendering needed)."""
    from anyskill_cli.render.video import VideoWriter

    with VideoWriter(path, fps=10) as v:
        for t in range(frames):
            img = np.full((32, 48, 3), shade, np.uint8)
            img[8:16, 4 * t:4 * t + 8] = 255 - shade
            v.write(img)
    return path


def make_eval_dir(root: Path, method: str, n: int, shade: int) -> Path:
    """An evaluation folder as `anyskill eval --export-videos` writes it: videos + eval_info.json."""
    d = root / f"eval_{method}"
    entries = []
    for i in range(n):
        write_video(d / "videos" / f"{method}_episode{i}.mp4", shade + 20 * i)
        entries.append({"path": f"videos/{method}_episode{i}.mp4", "method": method, "text": TEXTS[i % len(TEXTS)]})
    (d / "eval_info.json").write_text(json.dumps({"config": {"method": method}, "videos": entries}))
    return d


@pytest.fixture(scope="module")
def eval_dirs(tmp_path_factory) -> list[Path]:
    root = tmp_path_factory.mktemp("evals")
    return [make_eval_dir(root, m, n, 40 + 100 * k) for k, (m, n) in enumerate(METHODS.items())]


@pytest.fixture(scope="module")
def made(eval_dirs, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("made") / "study"
    study.run(study.StudyConfig(inputs=[str(d) for d in eval_dirs], out=str(out), raters=4, attention_checks=1))
    return out


def key_of(study_dir: Path) -> dict:
    return json.loads((study_dir / "key.json").read_text())


def write_ratings(path: Path, key: dict, rater: str, score) -> Path:
    """A CSV as the page downloads it; `score(clip info, criterion) -> value`."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["study", "rater", "position", "clip", *study.CRITERIA_KEYS])
        for i, cid in enumerate(key["raters"][rater], 1):
            w.writerow([key["study"], rater, i, cid, *(score(cid, key["clips"][cid], c) for c in study.CRITERIA_KEYS)])
    return path


def test_study_folder_layout(made):
    key = key_of(made)
    assert sorted(p.name for p in made.iterdir()) == ["README.md", "key.json", "share"]
    originals = [c for c, v in key["clips"].items() if not v["repeat_of"]]
    repeats = {c: v["repeat_of"] for c, v in key["clips"].items() if v["repeat_of"]}
    assert len(originals) == 6 and len(repeats) == 1
    assert key["methods"] == list(METHODS)
    videos = sorted(p.name for p in (made / "share" / "videos").iterdir())
    assert videos == sorted(f"{c}.mp4" for c in key["clips"])
    for code, order in key["raters"].items():
        assert sorted(order) == sorted(key["clips"])
        pos = {c: i for i, c in enumerate(order)}
        assert all(abs(pos[r] - pos[o]) >= study.MIN_REPEAT_GAP for r, o in repeats.items())
    assert len({tuple(o) for o in key["raters"].values()}) == 4  # each rater has an own order
    rep, orig = next(iter(repeats.items()))
    assert (made / "share/videos" / f"{rep}.mp4").read_bytes() == (made / "share/videos" / f"{orig}.mp4").read_bytes()


def test_nothing_a_rater_sees_names_a_method(made, eval_dirs):
    secrets = [m.lower() for m in METHODS] + ["episode", "eval_", "lavf", "lavc", "x264", "libx264"]
    for p in (made / "share").rglob("*"):
        assert not any(s in str(p.relative_to(made)).lower() for s in secrets), p
        if p.is_file():
            data = p.read_bytes().lower()
            assert not any(s.encode() in data for s in secrets), (p, [s for s in secrets if s.encode() in data])
    page = (made / "share" / "index.html").read_text()
    assert all(t in page for t in TEXTS)  # the instructions are shown, only they
    assert "__STUDY_DATA__" not in page
    # the clip list in the page is sorted by id, so its order says nothing about the inputs
    data = json.loads(re.search(r"const STUDY = (.*?);</script>", page).group(1))
    assert list(data["clips"]) == sorted(data["clips"])
    assert set(data) == {"study", "title", "scale", "criteria", "clips", "raters"}


def test_blinded_video_still_decodes(made):
    import imageio_ffmpeg

    clip = next((made / "share" / "videos").iterdir())
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(clip))
    assert frames == 6
    assert study.video_codec(clip) == "h264"


def test_same_inputs_same_ids_other_seed_other_ids(eval_dirs, made, tmp_path):
    again = tmp_path / "again"
    study.run(study.StudyConfig(inputs=[str(d) for d in eval_dirs], out=str(again), raters=4, attention_checks=1))
    assert key_of(again)["clips"] == key_of(made)["clips"] and key_of(again)["raters"] == key_of(made)["raters"]
    other = tmp_path / "other"
    study.run(study.StudyConfig(inputs=[str(d) for d in eval_dirs], out=str(other), raters=4, seed=1))
    assert key_of(other)["study"] != key_of(made)["study"]
    assert set(key_of(other)["clips"]).isdisjoint(key_of(made)["clips"])


def good(cid, info, criterion):
    """AnySkillFull rated 7 and 8 by alternate criteria, the baseline 3; deterministic per clip."""
    base = 7 if info["method"] == "AnySkillFull" else 3
    return base + (1 if criterion in ("smoothness", "physics") else 0)


def test_round_trip_means_and_intervals(made, tmp_path):
    key = key_of(made)
    files = [write_ratings(tmp_path / f"{r}.csv", key, r, good) for r in key["raters"]]
    result, table = aggregate.run(aggregate.AggregateConfig(ratings=[str(f) for f in files], key=str(made / "key.json"),
                                                            out=str(tmp_path / "res")))
    full, base = result["methods"]["AnySkillFull"], result["methods"]["MotionCLIPbase"]
    assert full["success"]["mean"] == 7 and full["physics"]["mean"] == 8 and base["success"]["mean"] == 3
    assert full["success"]["raters"] == 4 and full["success"]["ratings"] == 12  # the repeat is not counted
    assert full["success"]["ci_low"] == full["success"]["ci_high"] == 7  # everyone agrees
    assert not any(r["flagged"] for r in result["raters"].values())
    assert result["agreement"]["success"]["krippendorff_alpha"] == pytest.approx(1.0)
    assert result["agreement"]["success"]["icc2k"] == pytest.approx(1.0)
    assert "| AnySkillFull | 7.00 [7.00, 7.00] | 7.00 [7.00, 7.00] | 8.00 [8.00, 8.00] | 8.00 [8.00, 8.00] | 4 | 12 |" in table
    assert table.splitlines()[0] == "| Method | Success | Natural | Smooth | Physics | raters | ratings |"
    assert (tmp_path / "res" / "table.md").read_text() == table
    rows = list(csv.DictReader((tmp_path / "res" / "table.csv").open()))
    assert len(rows) == 8 and rows[0]["method"] == "AnySkillFull" and float(rows[0]["mean"]) == 7.0
    assert json.loads((tmp_path / "res" / "aggregate.json").read_text())["study"] == key["study"]


def test_noisy_raters_give_intervals_around_the_mean(made, tmp_path):
    key = key_of(made)
    rng = np.random.default_rng(0)
    noise = {r: rng.integers(-2, 3) for r in key["raters"]}
    files = [write_ratings(tmp_path / f"{r}.csv", key, r, lambda cid, info, c, r=r: good(cid, info, c) + noise[r])
             for r in key["raters"]]
    result, _ = aggregate.run(aggregate.AggregateConfig(ratings=[str(f) for f in files], key=str(made)))
    s = result["methods"]["AnySkillFull"]["success"]
    assert s["mean"] == pytest.approx(7 + np.mean(list(noise.values())))
    assert s["ci_low"] <= s["mean"] <= s["ci_high"] and s["ci_high"] > s["ci_low"]


def test_flagged_raters(made, tmp_path):
    key = key_of(made)
    repeat = next(c for c, v in key["clips"].items() if v["repeat_of"])
    files = [write_ratings(tmp_path / f"{r}.csv", key, r, good) for r in ("R01", "R02")]
    files.append(write_ratings(tmp_path / "R03.csv", key, "R03", lambda *a: 5))  # one value to everything
    files.append(write_ratings(tmp_path / "R04.csv", key, "R04",
                               lambda cid, info, c: 0 if cid == repeat and good(cid, info, c) > 4 else
                               (10 if cid == repeat else good(cid, info, c))))
    result, table = aggregate.run(aggregate.AggregateConfig(ratings=[str(f) for f in files], key=str(made)))
    flags = {r: v["flags"] for r, v in result["raters"].items() if v["flagged"]}
    assert set(flags) == {"R03", "R04"}
    assert "5 to everything" in flags["R03"][0] and "attention check" in flags["R04"][0]
    assert result["methods"]["AnySkillFull"]["success"]["raters"] == 2
    assert "Flagged raters (left out): R03" in table
    kept, _ = aggregate.run(aggregate.AggregateConfig(ratings=[str(f) for f in files], key=str(made), keep_flagged=True))
    assert kept["methods"]["AnySkillFull"]["success"]["raters"] == 4


def _edit_csv(src: Path, dst: Path, edit) -> Path:
    rows = list(csv.reader(src.open()))
    edit(rows)
    with dst.open("w", newline="") as fh:
        csv.writer(fh).writerows(rows)
    return dst


@pytest.mark.parametrize("edit,message", [
    (lambda rows: rows[1].__setitem__(3, "ffffffx"), "clip id 'ffffffx' is not in the key"),
    (lambda rows: [r.pop() for r in rows], "missing column(s) physics"),
    (lambda rows: rows[2].__setitem__(4, "11"), "success = 11 is outside 0-10"),
    (lambda rows: rows[2].__setitem__(5, "-1"), "naturalness = -1 is outside 0-10"),
    (lambda rows: rows[3].__setitem__(6, ""), "no smoothness rating"),
    (lambda rows: rows[3].__setitem__(6, "good"), "smoothness = 'good' is not a number"),
    (lambda rows: rows[1].__setitem__(0, "0123456789"), "study '0123456789' is not the key's"),
    (lambda rows: rows[1].__setitem__(1, "R99"), "rater code 'R99' is not one of the study's"),
    (lambda rows: rows.append(list(rows[1])), "already rated clip"),
    (lambda rows: rows.__delitem__(slice(1, None)), "no ratings in the file"),
])
def test_bad_ratings_files(made, tmp_path, edit, message):
    key = key_of(made)
    src = write_ratings(tmp_path / "ok.csv", key, "R01", good)
    bad = _edit_csv(src, tmp_path / "bad.csv", edit)
    with pytest.raises(AnyskillError) as err:
        aggregate.run(aggregate.AggregateConfig(ratings=[str(bad)], key=str(made / "key.json")))
    assert message in str(err.value) and "bad.csv" in str(err.value)
    assert "\n" not in str(err.value)


def test_bad_key(made, tmp_path, capsys):
    ratings = write_ratings(tmp_path / "ok.csv", key_of(made), "R01", good)
    (tmp_path / "k.json").write_text('{"format": "other"}')
    assert main(["eval", "study", "aggregate", str(ratings), "--key", str(tmp_path / "k.json")]) == 2
    assert "not a study key" in capsys.readouterr().err
    assert main(["eval", "study", "aggregate", str(ratings), "--key", str(tmp_path / "missing.json")]) == 2


def test_cli_round_trip(eval_dirs, tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["eval", "study", "make", *map(str, eval_dirs), "--out", str(out), "--raters", "2"]) == 0
    assert "send to raters" in capsys.readouterr().out
    key = key_of(out)
    assert list(key["raters"]) == ["R01", "R02"]
    files = [str(write_ratings(tmp_path / f"{r}.csv", key, r, good)) for r in key["raters"]]
    assert main(["eval", "study", "aggregate", *files, "--key", str(out / "key.json"), "--out", str(tmp_path / "r")]) == 0
    printed = capsys.readouterr().out
    assert "| MotionCLIPbase | 3.00" in printed and (tmp_path / "r" / "aggregate.json").is_file()


def test_existing_study_needs_overwrite(eval_dirs, tmp_path, capsys):
    out = tmp_path / "s"
    args = ["eval", "study", "make", *map(str, eval_dirs), "--out", str(out), "--raters", "2"]
    assert main(args) == 0
    before = key_of(out)["study"]
    assert main(args + ["--seed", "5"]) == 2
    err = capsys.readouterr().err
    assert "already exists" in err and "--overwrite" in err and len(err.strip().splitlines()) == 1
    assert key_of(out)["study"] == before
    assert main(args + ["--seed", "5", "--overwrite"]) == 0
    assert key_of(out)["study"] != before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s"]  # no temporary folders left
    other = tmp_path / "not_a_study"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert main(["eval", "study", "make", *map(str, eval_dirs), "--out", str(other), "--overwrite"]) == 2
    assert "not a study folder" in capsys.readouterr().err and (other / "notes.txt").is_file()


def test_bare_videos(tmp_path):
    v1 = write_video(tmp_path / "mine" / "a.mp4", 10)
    v2 = write_video(tmp_path / "mine" / "b.mp4", 90)
    with pytest.raises(AnyskillError, match="needs its instruction: add --text"):
        study.run(study.StudyConfig(inputs=[str(v1)], out=str(tmp_path / "s")))
    res = study.run(study.StudyConfig(inputs=[str(v1), str(v2)], out=str(tmp_path / "s"), text="wave", raters=1))
    assert res.methods == {"mine": 2} and res.repeats == 1
    res = study.run(study.StudyConfig(inputs=[str(v1)], out=str(tmp_path / "s2"), text="wave", method="X", raters=1))
    assert res.methods == {"X": 1}
    assert not (tmp_path / "s3").exists()


def test_bad_inputs(tmp_path, eval_dirs):
    def check(inputs, message):
        with pytest.raises(AnyskillError, match=re.escape(message)):
            study.run(study.StudyConfig(inputs=[str(i) for i in inputs], out=str(tmp_path / "s"), text="t"))
        assert not (tmp_path / "s").exists(), message

    plain = tmp_path / "plain"
    plain.mkdir()
    check([plain], "no eval_info.json")
    (tmp_path / "bad.txt").write_text("x")
    check([tmp_path / "bad.txt"], "not a browser video")
    check([tmp_path / "nope"], "no such file")
    broken = tmp_path / "broken"
    broken.mkdir()
    info = broken / "eval_info.json"
    info.write_text(json.dumps({"videos": [{"path": "gone.mp4", "method": "m", "text": "t"}]}))
    check([broken], "video gone.mp4 not found")
    info.write_text(json.dumps({"videos": [{"path": "gone.mp4", "text": "t"}]}))
    check([info], 'has no "method" string')
    info.write_text(json.dumps({"runs": []}))
    check([broken], 'no "videos" list')
    info.write_text("{")
    check([broken], "not readable JSON")
    check([eval_dirs[0], eval_dirs[0]], "given twice")
    fake = tmp_path / "fake.mp4"
    fake.write_bytes(b"not a video at all")
    check([fake], "no video stream")
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".s.partial")]


def test_text_cannot_break_out_of_the_page(tmp_path):
    v = write_video(tmp_path / "m" / "a.mp4", 50)
    study.run(study.StudyConfig(inputs=[str(v)], out=str(tmp_path / "s"), text="wave </script><b>hi", raters=1))
    page = (tmp_path / "s" / "share" / "index.html").read_text()
    assert "</script><b>" not in page and "wave <\\/script><b>hi" in page


@pytest.mark.parametrize("suffix,codec", [(".mp4", "libx264"), (".webm", "libvpx-vp9")])
def test_container_metadata_is_stripped(tmp_path, suffix, codec):
    import imageio_ffmpeg

    src = tmp_path / f"src{suffix}"
    writer = imageio_ffmpeg.write_frames(str(src), (48, 32), fps=10, codec=codec, macro_block_size=1,
                                         output_params=["-metadata", "title=SecretMethodName", "-metadata", "comment=SecretMethodName"])
    writer.send(None)
    for i in range(4):
        writer.send(np.full((32, 48, 3), 60 * i, np.uint8))
    writer.close()
    assert b"SecretMethodName" in src.read_bytes()
    dst = tmp_path / f"dst{suffix}"
    study.blind_copy(src, dst)
    data = dst.read_bytes()
    assert b"SecretMethodName" not in data and b"Lavc" not in data
    assert imageio_ffmpeg.count_frames_and_secs(str(dst))[0] == 4


def test_eval_command_dispatch(capsys):
    assert main(["eval"]) == 0 and "anyskill eval study make" in capsys.readouterr().out
    assert main(["eval", "study"]) == 0 and "make" in capsys.readouterr().out
    assert main(["eval", "runs/hlc", "--out", "x"]) == 2  # an unknown first word is an INPUT of `eval run`
    assert "runs/hlc: not one of train-hlc or train-llc run folders" in capsys.readouterr().err
    assert main(["eval", "run", "study", "--out", "x"]) == 2  # `eval run study`: an INPUT named study
    assert "study: not one of train-hlc or train-llc run folders" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # argparse: a missing required flag
        main(["eval", "study", "make", "a.mp4"])
