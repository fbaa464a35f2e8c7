"""State-projection datasets: (state, image feature) records in chunked, compressed MCAP shards.

A dataset folder (made by `anyskill collect-states`, or by `train-hlc --record-states`, `projection.recorder`):

    DATA/dataset.json             manifest: schema, the scorer (name, version, feature and image size),
                                  the camera, the settings it was made with, and the finished shards
                                  with their record count and groups
    DATA/shards/shard-00000.mcap  one MCAP file per shard (written to a .partial name, renamed when complete)

Each shard (profile "anyskill.projection", zstd-compressed chunks of about `chunk_bytes`) holds:

    metadata "anyskill.projection"  every value JSON-encoded: {schema, scorer, scorer_version, feature_dim, image_size, camera
                                     (JSON: kind, base eye, fovy, jitter), source, run_id, texts (JSON
                                     list, what text_id counts in), shard}
    channel 1 "/state"    json messages, schema "anyskill.projection.State" (STATE_SCHEMA below):
                          index, group (the unit of the train/validation split: a clip, or one
                          rollout of a run), source, frame, text_id (-1: none), eye (3) and fovy
                          of the camera it was rendered with, qpos (35), perturbation
    channel 2 "/feature"  the scorer's unit image feature of that rendered frame: feature_dim
                          float32 little-endian (message encoding "anyskill.f32le", no schema)
    metadata "anyskill.projection.groups"  {group: records} of the shard, written when it closes

Both messages of a record carry the record's index as sequence number and log time, "/state"
first, so a streaming reader pairs them without seeking. The channel ids are fixed (1 and 2): a
chunk that survives can be read when the chunk that defined the channels did not. A damaged
chunk (CRC mismatch, undecodable data) is skipped, said once on stderr and counted
(`DamageLog`); a shard cut short is read up to the damage, said and counted the same way.
"""

from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.mcap_shard import AtomicShard
from anyskill_cli.reward.base import same_image_features

SCHEMA = "anyskill.projection.states/1"
PROFILE = "anyskill.projection"
GROUPS_META = "anyskill.projection.groups"
MANIFEST = "dataset.json"
STATE_TOPIC, FEATURE_TOPIC = "/state", "/feature"
CHANNEL_IDS = {1: STATE_TOPIC, 2: FEATURE_TOPIC}
STATE_SCHEMA = {
    "title": "anyskill.projection.State",
    "type": "object",
    "properties": {
        "index": {"type": "integer", "description": "record number within the dataset"},
        "group": {"type": "string", "description": "split unit: LIBRARY/CLIP, llc/ROLLOUT or RUN/epEPISODE"},
        "source": {"enum": ["motion", "llc", "train-hlc", "eval"]},
        "frame": {"type": "integer", "description": "frame of the clip or control step of the rollout"},
        "text_id": {"type": "integer", "description": "index into the shard's texts; -1: none"},
        "eye": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
        "fovy": {"type": "number"},
        "qpos": {"type": "array", "items": {"type": "number"}, "minItems": 35, "maxItems": 35},
        "perturbation": {"type": "object", "description": "yaw_deg, eye_offset, latent: what was varied"},
    },
    "required": ["index", "group", "eye", "qpos"],
}


@dataclass
class Record:
    """One state and the image feature of its rendered frame."""

    index: int
    group: str
    qpos: np.ndarray  # (35,) float64
    eye: np.ndarray  # (3,) float64
    feature: np.ndarray  # (D,) float32, unit norm
    source: str = "motion"
    frame: int = 0
    text_id: int = -1
    fovy: float = 45.0
    perturbation: dict = field(default_factory=dict)


def shard_name(k: int) -> str:
    return f"shards/shard-{k:05d}.mcap"


class ShardWriter(AtomicShard):
    """Write one shard atomically: `with ShardWriter(path, meta, chunk_bytes) as w: w.add(record)`;
    the file appears under its name only when closed without an error."""

    def __init__(self, path: Path, meta: dict[str, Any], chunk_bytes: int = 1 << 20):
        super().__init__(path, PROFILE, chunk_bytes)
        self._w = self.writer
        schema = self._w.register_schema("anyskill.projection.State", "jsonschema", json.dumps(STATE_SCHEMA).encode())
        ids = (self._w.register_channel(STATE_TOPIC, "json", schema), self._w.register_channel(FEATURE_TOPIC, "anyskill.f32le", 0))
        assert ids == (1, 2), ids  # the documented fixed ids
        self._w.add_metadata(PROFILE, {k: json.dumps(v) for k, v in meta.items()})  # every value JSON
        self.groups: dict[str, int] = {}
        self.count = 0

    def add(self, r: Record) -> None:
        head = {"index": int(r.index), "group": r.group, "source": r.source, "frame": int(r.frame),
                "text_id": int(r.text_id), "eye": [round(float(x), 5) for x in r.eye], "fovy": float(r.fovy),
                "qpos": [round(float(x), 6) for x in r.qpos], "perturbation": r.perturbation}
        t = int(r.index)
        self._w.add_message(1, log_time=t, publish_time=t, sequence=t, data=json.dumps(head).encode())
        self._w.add_message(2, log_time=t, publish_time=t, sequence=t,
                            data=np.ascontiguousarray(r.feature, dtype="<f4").tobytes())
        self.groups[r.group] = self.groups.get(r.group, 0) + 1
        self.count += 1

    def before_finish(self) -> None:
        self._w.add_metadata(GROUPS_META, {g: str(n) for g, n in self.groups.items()})


class DamageLog:
    """Damaged chunks met while reading: each is said once (one line naming the file) and counted."""

    def __init__(self, stream: Any = None):
        self.stream = stream
        self.seen: dict[tuple[str, int], str] = {}

    def report(self, path: Path, chunk: int, why: str) -> None:
        key = (str(path), chunk)
        if key in self.seen:
            return
        self.seen[key] = why
        print(f"anyskill: warning: {path}: {why} ({len(self.seen)} damaged so far)",
              file=self.stream or sys.stderr)

    @property
    def count(self) -> int:
        return len(self.seen)

    def files(self) -> list[str]:
        return sorted({p for p, _ in self.seen})


def _meta_value(v: str) -> Any:
    try:
        return json.loads(v)
    except (json.JSONDecodeError, TypeError):  # written by another tool: keep the text
        return v


def read_shard(path: str | Path, damage: DamageLog | None = None, with_features: bool = True) -> Iterator[Any]:
    """Stream a shard: its metadata dict first, then its `Record`s in order. Damaged chunks are
    skipped and reported to `damage`; a file that is not a projection shard is one InputFileError."""
    from mcap import records as R
    from mcap.stream_reader import StreamReader, breakup_chunk

    path = Path(path)
    damage = damage if damage is not None else DamageLog()
    if not path.is_file():
        raise InputFileError(path, "dataset shard missing; collect the data again with `anyskill collect-states`")
    topics = dict(CHANNEL_IDS)
    meta: dict[str, Any] | None = None
    head: dict | None = None
    chunk_no = 0

    def decode(rec) -> tuple[str, Any]:
        """(what, payload) of a record; raises on undecodable data (a damaged chunk's)."""
        if isinstance(rec, R.Channel):
            topics[rec.id] = rec.topic
        elif isinstance(rec, R.Metadata) and rec.name == PROFILE:
            return "meta", {k: _meta_value(v) for k, v in rec.metadata.items()}
        elif isinstance(rec, R.Message):
            topic = topics.get(rec.channel_id)
            if topic == STATE_TOPIC:
                return "state", json.loads(rec.data)
            if topic == FEATURE_TOPIC:
                feat = np.frombuffer(rec.data, dtype="<f4").astype(np.float32) if with_features else np.zeros(0, np.float32)
                return "feature", (rec.sequence, feat)
        return "", None

    def apply(what: str, x: Any) -> Iterator[Any]:
        nonlocal meta, head
        if what == "meta":
            meta = x
            if meta.get("schema") != SCHEMA:
                raise InputFileError(path, f"dataset schema {meta.get('schema')!r} is not {SCHEMA!r}; collect the data "
                                           "again with this version (`anyskill collect-states`)")
            yield meta
        elif what and meta is None:
            raise InputFileError(path, f"not a state-projection shard (no {PROFILE} metadata before its records); "
                                       "pass folders made by `anyskill collect-states`")
        elif what == "state":
            head = x
        elif what == "feature" and head is not None and head["index"] == x[0]:
            yield Record(index=head["index"], group=head["group"], qpos=np.asarray(head["qpos"], np.float64),
                         eye=np.asarray(head["eye"], np.float64), feature=x[1], source=head.get("source", ""),
                         frame=int(head.get("frame", 0)), text_id=int(head.get("text_id", -1)),
                         fovy=float(head.get("fovy", 45.0)), perturbation=head.get("perturbation", {}))
            head = None

    ended = False
    with open(path, "rb") as fh:
        stream = StreamReader(fh, emit_chunks=True).records
        while True:
            try:
                rec = next(stream)
            except StopIteration:
                break
            except Exception as exc:  # framing broken: a cut or overwritten record header
                if meta is None:
                    raise InputFileError(path, f"damaged or truncated MCAP shard ({type(exc).__name__}: {exc}); "
                                               "collect the data again with `anyskill collect-states`") from None
                damage.report(path, chunk_no + 1, f"damaged or cut short after chunk {chunk_no} "
                                                  f"({type(exc).__name__}); read what came before it")
                return
            if isinstance(rec, R.Chunk):
                chunk_no += 1
                try:
                    events = [decode(r) for r in breakup_chunk(rec, validate_crc=True)]
                except Exception as exc:  # CRC mismatch, zstd or JSON errors of a damaged chunk
                    head = None
                    damage.report(path, chunk_no, f"chunk {chunk_no} is damaged ({type(exc).__name__}); skipped it")
                    continue
                for what, x in events:
                    yield from apply(what, x)
            elif isinstance(rec, R.Footer):
                ended = True
            else:
                try:
                    event = decode(rec)
                except Exception as exc:
                    raise InputFileError(path, f"damaged shard metadata ({type(exc).__name__}); collect the data "
                                               "again with `anyskill collect-states`") from None
                yield from apply(*event)
    if meta is None:
        raise InputFileError(path, f"not a state-projection shard (no {PROFILE} metadata); pass folders made by "
                                   "`anyskill collect-states`")
    if not ended:
        damage.report(path, chunk_no + 1, f"cut short after chunk {chunk_no} (no footer); read what came before it")


def shard_meta(path: str | Path) -> dict[str, Any]:
    """The metadata of a shard (read from its start)."""
    it = read_shard(path, with_features=False)
    try:
        return next(it)
    finally:
        it.close()


def shard_groups(path: str | Path, damage: DamageLog | None = None) -> dict[str, int]:
    """{group: records} of a shard: from its summary when intact, else by reading it."""
    from mcap.reader import make_reader

    try:
        with open(path, "rb") as fh:
            for m in make_reader(fh).iter_metadata():
                if m.name == GROUPS_META:
                    return {g: int(n) for g, n in m.metadata.items()}
    except Exception:  # no usable summary: count by reading what is readable
        pass
    out: dict[str, int] = {}
    it = read_shard(path, damage, with_features=False)
    next(it)
    for r in it:
        out[r.group] = out.get(r.group, 0) + 1
    return out


# ------------------------------------------------------------------ datasets


@dataclass
class Dataset:
    """One DATA argument: a dataset folder or a single shard, with what it was recorded with."""

    path: Path  # the folder (or the shard)
    where: Path  # the file that says what it was recorded with (dataset.json or the shard)
    scorer: dict[str, Any]  # name, version, feature_dim, image_size
    camera: dict[str, Any]  # kind, eye, fovy, jitter
    shards: list[Path]
    groups: dict[str, int]  # records per group, over all shards


def _scorer_of(meta: dict[str, Any]) -> dict[str, Any]:
    return {"name": meta.get("scorer"), "version": meta.get("scorer_version"), "feature_dim": int(meta.get("feature_dim", 0)),
            "image_size": int(meta.get("image_size", 0))}


def read_manifest(data: str | Path) -> dict[str, Any]:
    d = Path(data)
    p = d / MANIFEST
    if not p.is_file():
        raise AnyskillError(f"{d}: no {MANIFEST} here; collect states with `anyskill collect-states --motions DIR "
                            f"--out {d}` (or pass .mcap shards)")
    try:
        man = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise InputFileError(p, f"not valid JSON ({exc}); collect the data again with `anyskill collect-states`") from None
    if man.get("schema") != SCHEMA:
        raise InputFileError(p, f"dataset schema {man.get('schema')!r} is not {SCHEMA!r}; collect the data again with "
                                "this version (`anyskill collect-states`)")
    return man


def write_manifest(data: Path, man: dict[str, Any]) -> None:
    tmp = data / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(man, indent=1) + "\n")
    os.replace(tmp, data / MANIFEST)


def open_dataset(path: str | Path, damage: DamageLog | None = None) -> Dataset:
    """A dataset folder (its manifest) or one .mcap shard (its metadata); one line when it is neither."""
    p = Path(path)
    if p.is_file():
        meta = shard_meta(p)
        return Dataset(p, p, _scorer_of(meta), meta.get("camera", {}), [p], shard_groups(p, damage))
    if not p.is_dir():
        raise AnyskillError(f"{p}: no such dataset folder or shard; pass folders made by `anyskill collect-states`")
    man = read_manifest(p)
    if not man.get("shards"):
        raise AnyskillError(f"{p}: the dataset has no finished shard yet; run `anyskill collect-states --out {p}` again")
    groups: dict[str, int] = {}
    for s in man["shards"]:
        for g, n in s.get("groups", {}).items():
            groups[g] = groups.get(g, 0) + int(n)
    return Dataset(p, p / MANIFEST, dict(man["scorer"]), dict(man["camera"]), [p / s["file"] for s in man["shards"]], groups)


def camera_key(camera: dict[str, Any]) -> tuple:
    """What must agree between a projection and its data: the camera kind, base eye and field of view
    (the jitter may differ: the projection reads each record's own eye)."""
    return (camera.get("kind"), tuple(round(float(x), 3) for x in camera.get("eye", ())), round(float(camera.get("fovy", 0)), 3))


def check_compatible(datasets: list[Dataset], scorer: dict[str, Any] | None = None, camera: dict[str, Any] | None = None,
                     wanted_by: str = "") -> tuple[dict[str, Any], dict[str, Any]]:
    """The one scorer and camera all `datasets` share (and `scorer` / `camera` ask for, when given),
    as the data recorded them (a projection fine-tuned on newer data names the scorer that made it);
    a one-line error naming the file and the mismatch otherwise."""
    want_s = scorer or datasets[0].scorer
    want_c = camera or datasets[0].camera
    by = wanted_by or f"{datasets[0].where}"
    for d in datasets:
        if d.scorer.get("name") != want_s.get("name") or not same_image_features(d.scorer, want_s):
            raise InputFileError(d.where, f"recorded with the scorer {d.scorer.get('name')} (version {d.scorer.get('version')}), "
                                          f"but {by} asks for {want_s.get('name')} (version {want_s.get('version')}); a "
                                          "projection is trained for one scorer: collect the data with that one")
        if camera_key(d.camera) != camera_key(want_c) or int(d.scorer.get("image_size", 0)) != int(want_s.get("image_size", 0)):
            raise InputFileError(d.where, f"recorded with the camera {_camera_text(d.camera)} at "
                                          f"{d.scorer.get('image_size')} px, but {by} asks for {_camera_text(want_c)} at "
                                          f"{want_s.get('image_size')} px; collect the data with that camera")
    return dict(datasets[0].scorer), want_c


def _camera_text(c: dict[str, Any]) -> str:
    return f"{c.get('kind')} eye {list(c.get('eye', []))} fovy {c.get('fovy')}"


# ------------------------------------------------------------------ the split and streaming


def split_groups(groups: list[str], val_share: float, seed: int, val_groups: list[str] | None = None) -> set[str]:
    """The held-out groups: `val_groups` when given, else the round(val_share * n) groups ranked first by
    a hash of (seed, group): the same names give the same split whatever their order or the data's
    size (at least one group is held out when there are two or more; none when val_share is 0)."""
    import hashlib

    names = sorted(set(groups))
    if val_groups:
        unknown = sorted(set(val_groups) - set(names))
        if unknown:
            raise AnyskillError(f"val_groups: {', '.join(unknown)} not in the data (groups: {', '.join(names[:8])}"
                                f"{' ...' if len(names) > 8 else ''})")
        return set(val_groups)
    if val_share <= 0 or len(names) < 2:
        return set()
    k = min(len(names) - 1, max(1, int(round(val_share * len(names)))))
    rank = sorted(names, key=lambda g: hashlib.sha256(f"{seed}:{g}".encode()).hexdigest())
    return set(rank[:k])


def iter_records(shards: list[Path], damage: DamageLog, keep=None) -> Iterator[Record]:
    """Every record of `shards` in order (`keep(record) -> bool` filters)."""
    for s in shards:
        it = read_shard(s, damage)
        next(it)
        for r in it:
            if keep is None or keep(r):
                yield r


def shuffled(records: Iterator[Record], buffer: int, rng: np.random.Generator) -> Iterator[Record]:
    """A streaming shuffle: a random record of a `buffer`-record reservoir at a time (memory: `buffer`)."""
    pool: list[Record] = []
    for r in records:
        if len(pool) < buffer:
            pool.append(r)
            continue
        i = int(rng.integers(buffer))
        yield pool[i]
        pool[i] = r
    order = rng.permutation(len(pool))
    for i in order:
        yield pool[i]


@dataclass
class Batch:
    qpos: np.ndarray  # (B, 35)
    eye: np.ndarray  # (B, 3)
    feature: np.ndarray  # (B, D)
    text_id: np.ndarray  # (B,)
    groups: list[str]


def batches(records: Iterator[Record], size: int, drop_last: bool = False) -> Iterator[Batch]:
    buf: list[Record] = []
    for r in records:
        buf.append(r)
        if len(buf) == size:
            yield stack(buf)
            buf = []
    if buf and not drop_last:
        yield stack(buf)


def stack(rs: list[Record]) -> Batch:
    """Records -> one `Batch` of arrays."""
    return Batch(np.stack([r.qpos for r in rs]), np.stack([r.eye for r in rs]), np.stack([r.feature for r in rs]),
                 np.array([r.text_id for r in rs]), [r.group for r in rs])
