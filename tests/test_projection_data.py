"""State-projection data and measures on hand-built records: the MCAP round trip, a damaged chunk
skipped and counted, a shard cut short, the split by group, mismatched datasets, the input
functions and the held-out measures."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.projection import dataset as D
from anyskill_cli.projection.inputs import ARCHS, state_inputs
from anyskill_cli.projection.model import HeldOut, ProjectionNet, projection_loss

META = {"schema": D.SCHEMA, "scorer": "humanoid-clip:default", "scorer_version": "0123456789", "feature_dim": 8,
        "image_size": 64, "camera": {"kind": "hlc", "eye": [3.0, 0.0, 1.0], "fovy": 45.0}, "texts": [], "shard": 0}


def _records(n: int, groups: int = 5, seed: int = 0) -> list[D.Record]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        f = rng.normal(size=8).astype(np.float32)
        q = rng.normal(size=35)
        out.append(D.Record(i, f"lib/clip{i % groups}", q, np.array([3.0, 0.1 * i, 1.0]), f / np.linalg.norm(f),
                            frame=i, perturbation={"yaw_deg": float(i)}))
    return out


def _write(path, records, chunk_bytes=2048, meta=META):
    with D.ShardWriter(path, meta, chunk_bytes) as w:
        for r in records:
            w.add(r)
    return path


def _read(path, damage=None):
    it = D.read_shard(path, damage)
    return next(it), list(it)


def test_round_trip_keeps_every_field_in_chunked_zstd_mcap(tmp_path):
    from mcap.reader import make_reader

    recs = _records(60)
    p = _write(tmp_path / "s.mcap", recs)
    meta, back = _read(p)
    assert meta == META  # values are JSON in the file, decoded back to their types (the version stays a string)
    assert [r.index for r in back] == list(range(60))
    for a, b in zip(recs, back):
        assert a.group == b.group and a.frame == b.frame and a.perturbation == b.perturbation
        np.testing.assert_allclose(a.qpos, b.qpos, atol=1e-6)
        np.testing.assert_array_equal(a.feature, b.feature)  # float32 bytes, exact
        np.testing.assert_allclose(a.eye, b.eye, atol=1e-5)
    assert D.shard_groups(p) == {f"lib/clip{k}": 12 for k in range(5)}
    with open(p, "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert len(summary.chunk_indexes) > 3 and {c.compression for c in summary.chunk_indexes} == {"zstd"}
    assert {c.id: c.topic for c in summary.channels.values()} == D.CHANNEL_IDS
    assert not (tmp_path / "s.mcap.partial").exists()


def test_a_failed_write_leaves_no_shard(tmp_path):
    with pytest.raises(RuntimeError):
        with D.ShardWriter(tmp_path / "s.mcap", META) as w:
            w.add(_records(1)[0])
            raise RuntimeError("stop")
    assert not list(tmp_path.iterdir())


def test_a_damaged_chunk_is_skipped_said_once_and_counted(tmp_path, capsys):
    from mcap.reader import make_reader

    p = _write(tmp_path / "s.mcap", _records(80))
    with open(p, "rb") as fh:
        chunks = make_reader(fh).get_summary().chunk_indexes
    data = bytearray(p.read_bytes())
    c = chunks[2]
    for k in range(c.chunk_start_offset + 120, c.chunk_start_offset + 180):  # inside the compressed records
        data[k] ^= 0x5A
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(data))
    damage = D.DamageLog()
    _, back = _read(bad, damage)
    _, again = _read(bad, damage)  # a second pass (the next epoch) says nothing new
    err = capsys.readouterr().err.strip().splitlines()
    assert damage.count == 1 and damage.files() == [str(bad)]
    assert len(err) == 1 and str(bad) in err[0] and "chunk 3 is damaged" in err[0], err
    full = {r.index for r in _records(80)}
    lost = full - {r.index for r in back}
    assert 0 < len(lost) < 20 and len(again) == len(back)
    assert sorted(lost) == list(range(min(lost), max(lost) + 1))  # one stretch: that chunk's records


def test_a_shard_cut_short_gives_what_came_before_and_a_junk_file_one_line(tmp_path, capsys):
    p = _write(tmp_path / "s.mcap", _records(80))
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(p.read_bytes()[: p.stat().st_size // 2])
    damage = D.DamageLog()
    _, back = _read(cut, damage)
    assert 10 < len(back) < 80 and [r.index for r in back] == list(range(len(back)))
    assert damage.count == 1 and "cut.mcap" in capsys.readouterr().err
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file" * 20)
    with pytest.raises(InputFileError, match="junk.mcap: damaged or truncated MCAP shard.*collect-states"):
        _read(junk)
    with pytest.raises(InputFileError, match="schema 'x/0'"):
        _read(_write(tmp_path / "old.mcap", _records(2), meta={**META, "schema": "x/0"}))


def test_split_is_by_group_never_by_frame(tmp_path):
    p = _write(tmp_path / "s.mcap", _records(100, groups=10))
    groups = list(D.shard_groups(p))
    held = D.split_groups(groups, 0.2, seed=0)
    assert len(held) == 2 and held == D.split_groups(list(reversed(groups)), 0.2, seed=0)
    assert D.split_groups(groups, 0.2, seed=1) != held or len(groups) < 3
    assert D.split_groups(["a"], 0.5, 0) == set() and D.split_groups(["a", "b"], 0.01, 0) != set()
    assert D.split_groups(groups, 0.9, 0, val_groups=["lib/clip3"]) == {"lib/clip3"}
    with pytest.raises(AnyskillError, match="val_groups: lib/nope not in the data"):
        D.split_groups(groups, 0.2, 0, val_groups=["lib/nope"])
    train = list(D.iter_records([p], D.DamageLog(), lambda r: r.group not in held))
    val = list(D.iter_records([p], D.DamageLog(), lambda r: r.group in held))
    assert {r.group for r in train}.isdisjoint({r.group for r in val}) and len(train) + len(val) == 100


def test_streaming_shuffle_is_a_permutation_within_its_buffer():
    recs = _records(50)
    out = list(D.shuffled(iter(recs), 8, np.random.default_rng(0)))
    assert sorted(r.index for r in out) == list(range(50)) and [r.index for r in out] != list(range(50))
    assert all(r.index < k + 8 for k, r in enumerate(out))  # a record leaves at most `buffer` places early


def test_datasets_of_another_scorer_or_camera_are_refused_naming_the_file(tmp_path):
    def folder(name, **changes):
        d = tmp_path / name
        meta = {**META, **changes}
        _write(d / "shards" / "shard-00000.mcap", _records(10), meta=meta)
        man = {"schema": D.SCHEMA, "scorer": {"name": meta["scorer"], "version": meta["scorer_version"],
                                              "feature_dim": 8, "image_size": meta["image_size"]},
               "camera": meta["camera"], "config": {}, "shards": [{"file": "shards/shard-00000.mcap", "records": 10,
                                                                   "groups": {"lib/clip0": 10}}]}
        (d / "dataset.json").write_text(json.dumps(man))
        return D.open_dataset(d)

    a, same = folder("a"), folder("same")
    assert D.check_compatible([a, same])[0]["version"] == "0123456789"
    a.scorer["image_version"] = "tower"  # a fine-tune asks for its init's scorer; a text-only retraining of it
    init = {**a.scorer, "version": "older"}  # has the same image tower, and the data's scorer is what gets recorded
    assert D.check_compatible([a], init)[0]["version"] == "0123456789"
    with pytest.raises(InputFileError, match=r"b/dataset.json: recorded with the scorer humanoid-clip:default "
                                             r"\(version ffff\), but .*a/dataset.json asks for .*version 0123456789"):
        D.check_compatible([a, folder("b", scorer_version="ffff")])
    with pytest.raises(InputFileError, match=r"c/dataset.json: recorded with the camera hlc eye \[3.0, 0.0, 2.0\]"):
        D.check_compatible([a, folder("c", camera={"kind": "hlc", "eye": [3.0, 0.0, 2.0], "fovy": 45.0})])
    with pytest.raises(InputFileError, match="at 112 px, but"):
        D.check_compatible([a, folder("d", image_size=112)])
    (tmp_path / "empty").mkdir()
    with pytest.raises(AnyskillError, match="empty: no dataset.json here; collect states"):
        D.open_dataset(tmp_path / "empty")


def _yaw(a: float) -> np.ndarray:
    return np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])


def _turned(q: np.ndarray, eye: np.ndarray, a: float) -> tuple[np.ndarray, np.ndarray]:
    """The pose and the eye turned together by yaw a about the vertical line through the pelvis."""
    from anyskill_cli.geometry.rotations import quat_mul

    q2 = q.copy()
    q2[3:7] = quat_mul(np.array([np.cos(a / 2), 0, 0, np.sin(a / 2)]), q[3:7])
    pel = q[:3] * np.array([1, 1, 0])
    return q2, pel + _yaw(a) @ (eye - pel)


def test_inputs_see_the_pose_as_the_camera_does():
    rng = np.random.default_rng(0)
    q = np.zeros((4, 35))
    q[:, :3] = [[0.3, -0.2, 0.9], [1.0, 0.5, 0.8], [-0.4, 0.0, 0.5], [0.0, 0.0, 0.9]]
    quat = rng.normal(size=(4, 4))
    q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    q[:, 7:] = rng.uniform(-0.5, 0.5, (4, 28))
    eye = np.array([3.0, 0.0, 1.0])
    for arch, dim in ARCHS.items():
        assert state_inputs(arch, q, eye).shape == (4, dim) and state_inputs(arch, q, eye).dtype == np.float32
    from anyskill_cli.projection.inputs import bodies

    np.testing.assert_allclose(state_inputs("paper", q, eye), bodies(q)[0].reshape(4, -1), atol=1e-6)
    turned = [_turned(q[i], eye, 0.7 * (i + 1)) for i in range(4)]
    q2, eyes2 = np.stack([t[0] for t in turned]), np.stack([t[1] for t in turned])
    for arch in ("camera", "heading"):  # the same picture: the same input
        np.testing.assert_allclose(state_inputs(arch, q2, eyes2), state_inputs(arch, q, eye), atol=1e-5)
    shifted = q.copy()
    shifted[:, :2] += 5.0
    np.testing.assert_allclose(state_inputs("camera", shifted, eye + [5.0, 5.0, 0.0]), state_inputs("camera", q, eye), atol=1e-5)
    assert not np.allclose(state_inputs("paper", q2, eyes2), state_inputs("paper", q, eye))  # the published one cannot tell


def test_heldout_measures_on_hand_built_features():
    g = torch.Generator().manual_seed(0)
    true = torch.nn.functional.normalize(torch.randn(128, 16, generator=g), dim=-1)
    texts = torch.nn.functional.normalize(torch.randn(5, 16, generator=g), dim=-1)
    perfect = HeldOut(texts, retrieval_batch=32)
    perfect.add(true * 2.0, true)  # the scale does not change cosine, retrieval or the similarities
    r = perfect.result()
    assert r["cosine"] == pytest.approx(1.0) and r["top1"] == 1.0 and r["top1_chance"] == 1 / 32
    assert r["sim_corr"] == pytest.approx(1.0) and r["mse"] == pytest.approx(float((true ** 2).mean()))
    const = HeldOut(texts, retrieval_batch=32)
    const.add(true.mean(0, keepdim=True).expand(128, -1), true)
    r = const.result()
    assert r["top1"] <= 2 / 32 and np.isnan(r["sim_corr"]) and r["cosine"] < 0.5
    short = HeldOut(None, retrieval_batch=64)
    short.add(true[:10], true[:10])
    assert short.result()["top1"] == 1.0 and short.result()["top1_chance"] == 0.1 and np.isnan(short.result()["sim_corr"])


def test_network_and_loss():
    net = ProjectionNet({"input": "paper", "in_dim": 45, "hidden": [512], "out_dim": 512})
    assert [m.out_features for m in net.mlp if isinstance(m, torch.nn.Linear)] == [512, 512]  # 45 -> 512 -> 512
    x = torch.randn(4, 45)
    y = torch.nn.functional.normalize(torch.randn(4, 512), dim=-1)
    loss, m = projection_loss(y.clone(), y, cos_weight=1.0)
    assert float(loss) == pytest.approx(0.0, abs=1e-6) and m["train/cosine"] == pytest.approx(1.0)
    loss, m = projection_loss(-y, y, cos_weight=0.5)
    assert float(loss) == pytest.approx(4.0 + 0.5 * 2.0, rel=1e-5)
    assert net(x).shape == (4, 512)
