"""collect-states, finetune-projection and train-hlc --reward-model projection:RUN through the CLI at toy
size, on real renders of the bundled clips: a projection that learns on held-out clips, fine-tuning,
a damaged chunk skipped and counted, training without rendering, drift checks, and bad input."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from anyskill_cli.cli import main
from anyskill_cli.errors import AnyskillError

REPO = Path(__file__).resolve().parents[1]
HLC_TINY = str(REPO / "pipelines" / "hlc_tiny.toml")
HC = "humanoid-clip:default"
RANDOM = "openclip-random:anyskill-tiny"
TEXT = "raise both arms above the head"
FAST = ["--batch-size", "32", "--eval-every", "20", "--log-every", "10", "--threads", "1", "--quiet"]


def _one_line_error(capsys, *expect: str) -> str:
    """The error is one line (beside the notices that a random test scorer is in use)."""
    err = "\n".join(x for x in capsys.readouterr().err.splitlines() if "RANDOM weights" not in x)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    for e in expect:
        assert e in err, (e, err)
    return err


@pytest.fixture(scope="module")
def hc_data(bundled_library, tmp_path_factory) -> Path:
    """Every 4th frame of the six bundled clips, as recorded and turned, scored by humanoid-clip."""
    out = tmp_path_factory.mktemp("states") / "hc"
    assert main(["collect-states", "--motions", str(bundled_library), "--reward-model", HC, "--out", str(out),
                 "--frame-stride", "4", "--variants", "2", "--shard-records", "120", "--chunk-bytes", "16384",
                 "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def rnd_data(bundled_library, llc_run, tmp_path_factory) -> Path:
    """Clip frames and two controller rollouts under random latents, scored by the random test scorer."""
    out = tmp_path_factory.mktemp("states") / "rnd"
    assert main(["collect-states", "--motions", str(bundled_library), "--reward-model", RANDOM, "--out", str(out),
                 "--frame-stride", "6", "--variants", "2", "--llc", str(llc_run), "--llc-envs", "2", "--llc-steps", "12",
                 "--llc-stride", "4", "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def rnd_projection(rnd_data, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("proj") / "rnd"
    assert main(["finetune-projection", str(rnd_data), "--out", str(out), "--max-updates", "20", *FAST]) == 0
    return out


def test_collect_states_records_every_frame_by_clip(hc_data, bundled_library, capsys):
    from anyskill_cli.motion.library import MotionLibrary
    from anyskill_cli.projection import dataset as D

    man = json.loads((hc_data / "dataset.json").read_text())
    assert man["schema"] == D.SCHEMA and man["scorer"]["name"] == HC and man["scorer"]["image_size"] == 112
    assert man["camera"]["kind"] == "hlc" and man["camera"]["eye"] == [3.0, 0.0, 1.0]
    lib = MotionLibrary.load(bundled_library)
    expected = {f"{bundled_library.name}/{n}": 2 * len(range(0, f, 4)) for n, f in zip(lib.names, lib.num_frames)}
    ds = D.open_dataset(hc_data)
    assert ds.groups == expected and len(ds.shards) == -(-sum(expected.values()) // 120)
    recs = list(D.iter_records(ds.shards, D.DamageLog()))
    assert len(recs) == sum(expected.values()) and [r.index for r in recs] == list(range(len(recs)))
    plain, turned = recs[0], recs[1]  # variant 0 as recorded, variant 1 turned and seen from another eye
    assert plain.perturbation == {} and list(plain.eye) == [3.0, 0.0, 1.0]
    assert set(turned.perturbation) == {"yaw_deg", "eye_offset"} and turned.frame == plain.frame
    assert plain.feature.shape == (256,) and abs(float((plain.feature ** 2).sum()) - 1.0) < 1e-4
    # A rerun with the same flags keeps everything; with other settings it is refused.
    assert main(["collect-states", "--motions", str(bundled_library), "--reward-model", HC, "--out", str(hc_data),
                 "--frame-stride", "4", "--variants", "2", "--shard-records", "120", "--chunk-bytes", "16384",
                 "--quiet"]) == 0
    assert "0 shards made" in capsys.readouterr().out
    assert main(["collect-states", "--motions", str(bundled_library), "--reward-model", HC, "--out", str(hc_data),
                 "--frame-stride", "2", "--quiet"]) == 2
    _one_line_error(capsys, "other settings", "frame_stride 4 -> 2")


def test_a_projection_learns_on_held_out_clips_and_fine_tunes(hc_data, tmp_path, capsys):
    out = tmp_path / "proj"
    assert main(["finetune-projection", str(hc_data), "--out", str(out), "--max-updates", "60", "--val-share", "0.34",
                 "--prompts", "none", *FAST]) == 0
    printed = capsys.readouterr().out
    assert "held-out:" in printed and "top-1" in printed and "mean baseline:" in printed
    rep = json.loads((out / "heldout.json").read_text())
    assert len(rep["heldout_groups"]) == 4 and rep["damaged_chunks"] == 0  # a third of the 13 bundled clips
    assert rep["heldout"]["mse"] < 0.5 * rep["initial"]["mse"] and rep["heldout"]["cosine"] > rep["initial"]["cosine"]
    assert rep["heldout"]["records"] > 0 and 0 <= rep["heldout"]["top1"] <= 1
    meta = json.loads((out / "checkpoints" / "latest.json").read_text())
    assert meta["schema"] == "anyskill.projection_checkpoint/1" and meta["arch"]["input"] == "camera"
    assert meta["arch"]["in_dim"] == 137 and meta["arch"]["out_dim"] == 256 and meta["scorer"]["name"] == HC
    assert meta["heldout"]["mse"] == rep["heldout"]["mse"]
    rows = [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [10, 20, 30, 40, 50, 60] and "heldout/mse" in rows[1]
    assert (out / "learning_curves.png").is_file() and (out / "config.json").is_file()
    # Fine-tuning continues that network on (here: the same) data; it keeps its input and layers.
    tuned = tmp_path / "tuned"
    assert main(["finetune-projection", str(hc_data), "--out", str(tuned), "--init", str(out), "--max-updates", "10",
                 "--val-share", "0.34", "--prompts", "none", *FAST]) == 0
    rep2 = json.loads((tuned / "heldout.json").read_text())
    assert rep2["initial"]["mse"] == pytest.approx(rep["heldout"]["mse"], rel=1e-5)  # it starts where that ended
    assert json.loads((tuned / "checkpoints" / "latest.json").read_text())["init"] == str(out)
    assert main(["finetune-projection", str(hc_data), "--out", str(tmp_path / "x"), "--init", str(out), "--arch",
                 "paper", *FAST]) == 2
    _one_line_error(capsys, "--arch paper", "has arch camera")
    assert not (tmp_path / "x").exists()


def test_the_published_input_trains_too(hc_data, tmp_path):
    out = tmp_path / "paper"
    assert main(["finetune-projection", str(hc_data), "--out", str(out), "--arch", "paper", "--max-updates", "20",
                 "--prompts", "none", *FAST]) == 0
    meta = json.loads((out / "checkpoints" / "latest.json").read_text())
    assert meta["arch"] == {"input": "paper", "in_dim": 45, "hidden": [512], "out_dim": 256}


def test_a_damaged_chunk_is_skipped_said_and_counted(hc_data, tmp_path, capsys):
    from mcap.reader import make_reader

    data = tmp_path / "damaged"
    shutil.copytree(hc_data, data)
    shard = data / "shards" / "shard-00001.mcap"
    with open(shard, "rb") as fh:
        c = make_reader(fh).get_summary().chunk_indexes[1]
    raw = bytearray(shard.read_bytes())
    for k in range(c.chunk_start_offset + 100, c.chunk_start_offset + 140):
        raw[k] ^= 0xFF
    shard.write_bytes(bytes(raw))
    out = tmp_path / "proj"
    assert main(["finetune-projection", str(data), "--out", str(out), "--max-updates", "20", "--prompts", "none",
                 *FAST]) == 0
    cap = capsys.readouterr()
    warnings = [x for x in cap.err.splitlines() if "warning" in x]
    assert len(warnings) == 1 and str(shard) in warnings[0] and "chunk 2 is damaged" in warnings[0], cap.err
    assert "1 MCAP chunk(s) skipped in" in cap.out
    assert json.loads((out / "heldout.json").read_text())["damaged_chunks"] == 1


def test_data_of_another_scorer_is_refused_naming_the_file(hc_data, rnd_data, rnd_projection, tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["finetune-projection", str(hc_data), str(rnd_data), "--out", str(out), *FAST]) == 2
    _one_line_error(capsys, str(rnd_data / "dataset.json"), f"recorded with the scorer {RANDOM}", f"asks for {HC}")
    assert main(["finetune-projection", str(hc_data), "--init", str(rnd_projection), "--out", str(out), *FAST]) == 2
    _one_line_error(capsys, str(hc_data / "dataset.json"), f"--init {rnd_projection} asks for {RANDOM}")
    assert main(["finetune-projection", str(hc_data), "--reward-model", RANDOM, "--out", str(out), *FAST]) == 2
    _one_line_error(capsys, "--reward-model asks for", RANDOM)
    assert main(["finetune-projection", "--out", str(out), *FAST]) == 2
    _one_line_error(capsys, "give DATA...")
    assert not out.exists()


def test_llc_rollouts_are_groups_of_their_own(rnd_data, rnd_projection):
    from anyskill_cli.projection import dataset as D

    ds = D.open_dataset(rnd_data)
    assert ds.groups["llc/000"] == ds.groups["llc/001"] == 2 * 3  # steps 0, 4, 8; two renders each
    rep = json.loads((rnd_projection / "heldout.json").read_text())
    assert -1.0 <= rep["heldout"]["sim_corr"] <= 1.0  # the prompt set's texts through the scorer's text tower


def test_an_exported_projection_predicts_as_its_run_without_training_state(rnd_projection, tmp_path, capsys):
    import numpy as np
    import torch

    from anyskill_cli.projection.scorer import load_projection

    out = tmp_path / "exported"
    assert main(["finetune-projection", "--resume", str(rnd_projection), "--export", str(out)]) == 0
    assert f"projection:{out}" in capsys.readouterr().out
    assert "optimizer" not in torch.load(out / "latest.pt", weights_only=True)
    assert (out / "latest.pt").stat().st_size < (rnd_projection / "checkpoints" / "latest.pt").stat().st_size
    card = (out / "README.md").read_text()
    assert RANDOM in card and "Trained with:" in card
    data = json.loads((out / "latest.json").read_text())["data"]["paths"]
    assert data and all("/" not in p for p in data)  # the data folders by name, no path of this machine
    assert str(tmp_path.parent) not in (out / "latest.json").read_text()  # nor in the config (data, --out)
    q = np.zeros((3, 35))
    q[:, 2], q[:, 3] = 0.9, 1.0
    a, b = load_projection(str(rnd_projection)), load_projection(str(out))
    assert torch.equal(a.encode_states(q, np.array([3.0, 0.0, 1.0])), b.encode_states(q, np.array([3.0, 0.0, 1.0])))
    assert main(["finetune-projection", "--resume", str(tmp_path / "none"), "--export", str(tmp_path / "x")]) == 2
    _one_line_error(capsys, "checkpoint not found")


def test_the_shipped_projection_is_for_the_shipped_reward_model():
    from anyskill_cli.projection.scorer import load_projection

    s = load_projection("default")  # refused if humanoid-clip:default changed since it was trained
    assert s.base.name == HC and s.name == "projection:default" and s.feature_dim == s.base.feature_dim
    assert s.meta["scorer"]["image_version"] == s.base.image_version


def test_a_projection_outlives_a_text_only_retraining_of_its_scorer(tmp_path):
    """Image features depend on the image tower alone: a humanoid-clip whose text projection was
    retrained keeps its image_version, and projections of it still load; another image tower not."""
    import torch

    from anyskill_cli.projection.scorer import DEFAULT_DIR, load_projection
    from anyskill_cli.reward.base import load_scorer
    from anyskill_cli.reward.humanoid_clip.scorer import DEFAULT_DIR as HC_DIR

    def variant(name, key):
        d = tmp_path / name
        shutil.copytree(HC_DIR, d)
        state = torch.load(d / "model.pt", weights_only=True)
        state[key] = state[key] * 0.5
        torch.save(state, d / "model.pt")
        proj = tmp_path / f"proj_{name}"
        shutil.copytree(DEFAULT_DIR, proj)
        meta = json.loads((proj / "latest.json").read_text())
        meta["scorer"]["name"] = f"humanoid-clip:{d}"
        (proj / "latest.json").write_text(json.dumps(meta))
        return load_scorer(f"humanoid-clip:{d}"), proj

    base = load_scorer(HC)
    text, proj_text = variant("text", "text_proj.weight")
    assert text.version != base.version and text.image_version == base.image_version
    assert load_projection(str(proj_text)).base.name == text.name
    image, proj_image = variant("image", "image.head.weight")
    assert image.image_version != base.image_version
    with pytest.raises(AnyskillError, match="image tower"):
        load_projection(str(proj_image))


def test_train_hlc_with_a_projection_renders_nothing_and_reports_drift(llc_run, rnd_projection, tmp_path, capsys):
    def hlc(out, *extra):
        return main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", f"projection:{rnd_projection}",
                     "--config", HLC_TINY, "--out", str(out), *extra])

    assert hlc(tmp_path / "plain") == 0
    assert "from states, no rendering" in capsys.readouterr().out
    rows = [json.loads(x) for x in (tmp_path / "plain" / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2] and rows[-1]["time/render_s"] == 0.0 and rows[-1]["time/project_s"] > 0
    assert not any(k.startswith("drift/") for k in rows[-1])
    meta = json.loads((tmp_path / "plain" / "checkpoints" / "latest.json").read_text())
    assert meta["reward_model"]["name"] == f"projection:{rnd_projection}" and meta["reward_model"]["is_random"]
    assert hlc(tmp_path / "drift", "--set", "projection_drift_every=2") == 0
    last = [json.loads(x) for x in (tmp_path / "drift" / "metrics.jsonl").read_text().splitlines()][-1]
    assert last["time/render_s"] > 0 and last["drift/frames"] > 0
    assert -1.0 <= last["drift/sim_pred"] <= 1.0 and -1.0 <= last["drift/sim_true"] <= 1.0
    assert last["drift/sim_gap"] == pytest.approx(last["drift/sim_pred"] - last["drift/sim_true"], abs=1e-5)


def test_a_projection_used_with_another_scorer_camera_or_size_is_refused(llc_run, rnd_projection, tmp_path, capsys):
    out = tmp_path / "never"

    def hlc(proj, *extra):
        return main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", f"projection:{proj}",
                     "--config", HLC_TINY, "--out", str(out), *extra])

    assert hlc(rnd_projection, "--set", "image_size=96") == 2
    _one_line_error(capsys, str(rnd_projection / "checkpoints" / "latest.json"), "64 px", "image_size 96")
    other = tmp_path / "other"
    shutil.copytree(rnd_projection, other)
    js = other / "checkpoints" / "latest.json"
    meta = json.loads(js.read_text())
    js.write_text(json.dumps(dict(meta, camera=dict(meta["camera"], eye=[4.0, 0.0, 1.5]))))
    assert hlc(other) == 2
    _one_line_error(capsys, str(js), "eye [4.0, 0.0, 1.5]", "train-hlc renders with eye [3.0, 0.0, 1.0]")
    js.write_text(json.dumps(dict(meta, scorer=dict(meta["scorer"], version="another-seed", image_version="another-seed"))))
    assert hlc(other) == 2
    _one_line_error(capsys, str(js), f"trained for {RANDOM} version another-seed (image tower another-seed)",
                    "is version random-seed0 (image tower random-seed0) here")
    assert hlc(tmp_path / "nowhere") == 2
    _one_line_error(capsys, "projection:", "finetune-projection")
    assert not out.exists()


def test_resume_continues_bit_for_bit(hc_data, tmp_path):
    import torch

    common = ["--prompts", "none", "--shuffle-buffer", "50", *FAST]
    assert main(["finetune-projection", str(hc_data), "--out", str(tmp_path / "full"), "--max-updates", "24", *common]) == 0
    assert main(["finetune-projection", str(hc_data), "--out", str(tmp_path / "half"), "--max-updates", "9", *common]) == 0
    assert main(["finetune-projection", "--resume", str(tmp_path / "half"), "--set", "max_updates=24", "--quiet"]) == 0
    a = torch.load(tmp_path / "full" / "checkpoints" / "latest.pt", weights_only=True)
    b = torch.load(tmp_path / "half" / "checkpoints" / "latest.pt", weights_only=True)
    for k, v in a["networks"]["projection"].items():
        assert torch.equal(v, b["networks"]["projection"][k]), k
    assert a["counters"]["epoch_records"] == b["counters"]["epoch_records"] and a["counters"]["steps"] == 24 * 32
    # The layers a checkpoint holds cannot change on resume: a one-line error (exit 2).
    assert main(["finetune-projection", "--resume", str(tmp_path / "half"), "--set", "hidden=[8]", "--quiet"]) == 2


def test_train_hlc_records_states_that_finetune_projection_reads(llc_run, rnd_data, rnd_projection, hc_data, tmp_path,
                                                               capsys):
    from anyskill_cli.projection import dataset as D

    states = tmp_path / "states"
    assert main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", RANDOM, "--config", HLC_TINY,
                 "--out", str(tmp_path / "hlc"), "--record-states", str(states)]) == 0
    assert f"24 records in {states}" in capsys.readouterr().out  # 4 envs x 3 high-level steps x 2 updates
    ds = D.open_dataset(states)
    recs = list(D.iter_records(ds.shards, D.DamageLog()))
    assert len(recs) == 24 and {r.text_id for r in recs} == {0} and {r.source for r in recs} == {"train-hlc"}
    assert sorted(ds.groups.values()) == [2] * 4 + [4] * 4  # episodes of 4 high-level steps: 4 + 2 per env
    assert {r.frame for r in recs} == {5, 10, 15, 20}  # the control step each frame was rendered after
    assert json.loads((states / "dataset.json").read_text())["texts"] == [TEXT]
    out = tmp_path / "proj"
    assert main(["finetune-projection", str(rnd_data), str(states), "--out", str(out), "--max-updates", "5", *FAST]) == 0
    assert json.loads((out / "heldout.json").read_text())["train_records"] > 24
    assert main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", RANDOM, "--config", HLC_TINY,
                 "--out", str(tmp_path / "never"), "--record-states", str(hc_data)]) == 2
    _one_line_error(capsys, f"--record-states {hc_data}: holds states scored by {HC}")
    assert main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", f"projection:{rnd_projection}",
                 "--config", HLC_TINY, "--out", str(tmp_path / "never"), "--record-states", str(tmp_path / "s2")]) == 2
    _one_line_error(capsys, "renders none")
    assert not (tmp_path / "never").exists() and not (tmp_path / "s2").exists()
