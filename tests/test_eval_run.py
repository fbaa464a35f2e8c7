"""`anyskill eval INPUT...` on motion files: the bundled raise_arms and squat clips through the CLI,
CLIP_S equal to a direct computation on the random test scorer, absent scorers named, bad input."""

from __future__ import annotations

import json

import pytest

from anyskill_cli.cli import main

RANDOM = "openclip-random:anyskill-tiny"


def test_motion_files_are_scored_checked_and_exported(bundled_library, tmp_path, capsys):
    arms, squat = bundled_library / "clips" / "raise_arms.npz", bundled_library / "clips" / "squat.npz"
    out, vids = tmp_path / "eval", tmp_path / "videos"
    assert main(["eval", str(arms), str(squat), "--text", "raise both arms above the head", "--text", "squat down low",
                 "--reward-model", RANDOM, "--reward-model", "openclip:ViT-B-32/laion2b_s34b_b79k", "--out", str(out),
                 "--export-videos", str(vids), "--eval-texts", ""]) == 0
    info = json.loads((out / "eval_info.json").read_text())
    a, s = info["methods"]
    # State checks from the clips' own bodies: the raised-arms clip has its hands up, the squat goes low.
    assert a["checks"]["hands_above_head"] > 0.3 > s["checks"]["hands_above_head"]
    assert s["checks"]["pelvis_height_m"] < a["checks"]["pelvis_height_m"] - 0.05
    assert a["motion"]["ground_penetration_max_m"] < 0.02 and a["motion"]["fell_episodes"] == 0
    # The OpenCLIP weights are not on this machine: named as absent, the rest still runs.
    assert "openclip:ViT-B-32/laion2b_s34b_b79k" in info["absent_scorers"]
    assert "Absent scorer openclip:ViT-B-32" in (out / "summary.md").read_text()
    # CLIP_S is 100 x the mean cosine of the frames the evaluation rendered, recomputed here.
    from anyskill_cli.motion.clipfile import load_clip
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.render.playback import clip_qpos
    from anyskill_cli.reward.base import load_scorer

    scorer = load_scorer(RANDOM)
    q = clip_qpos(load_clip(arms))[::5]
    with BatchRenderer(scorer.image_size, scorer.image_size) as r:
        f = scorer.encode_images(r.render(q, Camera.hlc())).numpy()
    t = scorer.encode_texts(["raise both arms above the head"]).numpy()[0]
    assert abs(a["scores"][RANDOM]["clip_s"] - 100 * float((f @ t).mean())) < 1e-3
    assert [v["method"] for v in info["videos"]] == [a["method"], s["method"]]
    assert all((tmp_path / "videos" / v["path"].split("/")[-1]).stat().st_size > 1000 for v in info["videos"])
    lines = (out / "summary.csv").read_text().splitlines()
    assert len(lines) == 3 and lines[0].startswith("method,text,CLIP_S")
    capsys.readouterr()
    # The same video folder again: refused (another evaluation's videos), and nothing written.
    out2 = tmp_path / "eval2"
    assert main(["eval", str(arms), "--text", "x", "--reward-model", RANDOM, "--out", str(out2),
                 "--export-videos", str(vids)]) == 2
    assert "already holds another evaluation" in capsys.readouterr().err and not out2.exists()


def test_bad_inputs_are_one_line(bundled_library, tmp_path, capsys):
    arms = bundled_library / "clips" / "raise_arms.npz"
    out = tmp_path / "eval"
    for argv, expect in (
        (["eval", str(arms), "--reward-model", RANDOM, "--out", str(out)], "has no instruction; pass --text"),
        (["eval", str(tmp_path), "--text", "x", "--reward-model", RANDOM, "--out", str(out)], "not one of train-hlc or train-llc run folders"),
        (["eval", str(arms), "--text", "x", "--reward-model", "nope:x", "--out", str(out)], "none of the scorers"),
    ):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert expect in err and len(err.strip().splitlines()) == 1, err
        assert not out.exists()


def test_a_suite_with_a_controller_and_clips_is_one_table(bundled_library, llc_run, tmp_path, capsys):
    """`eval suite FILE --out`: a low-level controller (one row per clip, with its fidelity to the
    clip, rolled out once for both texts) and a motion file per text; mean rows; --plot draws."""
    llc = llc_run
    clips = tmp_path / "clips"
    clips.mkdir()
    for name, text_id in (("raise_arms", "arms"), ("squat", "squat")):
        (clips / f"{text_id}.npz").write_bytes((bundled_library / "clips" / f"{name}.npz").read_bytes())
    suite = tmp_path / "suite.toml"
    suite.write_text(f'''format = "anyskill-eval-suite"
version = 1
[texts]
list = ["raise both arms above the head", "squat down low"]
[settings]
episodes = 1
llc_steps = 12
eval_texts = ""
reward_models = ["{RANDOM}"]
[[methods]]
name = "controller"
kind = "llc"
inputs = ["{llc}"]
[[methods]]
name = "reference"
inputs = ["clips/{{index}}.npz"]
''')
    for i, t in ((1, "arms"), (2, "squat")):
        (clips / f"{i}.npz").write_bytes((clips / f"{t}.npz").read_bytes())
    out = tmp_path / "table"
    capsys.readouterr()
    assert main(["eval", "suite", str(suite), "--out", str(out), "--plot"]) == 0
    info = json.loads((out / "eval_info.json").read_text())
    rows = info["methods"]
    ctrl = [r for r in rows if r["method"].startswith("controller")]
    bundled = ("arms_sides", "bow", "hands_on_head", "hands_on_hips", "idle", "jump", "raise_arms", "reach_forward",
               "right_arm_up", "squat", "twist", "walk", "wave")
    assert len(ctrl) == 2 * len(bundled) and {r["method"] for r in ctrl} == {f"controller:{c}" for c in bundled}
    assert all(r["frames"] == 12 and r["fidelity"]["pose_error"] >= 0 for r in ctrl)
    assert all(0.0 < r["motion"]["torque_effort"] <= 1.0 for r in ctrl)  # torques recorded in the rollouts
    ref = [r for r in rows if r["method"] == "reference"]
    assert [r["text"] for r in ref] == ["raise both arms above the head", "squat down low"]
    assert ref[0]["checks"]["hands_above_head"] > 0.3 > ref[1]["checks"]["hands_above_head"]
    assert ref[0]["motion"]["torque_effort"] is None  # a motion file has no torques
    table = (out / "summary.md").read_text()
    assert "**reference** (mean of 2)" in table and "pose error m" in table
    assert (out / "summary.png").stat().st_size > 5000 and info["plot"].endswith("summary.png")


def test_the_video_folder_flag_says_it_takes_a_folder(capsys):
    with pytest.raises(SystemExit):
        main(["eval", "run", "--help"])
    assert "[--export-videos DIR]" in capsys.readouterr().out


def test_text_file_gives_the_instructions(bundled_library, tmp_path):
    arms, squat = bundled_library / "clips" / "raise_arms.npz", bundled_library / "clips" / "squat.npz"
    texts = tmp_path / "t.yaml"
    texts.write_text("format: anyskill-prompts\nversion: 1\nname: t\ntexts:\n"
                     "- {id: a, weight: 1.0, text: raise both arms above the head}\n"
                     "- {id: b, weight: 1.0, text: squat down low}\n")
    out = tmp_path / "eval"
    assert main(["eval", str(arms), str(squat), "--text-file", str(texts), "--reward-model", RANDOM,
                 "--out", str(out), "--eval-texts", "", "--frame-stride", "20"]) == 0
    info = json.loads((out / "eval_info.json").read_text())
    assert [m["text"] for m in info["methods"]] == ["raise both arms above the head", "squat down low"]


def test_record_states_makes_a_projection_dataset(bundled_library, tmp_path, capsys):
    """eval --record-states: every scored frame's state and feature, one group per rollout, readable by
    finetune-projection's reader; an existing folder is refused before any work."""
    import numpy as np

    from anyskill_cli.motion.clipfile import load_clip
    from anyskill_cli.projection import dataset as D
    from anyskill_cli.render.playback import clip_qpos

    arms, squat = bundled_library / "clips" / "raise_arms.npz", bundled_library / "clips" / "squat.npz"
    states = tmp_path / "states"
    assert main(["eval", str(arms), str(squat), "--text", "raise both arms above the head", "--text", "squat down low",
                 "--reward-model", RANDOM, "--out", str(tmp_path / "eval"), "--eval-texts", "",
                 "--record-states", str(states)]) == 0
    ds = D.open_dataset(states)
    assert ds.scorer["name"] == RANDOM and ds.camera["kind"] == "hlc"
    n = [len(clip_qpos(load_clip(p))[::5]) for p in (arms, squat)]
    assert sorted(ds.groups.values()) == sorted(n) and len(ds.groups) == 2
    recs = list(D.iter_records(ds.shards, D.DamageLog()))
    assert len(recs) == sum(n) and not list(states.parent.glob("states.partial-*"))
    first = next(r for r in recs if "raise_arms" in r.group)
    assert np.allclose(first.qpos, clip_qpos(load_clip(arms))[0]) and abs(np.linalg.norm(first.feature) - 1) < 1e-4
    assert {r.text_id for r in recs} == {0, 1}
    capsys.readouterr()
    assert main(["eval", str(arms), "--text", "x", "--reward-model", RANDOM, "--out", str(tmp_path / "eval2"),
                 "--record-states", str(states)]) == 2
    assert "already exists" in capsys.readouterr().err and not (tmp_path / "eval2").exists()
