"""Record (state, image feature) pairs while something else renders and scores: train-hlc --record-states.

    rec = StateRecorder.open(DIR, scorer, camera, texts, "train-hlc", "runs/train_hlc/x", image_size, num_envs=N)
    rec.add_frames(qpos, eye, features, text_ids, frames)  # F frames of N envs: (F*N, 35), (3,), (F*N, D), (N,), (F, N)
    rec.episodes_ended(env_ids)                            # those envs start new episodes: new groups
    rec.close()                                            # finishes the open shard and the manifest

Each episode of each env is a group (`RUN/ep0000012`), the unit of finetune-projection's split:
the frames of one episode are never on both sides of it.
The folder is a dataset in the format of `projection.dataset` (what collect-states writes), so
finetune-projection reads it as it is, alone or beside other datasets of the same scorer and
camera. Shards are written as records arrive (`shard_records` each); reopening a folder of the
same run (a resumed train-hlc) adds shards after the ones there; a folder of another scorer,
camera or run is refused before anything is written.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.errors import AnyskillError
from anyskill_cli.projection import dataset as D
from anyskill_cli.reward.base import same_image_features, scorer_record


class StateRecorder:
    def __init__(self, out: Path, man: dict[str, Any], meta: dict[str, Any], shard_records: int, chunk_bytes: int,
                 num_envs: int):
        self.out, self.man, self.meta = out, man, meta
        self.shard_records, self.chunk_bytes = int(shard_records), int(chunk_bytes)
        self.index = sum(int(s["records"]) for s in man["shards"])
        self.writer: D.ShardWriter | None = None
        self.first = self.index
        start = int(man.get("episodes", 0))  # a resumed run numbers its episodes on
        self.episode = np.arange(num_envs) + start
        self.next_episode = start + num_envs

    @classmethod
    def open(cls, out: str | Path, scorer: Any, camera: dict[str, Any], texts: list[str], source: str, run_id: str,
             image_size: int, num_envs: int, shard_records: int = 2000, chunk_bytes: int = 1 << 20) -> "StateRecorder":
        out = Path(out)
        info = scorer_record(scorer, image_size)
        flag = "--record-states"
        if (out / D.MANIFEST).is_file():
            man = D.read_manifest(out)
            have = (man["scorer"].get("name"), man["scorer"].get("version"), man["scorer"].get("image_size"))
            if have[0] != info["name"] or have[2] != info["image_size"] or not same_image_features(man["scorer"], info):
                raise AnyskillError(f"{flag} {out}: holds states scored by {have[0]} (version {have[1]}, {have[2]} px), "
                                    f"not {info['name']} (version {info['version']}, {image_size} px); pass another folder")
            if D.camera_key(man["camera"]) != D.camera_key(camera):
                raise AnyskillError(f"{flag} {out}: holds states of another camera ({man['camera']}); pass another folder")
            if man.get("config", {}).get("run_id") != run_id:
                raise AnyskillError(f"{flag} {out}: holds the states of {man.get('config', {}).get('run_id')}, not of "
                                    f"this run ({run_id}); pass another folder")
        elif out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise AnyskillError(f"{flag} {out}: exists and is not a state dataset; pass a new folder")
        else:
            out.mkdir(parents=True, exist_ok=True)
            man = {"schema": D.SCHEMA, "scorer": info, "camera": camera, "texts": list(texts),
                   "config": {"source": source, "run_id": run_id}, "shards": []}
            D.write_manifest(out, man)
        meta = {"schema": D.SCHEMA, "scorer": scorer.name, "scorer_version": scorer.version,
                "feature_dim": int(scorer.feature_dim), "image_size": int(image_size), "camera": camera, "source": source,
                "run_id": run_id, "texts": list(texts)}
        return cls(out, man, meta, shard_records, chunk_bytes, num_envs)

    def add_frames(self, qpos: np.ndarray, eye: Any, features: Any, text_ids: np.ndarray, frames: np.ndarray) -> None:
        """F frames of every env: qpos (F*N, 35) frame-major, features (F*N, D), text_ids (N,), frames (F, N)."""
        n = len(self.episode)
        f = len(qpos) // n
        run = self.meta["run_id"]
        groups = [f"{run}/ep{e:07d}" for e in self.episode] * f
        self.add(qpos, eye, features, groups, np.tile(np.asarray(text_ids), f), np.asarray(frames).reshape(-1))

    def episodes_ended(self, envs: np.ndarray) -> None:
        envs = np.asarray(envs, dtype=np.int64)
        self.episode[envs] = self.next_episode + np.arange(len(envs))
        self.next_episode += len(envs)

    def add(self, qpos: np.ndarray, eye: np.ndarray, features: Any, groups: list[str], text_ids: np.ndarray,
            frames: np.ndarray) -> None:
        feats = np.asarray(features, dtype=np.float32)
        eyes = np.broadcast_to(np.asarray(eye, dtype=np.float64), (len(qpos), 3))
        for i in range(len(qpos)):
            if self.writer is None:
                k = len(self.man["shards"])
                self.writer = D.ShardWriter(self.out / D.shard_name(k), {**self.meta, "shard": k}, self.chunk_bytes)
                self.first = self.index
            self.writer.add(D.Record(index=self.index, group=groups[i], qpos=qpos[i], eye=eyes[i], feature=feats[i],
                                     source=self.meta["source"], frame=int(frames[i]), text_id=int(text_ids[i])))
            self.index += 1
            if self.writer.count >= self.shard_records:
                self._finish()

    def _finish(self) -> None:
        w, self.writer = self.writer, None
        if w is None:
            return
        w.__exit__(None, None, None)
        self.man["shards"].append({"file": D.shard_name(len(self.man["shards"])), "records": w.count,
                                   "first_index": self.first, "groups": w.groups})
        self.man["episodes"] = int(self.next_episode)
        D.write_manifest(self.out, self.man)

    def close(self) -> None:
        """Finish the open shard (its records are kept) and the manifest."""
        self._finish()

    @property
    def records(self) -> int:
        return self.index
