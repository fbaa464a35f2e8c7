"""The collect-states stage: states of the humanoid and the scorer's image features of their renders,
for training a state projection (docs/method.md section 6), without any policy training.

Every `frame_stride`-th frame of every clip of `--motions` is rendered with the training camera
(the train-hlc camera: 3 m in front of the start, 1 m high, aimed at the pelvis) `variants` times:
the first as recorded, the others turned about the pelvis by a random root yaw and seen from a
jittered eye. With `--llc RUN`, the controller is also rolled out from standing under random unit
latents (one per env, as train-hlc's policy would hand it), and every `llc_stride`-th step is
rendered the same way. The scorer encodes each render; (qpos, eye, feature) records go to MCAP
shards (`projection.dataset`). A clip, or one rollout, is a group: the unit of the train/validation
split. Everything about record i is drawn from a generator seeded by (seed, i), so a rerun with the
same settings keeps the finished shards and makes only the missing ones.
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward.base import DEFAULT_SCORER, same_image_features, scorer_record

# Settings that change what is in the dataset; a rerun must match them to continue it.
CONTENT_KEYS = ("motions", "reward_model", "variants", "yaw_range_deg", "eye_jitter", "frame_stride", "llc", "llc_envs",
                "llc_steps", "llc_stride", "image_size", "shard_records", "seed")


@dataclass
class CollectStatesConfig:
    motions: str = field("", "motion library (from `anyskill retarget`) whose frames are replayed and rendered")
    out: str = field("", "dataset folder to write (dataset.json + shards/*.mcap); rerun to continue it")
    reward_model: str = field(DEFAULT_SCORER, "scorer whose image features are recorded, KIND:SPEC "
                              "(humanoid-clip:default offline; openclip-random:MODEL for tests)")
    clip_weights: str = field("", "OpenCLIP weights file for --reward-model openclip:...")
    variants: int = field(3, "renders per frame: the first as recorded, the others with a random root yaw and eye")
    yaw_range_deg: float = field(180.0, "perturbed renders: root yaw uniform in +-this (degrees), turned about the pelvis")
    eye_jitter: list[float] = field([0.6, 0.6, 0.3], "perturbed renders: std (m) of the camera eye's offset in x, y, z")
    frame_stride: int = field(1, "replay every this many frames of each clip (1: every frame)")
    llc: str = field("", "train-llc run: also roll its controller out under random latents (empty: no rollouts)")
    llc_envs: int = field(8, "rollouts (one random latent each)")
    llc_steps: int = field(150, "control steps per rollout (30 per second)")
    llc_stride: int = field(3, "render every this many control steps of a rollout")
    image_size: int = field(0, "rendered frame side in pixels (0: the scorer's input size)")
    shard_records: int = field(2000, "records per MCAP shard (the unit of resuming)")
    chunk_bytes: int = field(1 << 20, "MCAP chunk size in bytes before compression (a damaged chunk loses this much)")
    batch: int = field(32, "frames rendered and scored per call")
    seed: int = field(0, "random seed (perturbations, latents, rollouts)")
    device: str = field("cpu", "scorer device: cpu | cuda")
    progress: bool = field(True, "show a progress bar")

    def validate(self) -> None:
        if not self.motions:
            raise AnyskillError("collect-states: give --motions DIR, a motion library from `anyskill retarget`")
        if not self.out:
            raise AnyskillError("collect-states: give --out DATA_DIR, the dataset folder to write")
        if self.variants < 1 or self.frame_stride < 1 or self.llc_stride < 1 or self.batch < 1:
            raise AnyskillError("collect-states: variants, frame_stride, llc_stride and batch must be at least 1")
        if self.shard_records < 1 or self.chunk_bytes < 1024:
            raise AnyskillError("collect-states: shard_records must be at least 1 and chunk_bytes at least 1024")
        if len(self.eye_jitter) != 3 or min(self.eye_jitter) < 0:
            raise AnyskillError(f"--eye-jitter {self.eye_jitter}: give three standard deviations >= 0 (x, y, z in m)")
        if self.llc and (self.llc_envs < 1 or self.llc_steps < 1):
            raise AnyskillError("collect-states: llc_envs and llc_steps must be at least 1")


@dataclass
class CollectStatesResult:
    out: Path
    records: int
    made_shards: int
    kept_shards: int
    groups: dict[str, int]
    scorer: str

    def summary(self) -> str:
        by_source: dict[str, int] = {}
        for g, n in self.groups.items():
            key = "llc rollouts" if g.startswith("llc/") else "clips"
            by_source[key] = by_source.get(key, 0) + n
        parts = ", ".join(f"{k} {v}" for k, v in by_source.items())
        return (f"collect-states: {self.records} records in {self.out}/ ({self.made_shards} shards made, "
                f"{self.kept_shards} kept from an earlier run); scorer {self.scorer}\n"
                f"  {len(self.groups)} groups (the split unit): {parts}\n"
                f"  train a projection with `anyskill finetune-projection {self.out} --out RUN_DIR`")


@dataclass
class Plan:
    """Every record to make, in index order (M records)."""

    qpos: np.ndarray  # (M, 35) the pose as replayed (before the yaw)
    groups: list[str]
    sources: list[str]
    frames: np.ndarray  # (M,)
    variant: np.ndarray  # (M,) 0: as recorded
    latent: np.ndarray  # (M,) rollout number, -1 for clip frames


def _motion_items(cfg: CollectStatesConfig) -> tuple[list[np.ndarray], list[str], list[str], list[int]]:
    from anyskill_cli.motion.library import MotionLibrary
    from anyskill_cli.render.playback import clip_qpos

    lib = MotionLibrary.load(cfg.motions)
    qs, groups, sources, frames = [], [], [], []
    name = Path(cfg.motions).resolve().name
    for clip, clip_name in zip(lib.clips, lib.names):
        q = clip_qpos(clip)
        for f in range(0, len(q), cfg.frame_stride):
            qs.append(q[f])
            groups.append(f"{name}/{clip_name}")
            sources.append("motion")
            frames.append(f)
    return qs, groups, sources, frames


def llc_rollouts(cfg: CollectStatesConfig) -> np.ndarray:
    """(T, N, 35) qpos of `llc_envs` rollouts from standing (facing the camera) under random unit latents."""
    import torch

    from anyskill_cli.eval.rollout import latent_policy, rollout
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.llc.setup import make_play_env

    try:
        llc = FrozenLLC.load(cfg.llc)
    except AnyskillError as exc:
        raise AnyskillError(f"--llc: {exc}") from None
    g = torch.Generator().manual_seed(cfg.seed)
    z = torch.randn(cfg.llc_envs, llc.latent_dim, generator=g)
    z = z / z.norm(dim=-1, keepdim=True)
    env = make_play_env(llc.config, None, cfg.llc_envs, cfg.llc_steps, cfg.seed, random_heading=False)
    try:
        traj = rollout(env, latent_policy(llc, z), cfg.llc_steps)
    finally:
        env.close()
    return traj.qpos


def make_plan(cfg: CollectStatesConfig) -> Plan:
    qs, groups, sources, frames = _motion_items(cfg)
    latent = [-1] * len(qs)
    if cfg.llc:
        traj = llc_rollouts(cfg)
        for t in range(0, traj.shape[0], cfg.llc_stride):
            for k in range(traj.shape[1]):
                qs.append(traj[t, k])
                groups.append(f"llc/{k:03d}")
                sources.append("llc")
                frames.append(t)
                latent.append(k)
    v = cfg.variants
    rep = lambda xs: [x for x in xs for _ in range(v)]  # noqa: E731 each item v times in a row
    return Plan(np.repeat(np.asarray(qs), v, axis=0), rep(groups), rep(sources), np.repeat(frames, v),
                np.tile(np.arange(v), len(qs)), np.repeat(latent, v))


def perturb(qpos: np.ndarray, variant: int, cfg: CollectStatesConfig, base_eye: np.ndarray,
            rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """(qpos turned about the pelvis by a random yaw, the eye, what was varied); variant 0 is as recorded."""
    from anyskill_cli.geometry.rotations import quat_mul

    if variant == 0:
        return qpos, base_eye.copy(), {}
    yaw = float(np.radians(rng.uniform(-cfg.yaw_range_deg, cfg.yaw_range_deg)))
    offset = rng.normal(0.0, 1.0, 3) * np.asarray(cfg.eye_jitter, dtype=np.float64)
    q = qpos.copy()
    q[3:7] = quat_mul(np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]), qpos[3:7])
    eye = base_eye + offset
    eye[2] = max(eye[2], 0.2)  # above the floor
    return q, eye, {"yaw_deg": round(float(np.degrees(yaw)), 3), "eye_offset": [round(float(x), 4) for x in offset]}


def _content(cfg: CollectStatesConfig) -> dict[str, Any]:
    d = dataclasses.asdict(cfg)
    return {k: d[k] for k in CONTENT_KEYS}


def _load_scorer(cfg: CollectStatesConfig) -> Any:
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.stages.train_hlc import load_reward_model

    return load_reward_model(TrainHLCConfig(reward_model=cfg.reward_model, clip_weights=cfg.clip_weights), cfg.device)


def _check_rerun(out: Path, cfg: CollectStatesConfig, scorer: Any) -> dict[str, Any] | None:
    from anyskill_cli.projection import dataset

    if not (out / dataset.MANIFEST).is_file():
        if out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise AnyskillError(f"--out {out}: exists and is not a state dataset; pass a new folder")
        return None
    man = dataset.read_manifest(out)
    diff = {k: (man["config"].get(k), v) for k, v in _content(cfg).items() if man["config"].get(k) != v}
    if diff:
        said = ", ".join(f"{k} {a!r} -> {b!r}" for k, (a, b) in diff.items())
        raise AnyskillError(f"--out {out}: this dataset was started with other settings ({said}); rerun with the same "
                            "flags to continue it, or use a new --out folder")
    if not same_image_features(man["scorer"], scorer_record(scorer)):
        raise AnyskillError(f"--out {out}: started with {man['scorer']['name']} version {man['scorer']['version']}, and "
                            f"{scorer.name} is version {scorer.version} here; use a new --out folder")
    return man


def run(cfg: CollectStatesConfig) -> CollectStatesResult:
    from anyskill_cli.render.gl import ensure_backend

    cfg.validate()
    ensure_backend()  # before MuJoCo is imported
    from anyskill_cli.progress import Progress
    from anyskill_cli.projection import dataset
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera

    if not Path(cfg.motions, "library.toml").is_file():
        raise AnyskillError(f"--motions {cfg.motions}: not a motion library (no library.toml); make one with "
                            "`anyskill retarget INPUT --out DIR`")
    out = Path(cfg.out)
    scorer = _load_scorer(cfg)
    if scorer.is_random:
        print(f"collect-states: {scorer.name} has RANDOM weights (tests and benchmarks only): its features mean nothing",
              file=sys.stderr)
    man = _check_rerun(out, cfg, scorer)
    size = cfg.image_size or scorer.image_size
    base = Camera.hlc()
    camera = {"kind": "hlc", "eye": list(base.eye), "fovy": base.fovy, "jitter": list(cfg.eye_jitter),
              "yaw_range_deg": cfg.yaw_range_deg}
    scorer_info = scorer_record(scorer, size)
    plan = make_plan(cfg)
    n = len(plan.groups)
    n_shards = (n + cfg.shard_records - 1) // cfg.shard_records
    if man is None:
        out.mkdir(parents=True, exist_ok=True)
        man = {"schema": dataset.SCHEMA, "scorer": scorer_info, "camera": camera, "config": _content(cfg), "shards": []}
        dataset.write_manifest(out, man)
    done = {s["file"] for s in man["shards"] if (out / s["file"]).is_file()}
    man["shards"] = [s for s in man["shards"] if s["file"] in done]
    todo = [k for k in range(n_shards) if dataset.shard_name(k) not in done]
    meta = {"schema": dataset.SCHEMA, "scorer": scorer.name, "scorer_version": scorer.version,
            "feature_dim": int(scorer.feature_dim), "image_size": int(size), "camera": camera, "source": "collect-states",
            "run_id": f"collect-states:{out.resolve().name}", "texts": []}
    base_eye = np.asarray(base.eye, dtype=np.float64)
    renderer = BatchRenderer(size, size) if todo else None
    try:
        total = sum(min(cfg.shard_records, n - k * cfg.shard_records) for k in todo)
        with Progress(total, "collect-states", unit="frame", enabled=None if cfg.progress else False) as bar:
            for k in todo:
                name = dataset.shard_name(k)
                lo, hi = k * cfg.shard_records, min((k + 1) * cfg.shard_records, n)
                with dataset.ShardWriter(out / name, {**meta, "shard": k}, cfg.chunk_bytes) as w:
                    for b in range(lo, hi, cfg.batch):
                        idx = range(b, min(b + cfg.batch, hi))
                        made = [perturb(plan.qpos[i], int(plan.variant[i]), cfg, base_eye, np.random.default_rng([cfg.seed, i]))
                                for i in idx]
                        images = renderer.render(np.stack([m[0] for m in made]), [Camera.lookat(tuple(m[1])) for m in made])
                        feats = scorer.encode_images(images).float().numpy()
                        for j, i in enumerate(idx):
                            pert = dict(made[j][2], **({"latent": int(plan.latent[i])} if plan.latent[i] >= 0 else {}))
                            w.add(dataset.Record(index=i, group=plan.groups[i], qpos=made[j][0], eye=made[j][1],
                                                 feature=feats[j], source=plan.sources[i], frame=int(plan.frames[i]),
                                                 fovy=base.fovy, perturbation=pert))
                        bar.update(len(idx), note=name)
                man["shards"].append({"file": name, "records": w.count, "first_index": lo, "groups": w.groups})
                man["shards"].sort(key=lambda s: s["first_index"])
                dataset.write_manifest(out, man)
    finally:
        if renderer is not None:
            renderer.close()
    man["complete"] = True
    dataset.write_manifest(out, man)
    groups: dict[str, int] = {}
    for s in man["shards"]:
        for g, c in s["groups"].items():
            groups[g] = groups.get(g, 0) + c
    return CollectStatesResult(out, sum(s["records"] for s in man["shards"]), len(todo), n_shards - len(todo), groups,
                               scorer.name)
