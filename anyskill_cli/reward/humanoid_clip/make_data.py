"""`anyskill reward-model make-data`: render captioned frames of the humanoid into an MCAP dataset.

Frames come from procedural poses (`poses.sample_pose`) and from motion libraries (the bundled
clips, retargeted on first use, plus any `--motions LIB`). Each frame is rendered once with a
random camera (yaw all round, distance, height), light and floor colour, captioned from its
geometry (`captioner`), and written to the shard its index falls in. Everything about frame i is
drawn from a generator seeded by (seed, i), so a dataset is the same whether it was made in one
run or several: an interrupted run leaves its finished shards, and a rerun with the same --out
makes only the missing ones.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward.humanoid_clip import captioner, dataset, poses

# Settings that change what is in the dataset; a rerun must match them to continue.
CONTENT_KEYS = ("frames", "clip_share", "seed", "image_size", "image_format", "captions_per_frame",
                "heldout_share", "shard_frames", "motions", "bundled")


@dataclass
class MakeDataConfig:
    out: str = field("reward_data", "dataset folder (dataset.json + shards/*.mcap); rerun to continue")
    motions: list[str] = field([], "extra motion libraries (from `anyskill retarget`) to take frames from")
    bundled: bool = field(True, "also take frames from the bundled clips (motions/default, retargeted on first use)")
    frames: int = field(6000, "frames in total")
    clip_share: float = field(0.25, "share of frames taken from motion clips (the rest are procedural poses)")
    seed: int = field(0, "random seed (poses, cameras, lights, captions, splits)")
    image_size: int = field(112, "side of the square renders, pixels")
    image_format: str = field("jpeg", "jpeg or png")
    captions_per_frame: int = field(4, "paraphrases stored with each frame")
    heldout_share: float = field(0.1, "share of frames marked 'heldout' (never used for training)")
    shard_frames: int = field(500, "frames per MCAP shard (the unit of resuming)")
    progress: bool = field(True, "show a progress bar")

    def validate(self) -> None:
        if self.frames < 1:
            raise AnyskillError(f"--frames {self.frames}: must be at least 1")
        if not 0.0 <= self.clip_share <= 1.0 or not 0.0 <= self.heldout_share < 1.0:
            raise AnyskillError("--clip-share and --heldout-share are fractions: use values in [0, 1)")
        if self.image_format not in ("jpeg", "png"):
            raise AnyskillError(f"--image-format {self.image_format}: use jpeg or png")
        if not 32 <= self.image_size <= 512:
            raise AnyskillError(f"--image-size {self.image_size}: use 32 to 512 pixels")
        if self.shard_frames < 1 or self.captions_per_frame < 1:
            raise AnyskillError("--shard-frames and --captions-per-frame must be at least 1")


@dataclass
class MakeDataResult:
    out: Path
    frames: int
    made_shards: int
    kept_shards: int
    label_counts: dict

    def summary(self) -> str:
        lines = [f"{self.frames} captioned frames in {self.out}/ ({self.made_shards} shards made, "
                 f"{self.kept_shards} kept from an earlier run)"]
        for fam, counts in self.label_counts.items():
            top = ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
            lines.append(f"  {fam:6s} {top}")
        return "\n".join(lines)


@dataclass
class ClipSource:
    """The frames of one motion library: qpos rows, where they came from, clip categories."""

    name: str
    qpos: np.ndarray  # (F, 35)
    refs: list[str]
    categories: list[str | None]


def _category(entry: dict) -> str | None:
    for key in ("secondary", "primary"):
        if entry.get(key) in captioner.CATEGORY_PHRASES:
            return entry[key]
    return None


def load_source(directory: str | Path) -> ClipSource:
    from anyskill_cli.motion.library import MotionLibrary
    from anyskill_cli.render.playback import clip_qpos

    lib = MotionLibrary.load(directory)
    rows, refs, cats = [], [], []
    for clip, name, entry in zip(lib.clips, lib.names, lib.entries):
        q = clip_qpos(clip)
        rows.append(q)
        refs += [f"{Path(directory).name}/{name}@{i}" for i in range(len(q))]
        cats += [_category(entry)] * len(q)
    return ClipSource(str(directory), np.concatenate(rows), refs, cats)


def bundled_library(cache: Path) -> Path:
    """The bundled clips as a motion library, retargeted once into `cache`."""
    if (cache / "library.toml").is_file():
        return cache
    from anyskill_cli.paths import data_dir
    from anyskill_cli.stages.retarget import RetargetConfig, run

    src = data_dir("motions") / "default"
    if not src.is_dir():
        raise AnyskillError(f"the bundled clips ({src}) are missing; pass --no-bundled or reinstall anyskill")
    run(RetargetConfig(inputs=[str(src)], out=str(cache), jobs=1), progress=False)
    return cache


def _content(cfg: MakeDataConfig) -> dict:
    d = dataclasses.asdict(cfg)
    return {k: d[k] for k in CONTENT_KEYS}


def plan(cfg: MakeDataConfig, sources: list[ClipSource]) -> list[tuple[int, int]]:
    """For every frame index: (source number or -1 for procedural, row within the source)."""
    rng = np.random.default_rng([cfg.seed, 7])
    total_rows = sum(len(s.qpos) for s in sources)
    n_clip = int(round(cfg.frames * cfg.clip_share)) if total_rows else 0
    items = [(-1, 0)] * (cfg.frames - n_clip)
    if n_clip:
        # Each library gets an equal share; frames within it are drawn uniformly.
        for k in range(n_clip):
            s = k % len(sources)
            items.append((s, int(rng.integers(len(sources[s].qpos)))))
    order = rng.permutation(len(items))
    return [items[i] for i in order]


def randomise_scene(model, rng: np.random.Generator) -> dict:
    """Random light, headlight and floor colour on the renderer's MjModel; returns what was set."""
    light = rng.uniform(0.35, 0.95) * rng.uniform(0.85, 1.0, 3)
    model.light_diffuse[:] = light
    model.vis.headlight.ambient[:] = rng.uniform(0.25, 0.55)
    model.vis.headlight.diffuse[:] = rng.uniform(0.3, 0.7)
    floor = rng.uniform(0.35, 1.0, 3)
    model.mat_rgba[:, :3] = floor
    return {"light": [round(float(x), 3) for x in light], "floor": [round(float(x), 3) for x in floor]}


def random_camera(rng: np.random.Generator, pelvis: np.ndarray):
    """An eye on a circle round the pelvis (any yaw), 2-4.5 m away, 0.3-2 m high, aimed at the pelvis."""
    from anyskill_cli.render.camera import Camera

    yaw = rng.uniform(0, 2 * np.pi)
    dist = rng.uniform(2.0, 4.5)
    eye = (pelvis[0] + dist * np.cos(yaw), pelvis[1] + dist * np.sin(yaw), rng.uniform(0.3, 2.0))
    return Camera.lookat(tuple(float(x) for x in eye), fovy=45.0)


def make_frame(cfg: MakeDataConfig, index: int, item: tuple[int, int], sources: list[ClipSource], renderer) -> dataset.Frame | None:
    """Pose, caption and render frame `index`; None when the captioner finds nothing to say."""
    from anyskill_cli.reward.humanoid_clip.geometry import qpos_bodies

    rng = np.random.default_rng([cfg.seed, index])
    src, row = item
    if src < 0:
        q, ref, cat = poses.sample_pose(rng), "procedural", None
    else:
        s = sources[src]
        q, ref, cat = s.qpos[row].copy(), s.refs[row], s.categories[row]
        q[:2] = 0.0  # the camera is placed relative to the pelvis anyway; keep the floor grid steady
    pos, rot = qpos_bodies(q)
    labels = captioner.label_poses(pos, rot)[0]
    caps = captioner.captions(labels, seed=int(rng.integers(1 << 31)), k=cfg.captions_per_frame, category=cat)
    if not caps:
        return None
    scene = randomise_scene(renderer.model, rng)
    cam = random_camera(rng, pos[0, 0])
    img = renderer.render(q[None], cam)[0]
    split = "heldout" if rng.random() < cfg.heldout_share else "train"
    return dataset.Frame(index=index, split=split, labels=labels.as_dict(), captions=caps, qpos=q,
                         image_bytes=dataset.encode_image(img, cfg.image_format), source=ref,
                         camera={"eye": list(cam.eye), "fovy": cam.fovy, **scene})


def run(cfg: MakeDataConfig) -> MakeDataResult:
    from anyskill_cli.progress import Progress
    from anyskill_cli.render.batch import BatchRenderer

    cfg.validate()
    _load_before_gl()
    out = Path(cfg.out)
    content = _content(cfg)
    man_path = out / dataset.MANIFEST
    if man_path.is_file():
        man = dataset.read_manifest(out)
        if man.get("captioner_version") != captioner.CAPTIONER_VERSION:
            raise AnyskillError(f"--out {out}: made by captioner {man.get('captioner_version')!r}, this is "
                                f"{captioner.CAPTIONER_VERSION!r}; use a new --out folder")
        diff = {k: (man["config"].get(k), v) for k, v in content.items() if man["config"].get(k) != v}
        if diff:
            said = ", ".join(f"{k} {a!r} -> {b!r}" for k, (a, b) in diff.items())
            raise AnyskillError(f"--out {out}: this dataset was started with other settings ({said}); rerun with the "
                                "same flags to continue it, or use a new --out folder")
    else:
        out.mkdir(parents=True, exist_ok=True)
        man = {"schema": dataset.SCHEMA, "captioner_version": captioner.CAPTIONER_VERSION, "config": content, "shards": []}
        dataset.write_manifest(out, man)
    libs = [str(Path(m)) for m in cfg.motions]
    if cfg.bundled and cfg.clip_share > 0:
        libs.insert(0, str(bundled_library(out / "bundled_motions")))
    sources = [load_source(d) for d in libs] if cfg.clip_share > 0 else []
    items = plan(cfg, sources)
    n_shards = (cfg.frames + cfg.shard_frames - 1) // cfg.shard_frames
    done = {s["file"] for s in man["shards"] if (out / s["file"]).is_file()}
    man["shards"] = [s for s in man["shards"] if s["file"] in done]
    todo = [k for k in range(n_shards) if _shard_name(k) not in done]
    meta = {"schema": dataset.SCHEMA, "captioner_version": captioner.CAPTIONER_VERSION,
            "image_format": cfg.image_format, "image_size": cfg.image_size}
    renderer = BatchRenderer(cfg.image_size, cfg.image_size) if todo else None
    try:
        with Progress(sum(min(cfg.shard_frames, cfg.frames - k * cfg.shard_frames) for k in todo), "make-data",
                      unit="frame", enabled=None if cfg.progress else False) as bar:
            for k in todo:
                name = _shard_name(k)
                lo, hi = k * cfg.shard_frames, min((k + 1) * cfg.shard_frames, cfg.frames)
                with dataset.ShardWriter(out / name, {**meta, "shard": k}, cfg.image_format) as w:
                    for i in range(lo, hi):
                        f = make_frame(cfg, i, items[i], sources, renderer)
                        if f is not None:
                            w.add(f)
                        bar.update(1, note=name)
                man["shards"].append({"file": name, "frames": w.count, "first_index": lo})
                man["shards"].sort(key=lambda s: s["first_index"])
                dataset.write_manifest(out, man)
    finally:
        if renderer is not None:
            renderer.close()
    counts = _label_counts(out)
    man["label_counts"] = counts
    man["complete"] = True
    dataset.write_manifest(out, man)
    return MakeDataResult(out, sum(s["frames"] for s in man["shards"]), len(todo), n_shards - len(todo), counts)


def _load_before_gl() -> None:
    from anyskill_cli.reward.humanoid_clip.model import load_before_gl

    load_before_gl()


def _shard_name(k: int) -> str:
    return f"shards/shard-{k:05d}.mcap"


def _label_counts(out: Path) -> dict:
    counts: dict[str, dict[str, int]] = {f: {} for f in captioner.FAMILIES}
    for f in dataset.iter_frames(out):
        for fam, lab in f.labels.items():
            if lab:
                counts[fam][lab] = counts[fam].get(lab, 0) + 1
    return counts

