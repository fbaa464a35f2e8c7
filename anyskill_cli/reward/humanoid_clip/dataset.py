"""The humanoid-clip frame dataset: captioned renders in chunked, compressed MCAP shards.

A dataset folder (made by `anyskill reward-model make-data`):

    DATA/dataset.json            manifest: schema, captioner version, the make-data config, and the
                                 completed shards with their frame counts
    DATA/shards/shard-00000.mcap one MCAP file per shard (written to a temp name, renamed when complete)

Each shard (profile "anyskill.humanoid_clip", zstd-compressed 1 MiB chunks) holds:

    metadata "anyskill.humanoid_clip"  {schema, captioner_version, image_format, image_size, shard}
    channel "/frame"  json messages, schema "anyskill.humanoid_clip.Frame" (jsonschema, FRAME_SCHEMA
                      below): index, split ("train" | "heldout"), source, labels per caption family,
                      captions (several paraphrases), camera, qpos (35 floats)
    channel "/image"  the frame's image as encoded bytes (message encoding "image/jpeg" or
                      "image/png", no schema), RGB, square
Both messages of a frame carry the frame's index as their sequence number and log time, the
"/frame" message first, so a streaming reader pairs them without seeking.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

import numpy as np

from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.mcap_shard import AtomicShard
from anyskill_cli.reward.humanoid_clip import captioner

SCHEMA = "anyskill.humanoid_clip.frames/1"
PROFILE = "anyskill.humanoid_clip"
MANIFEST = "dataset.json"
FRAME_SCHEMA = {
    "title": "anyskill.humanoid_clip.Frame",
    "type": "object",
    "properties": {
        "index": {"type": "integer", "description": "frame number within the dataset"},
        "split": {"enum": ["train", "heldout"]},
        "source": {"type": "string", "description": "'procedural' or LIBRARY/CLIP@FRAME"},
        "labels": {"type": "object", "description": "caption family -> label or null"},
        "captions": {"type": "array", "items": {"type": "string"}},
        "camera": {"type": "object", "description": "eye (3,), fovy deg"},
        "qpos": {"type": "array", "items": {"type": "number"}, "minItems": 35, "maxItems": 35},
    },
    "required": ["index", "split", "labels", "captions", "qpos"],
}
FIX = "delete it and rerun `anyskill reward-model make-data` with the same --out to make it again"


@dataclass
class Frame:
    index: int
    split: str
    labels: dict
    captions: list[str]
    qpos: np.ndarray
    image_bytes: bytes
    source: str = "procedural"
    camera: dict = field(default_factory=dict)

    def image(self) -> np.ndarray:
        """The decoded RGB image (H, W, 3) uint8."""
        return decode_image(self.image_bytes)


def encode_image(img: np.ndarray, fmt: str) -> bytes:
    import cv2

    bgr = np.ascontiguousarray(img[..., ::-1])
    ok, buf = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, 92]) if fmt == "jpeg" else cv2.imencode(".png", bgr)
    if not ok:
        raise RuntimeError(f"could not encode a frame as {fmt}")
    return buf.tobytes()


def decode_image(data: bytes) -> np.ndarray:
    import cv2

    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    if img is None:
        raise ValueError("undecodable image bytes")
    return img[..., ::-1].copy()


class ShardWriter(AtomicShard):
    """Write one shard atomically: `with ShardWriter(path, meta) as w: w.add(frame)`; the file
    appears under its name only when closed without an error."""

    def __init__(self, path: Path, meta: dict[str, str], image_format: str):
        super().__init__(path, PROFILE)
        self._w = self.writer
        schema = self._w.register_schema("anyskill.humanoid_clip.Frame", "jsonschema", json.dumps(FRAME_SCHEMA).encode())
        self._frame = self._w.register_channel("/frame", "json", schema)
        self._image = self._w.register_channel("/image", f"image/{image_format}", 0)
        self._w.add_metadata(PROFILE, {k: str(v) for k, v in meta.items()})
        self.count = 0

    def add(self, frame: Frame) -> None:
        head = {"index": frame.index, "split": frame.split, "source": frame.source, "labels": frame.labels,
                "captions": frame.captions, "camera": frame.camera, "qpos": [round(float(x), 6) for x in frame.qpos]}
        t = int(frame.index)
        self._w.add_message(self._frame, log_time=t, publish_time=t, sequence=t, data=json.dumps(head).encode())
        self._w.add_message(self._image, log_time=t, publish_time=t, sequence=t, data=frame.image_bytes)
        self.count += 1


def read_shard(path: str | Path) -> tuple[dict[str, str], Iterator[Frame]]:
    """(shard metadata, streaming iterator of its frames); damage is one InputFileError naming the file."""
    path = Path(path)
    frames = _stream(path)
    meta = next(frames)
    return meta, frames  # type: ignore[return-value]


def _stream(path: Path) -> Iterator:
    """Yields the shard's metadata dict first, then its frames, reading records in order."""
    from mcap import records
    from mcap.stream_reader import StreamReader

    if not path.is_file():
        raise InputFileError(path, f"dataset shard missing; {FIX}")
    channels: dict[int, str] = {}
    meta: dict[str, str] | None = None
    head: dict | None = None
    ended = False
    try:
        with open(path, "rb") as fh:
            for rec in StreamReader(fh, validate_crcs=True).records:
                if isinstance(rec, records.Channel):
                    channels[rec.id] = rec.topic
                elif isinstance(rec, records.Metadata) and rec.name == PROFILE:
                    meta = dict(rec.metadata)
                    if meta.get("schema") != SCHEMA:
                        raise InputFileError(path, f"dataset schema {meta.get('schema')!r} is not {SCHEMA!r}; {FIX}")
                    yield meta
                elif isinstance(rec, records.Message):
                    if meta is None:
                        raise InputFileError(path, f"not a humanoid-clip dataset shard (no {PROFILE} metadata); {FIX}")
                    topic = channels.get(rec.channel_id)
                    if topic == "/frame":
                        head = json.loads(rec.data)
                    elif topic == "/image":
                        if head is None or head["index"] != rec.sequence:
                            raise InputFileError(path, f"image {rec.sequence} without its /frame message; {FIX}")
                        yield Frame(index=head["index"], split=head["split"], labels=head["labels"],
                                    captions=list(head["captions"]), qpos=np.asarray(head["qpos"], np.float64),
                                    image_bytes=bytes(rec.data), source=head.get("source", ""), camera=head.get("camera", {}))
                        head = None
                elif isinstance(rec, records.Footer):
                    ended = True
    except InputFileError:
        raise
    except Exception as exc:  # McapError, EndOfFile, and struct/zstd/JSON errors of truncated records
        raise InputFileError(path, f"damaged or truncated MCAP shard ({type(exc).__name__}: {exc}); {FIX}") from None
    if meta is None:
        raise InputFileError(path, f"not a humanoid-clip dataset shard (no {PROFILE} metadata); {FIX}")
    if not ended:
        raise InputFileError(path, f"truncated MCAP shard (no footer); {FIX}")


def read_manifest(data: str | Path, captioner_version: str | None = None, labels_only: bool = False) -> dict:
    """The manifest of a dataset folder, checked against the schema and, if given, the captioner
    (`labels_only`: any captioner version whose rules give the same labels)."""
    d = Path(data)
    p = d / MANIFEST
    if not p.is_file():
        raise AnyskillError(f"{d}: no {MANIFEST} here; make a dataset with `anyskill reward-model make-data --out {d}`")
    try:
        man = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise InputFileError(p, f"not valid JSON ({exc}); rerun `anyskill reward-model make-data --out {d}`") from None
    if man.get("schema") != SCHEMA:
        raise InputFileError(p, f"dataset schema {man.get('schema')!r} is not {SCHEMA!r}; make the data again with this version")
    have = man.get("captioner_version")
    if labels_only and not captioner.same_labels(have):
        raise InputFileError(p, f"labelled by {have!r}, whose rules differ from this toolkit's captioner "
                                f"{captioner.CAPTIONER_VERSION!r}; make the data again with `anyskill reward-model make-data --out NEW_DIR`")
    if captioner_version and not labels_only and have != captioner_version:
        raise InputFileError(p, f"captioned by {man.get('captioner_version')!r}, but this toolkit's captioner is "
                                f"{captioner_version!r}; make the data again with `anyskill reward-model make-data --out NEW_DIR`")
    return man


def write_manifest(data: Path, man: dict) -> None:
    tmp = data / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(man, indent=1) + "\n")
    os.replace(tmp, data / MANIFEST)


def iter_frames(data: str | Path, split: str | None = None, captioner_version: str | None = None,
                labels_only: bool = False) -> Iterator[Frame]:
    """Stream every frame of a dataset folder (or of one shard file), optionally one split only."""
    p = Path(data)
    if p.is_file():
        shards = [p]
    else:
        man = read_manifest(p, captioner_version, labels_only)
        if not man.get("shards"):
            raise AnyskillError(f"{p}: the dataset has no finished shard yet; run `anyskill reward-model make-data --out {p}`")
        shards = [p / s["file"] for s in man["shards"]]
    for s in shards:
        _, frames = read_shard(s)
        for f in frames:
            if split is None or f.split == split:
                yield f
