"""make-data: the MCAP shards, determinism, resuming, and one-line errors for damaged input."""

import json

import numpy as np
import pytest

from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.reward.humanoid_clip import captioner, dataset
from anyskill_cli.reward.humanoid_clip.make_data import MakeDataConfig, run

from anyskill_cli.reward.humanoid_clip.model import load_before_gl

load_before_gl()  # at collection, before any test of the session creates an EGL context


def small(out, **kw) -> MakeDataConfig:
    base = dict(out=str(out), frames=6, shard_frames=3, clip_share=0.0, bundled=False, image_size=48, progress=False)
    return MakeDataConfig(**{**base, **kw})


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    out = tmp_path_factory.mktemp("rd") / "data"
    return out, run(small(out))


def test_shards_hold_captioned_images_and_the_manifest_lists_them(made):
    out, res = made
    man = json.loads((out / "dataset.json").read_text())
    assert man["schema"] == dataset.SCHEMA and man["captioner_version"] == captioner.CAPTIONER_VERSION
    assert [s["file"] for s in man["shards"]] == ["shards/shard-00000.mcap", "shards/shard-00001.mcap"]
    frames = list(dataset.iter_frames(out))
    assert len(frames) == res.frames == sum(s["frames"] for s in man["shards"]) and len(frames) >= 4
    for f in frames:
        img = f.image()
        assert img.shape == (48, 48, 3) and img.dtype == np.uint8 and img.std() > 3  # not blank
        assert f.captions and f.qpos.shape == (35,) and f.split in ("train", "heldout")
        assert set(f.labels) == set(captioner.FAMILIES)
    meta, _ = dataset.read_shard(out / "shards" / "shard-00000.mcap")
    assert meta["captioner_version"] == captioner.CAPTIONER_VERSION and meta["image_format"] == "jpeg"


def test_mcap_is_chunked_compressed_and_readable_by_the_plain_mcap_reader(made):
    from mcap.reader import make_reader

    out, _ = made
    with open(out / "shards" / "shard-00000.mcap", "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        assert summary.chunk_indexes and all(c.compression == "zstd" for c in summary.chunk_indexes)
        topics = {ch.topic for ch in summary.channels.values()}
        assert topics == {"/frame", "/image"}
        assert summary.schemas[next(iter(summary.schemas))].encoding == "jsonschema"


def test_same_seed_same_data_and_an_interrupted_run_resumes(tmp_path, made):
    out, _ = made
    again = tmp_path / "again"
    run(small(again, frames=3))  # a "run" that stopped after the first shard ...
    first = (again / "shards" / "shard-00000.mcap").stat().st_mtime_ns
    man = json.loads((again / "dataset.json").read_text())
    man["config"]["frames"] = 6  # ... of the 6-frame dataset: rewrite as if it had been interrupted
    (again / "dataset.json").write_text(json.dumps(man))
    res = run(small(again))
    assert res.kept_shards == 1 and res.made_shards == 1
    assert (again / "shards" / "shard-00000.mcap").stat().st_mtime_ns == first  # not rewritten
    a = [(f.index, f.captions, f.image_bytes) for f in dataset.iter_frames(out)]
    b = [(f.index, f.captions, f.image_bytes) for f in dataset.iter_frames(again)]
    assert a == b


def test_rerun_with_other_settings_is_refused(made):
    out, _ = made
    with pytest.raises(AnyskillError, match="other settings.*frames"):
        run(small(out, frames=9))


def test_truncated_and_garbage_shards_are_one_line_errors(tmp_path, made):
    out, _ = made
    data = (out / "shards" / "shard-00000.mcap").read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputFileError, match="cut.mcap: .*truncated.*make-data"):
        list(dataset.iter_frames(cut))
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all" * 10)
    with pytest.raises(InputFileError, match="junk.mcap: damaged or truncated"):
        list(dataset.iter_frames(junk))


def test_data_of_another_captioner_version_is_refused(tmp_path, made):
    import shutil

    out, _ = made
    other = tmp_path / "other"
    shutil.copytree(out, other)
    man = json.loads((other / "dataset.json").read_text())
    man["captioner_version"] = "humanoid-captioner/0"
    (other / "dataset.json").write_text(json.dumps(man))
    with pytest.raises(InputFileError, match="captioned by 'humanoid-captioner/0'.*make-data"):
        list(dataset.iter_frames(other, captioner_version=captioner.CAPTIONER_VERSION))
    with pytest.raises(AnyskillError, match="made by captioner"):
        run(small(other))


def test_clip_frames_carry_their_source_and_category(tmp_path, bundled_library):
    out = tmp_path / "clips"
    run(small(out, frames=8, shard_frames=8, clip_share=1.0, motions=[str(bundled_library)]))
    frames = list(dataset.iter_frames(out))
    assert frames and all("@" in f.source for f in frames)
    walk = [f for f in frames if "/walk@" in f.source]
    others = [f for f in frames if "/walk@" not in f.source]
    # The clip's category is named in half the captions that name a body part too (compose), so
    # not necessarily in each frame's few: across the walk frames, and never elsewhere.
    assert walk and any("walk" in c for f in walk for c in f.captions)
    assert not any("walk" in c for f in others for c in f.captions)


def test_missing_dataset_folder_is_a_one_line_error(tmp_path):
    with pytest.raises(AnyskillError, match="no dataset.json here; make a dataset"):
        list(dataset.iter_frames(tmp_path))
