"""`anyskill reward-model eval` and `score`: retrieval per caption family, and clip-text similarity.

Retrieval (per family, over the frames that have a label in it; queries are the captioner's
held-out wordings, "a person <phrase>", never seen in training):
    image->text recall@k   the frame's own label is among the k labels whose texts score highest;
                           chance k / (number of labels present)
    text->image recall@k   a label's text retrieves, among its k highest-scoring frames, at least one
                           frame with that label (averaged over labels); chance from the label's
                           share of frames: 1 - C(N - n, k) / C(N, k)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from math import comb
from pathlib import Path

import numpy as np

from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward.humanoid_clip import captioner

KS = (1, 5)


def _features(scorer, images: np.ndarray) -> np.ndarray:
    return np.concatenate([np.asarray(scorer.encode_images(images[k:k + 256])) for k in range(0, len(images), 256)])


def family_recall(scorer, frames, image_features: np.ndarray | None = None, style: str = "describe") -> dict:
    """Retrieval metrics per family for dataset frames (anything with .labels and .image())."""
    feats = image_features if image_features is not None else _features(scorer, np.stack([f.image() for f in frames]))
    out: dict = {"frames": len(frames), "style": style, "families": {}}
    for fam in captioner.FAMILIES:
        labs = np.array([f.labels.get(fam) or "" for f in frames])
        present = [lab for lab in captioner.LABELS[fam] if (labs == lab).any()]
        keep = labs != ""
        if len(present) < 2:
            continue
        texts = [captioner.family_text(fam, lab, heldout=True, style=style) for lab in present]
        t = np.asarray(scorer.encode_texts(texts))
        sim = feats[keep] @ t.T  # (n, L)
        truth = np.array([present.index(x) for x in labs[keep]])
        res: dict = {"frames": int(keep.sum()), "labels": {lab: int((labs == lab).sum()) for lab in present}}
        order = np.argsort(-sim, axis=1)
        n, n_lab = sim.shape
        for k in KS:
            res[f"i2t_r{k}"] = float(np.mean([truth[i] in order[i, :k] for i in range(n)]))
            res[f"i2t_r{k}_chance"] = min(1.0, k / n_lab)
            hits, chance = [], []
            for j in range(n_lab):
                top = np.argsort(-sim[:, j])[:k]
                hits.append(float((truth[top] == j).any()))
                m = int((truth == j).sum())
                chance.append(1.0 - comb(n - m, min(k, n)) / comb(n, min(k, n)))
            res[f"t2i_r{k}"] = float(np.mean(hits))
            res[f"t2i_r{k}_chance"] = float(np.mean(chance))
        # Accuracy per label (image->text top-1), to show which labels carry the average.
        res["per_label_r1"] = {lab: float(np.mean(order[truth == j, 0] == j)) for j, lab in enumerate(present)}
        out["families"][fam] = res
    return out


def format_recall(res: dict) -> str:
    lines = [f"{'family':7s} {'frames':>6s} {'labels':>6s} | {'i2t R@1':>8s} {'chance':>6s} {'i2t R@5':>8s} {'chance':>6s} | "
             f"{'t2i R@1':>8s} {'chance':>6s} {'t2i R@5':>8s} {'chance':>6s}"]
    for fam, r in res["families"].items():
        lines.append(f"{fam:7s} {r['frames']:6d} {len(r['labels']):6d} | {r['i2t_r1']:8.2f} {r['i2t_r1_chance']:6.2f} "
                     f"{r['i2t_r5']:8.2f} {r['i2t_r5_chance']:6.2f} | {r['t2i_r1']:8.2f} {r['t2i_r1_chance']:6.2f} "
                     f"{r['t2i_r5']:8.2f} {r['t2i_r5_chance']:6.2f}")
    return "\n".join(lines)


@dataclass
class RenderedFrames:
    """Frames rendered from a motion library for evaluation (same interface as dataset frames)."""

    labels: dict
    img: np.ndarray
    source: str

    def image(self) -> np.ndarray:
        return self.img


def render_library(library: str | Path, frames: int, size: int, seed: int = 0, progress: bool = True) -> list[RenderedFrames]:
    """`frames` frames drawn uniformly from a motion library, rendered with make-data's random
    cameras, lights and floors, and labelled by the captioner."""
    from anyskill_cli.progress import Progress
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.reward.humanoid_clip.geometry import qpos_bodies
    from anyskill_cli.reward.humanoid_clip.make_data import load_source, random_camera, randomise_scene

    from anyskill_cli.reward.humanoid_clip.model import load_before_gl

    load_before_gl()
    src = load_source(library)
    rng = np.random.default_rng([seed, 99])
    rows = rng.choice(len(src.qpos), size=min(frames, len(src.qpos)), replace=False)
    out = []
    with BatchRenderer(size, size) as r, Progress(len(rows), "render", unit="frame", enabled=None if progress else False) as bar:
        for i in rows:
            q = src.qpos[i].copy()
            q[:2] = 0.0
            pos, rot = qpos_bodies(q)
            labels = captioner.label_poses(pos, rot)[0].as_dict()
            randomise_scene(r.model, rng)
            img = r.render(q[None], random_camera(rng, pos[0, 0]))[0]
            out.append(RenderedFrames(labels, img, src.refs[i]))
            bar.update(1)
    return out


def clip_similarity(scorer, clip_paths: list[str], texts: list[str], stride: int = 3) -> dict:
    """Mean cosine similarity of each clip's rendered frames (every `stride`-th, the paper's HLC
    camera: 3 m in front of the start, 1 m high, aimed at the pelvis) to each text."""
    from anyskill_cli.motion.clipfile import load_clip
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.render.playback import clip_qpos

    from anyskill_cli.reward.humanoid_clip.model import load_before_gl

    load_before_gl()
    t = np.asarray(scorer.encode_texts(texts))
    table: dict = {}
    with BatchRenderer(scorer.image_size, scorer.image_size) as r:
        for p in clip_paths:
            clip = load_clip(p)
            q = clip_qpos(clip)[::stride]
            cam = Camera.hlc(start_xy=(float(q[0, 0]), float(q[0, 1])))
            imgs = r.render(q, cam)
            sim = _features(scorer, imgs) @ t.T
            table[str(p)] = {txt: float(v) for txt, v in zip(texts, sim.mean(axis=0))}
    return table


def format_scores(table: dict, texts: list[str]) -> str:
    w = max(12, *(len(Path(p).stem) for p in table))
    cols = [t[:28] for t in texts]
    lines = [f"{'clip':{w}s} " + " ".join(f"{c:>28s}" for c in cols) + "   best"]
    for p, row in table.items():
        vals = [row[t] for t in texts]
        best = texts[int(np.argmax(vals))]
        lines.append(f"{Path(p).stem:{w}s} " + " ".join(f"{v:28.3f}" for v in vals) + f"   {best[:40]}")
    # Per text (what a reward with a fixed instruction compares): which clip it scores highest.
    names = list(table)
    tops = [Path(names[int(np.argmax([table[p][t] for p in names]))]).stem for t in texts]
    lines.append(f"{'best clip':{w}s} " + " ".join(f"{c[:28]:>28s}" for c in tops))
    return "\n".join(lines)


def expand_clips(paths: list[str]) -> list[str]:
    """Clip files from the arguments: .npz files, or motion library folders (their clips/*.npz)."""
    out: list[str] = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted((p / "clips").glob("*.npz")) if (p / "clips").is_dir() else sorted(p.glob("*.npz"))
            if not found:
                raise AnyskillError(f"{p}: no motion clips (*.npz) here; pass clip files or a library from `anyskill retarget`")
            out += [str(f) for f in found]
        elif p.suffix == ".npz":
            out.append(str(p))
        else:
            raise AnyskillError(f"{p}: not a motion clip; pass .npz clips from `anyskill retarget` (or their library folder)")
    return out


def write_json(path: Path, obj: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=1) + "\n")
    tmp.replace(path)


# Zero-shot wording: instructions written after training, in none of the captioner's wordings,
# each paired with the canonical pose it asks for (poses.build arguments).
CANONICAL = {
    "arms overhead": dict(arms="overhead"),
    "squat": dict(legs="squat", torso="lean_forward"),
    "standing": dict(),
    "T pose": dict(arms="side"),
    "arms forward": dict(arms="forward"),
    "lying on the back": dict(legs="lie_up"),
    "kneeling": dict(legs="kneel"),
    "bowing": dict(torso="bow"),
    "knee up": dict(legs="knee_up"),
    "sitting": dict(legs="sit"),
}
ZERO_SHOT = (
    ("lift both hands over your head", "arms overhead"),
    ("get down low on your heels", "squat"),
    ("stretch your arms out like wings", "T pose"),
    ("reach out in front of you like a sleepwalker", "arms forward"),
    ("lie flat on the ground looking up at the sky", "lying on the back"),
    ("drop to your knees", "kneeling"),
    ("bend way over at the hips", "bowing"),
    ("balance on one foot with the other knee high", "knee up"),
    ("rest on your backside on the floor", "sitting"),
    ("just stand there relaxed", "standing"),
)


# Written after the captioner's wordings were widened (humanoid-captioner/2) and before any model
# was trained on them; the wordings were not changed afterwards. ZERO_SHOT had been seen failing
# by then, so this set is the blind one.
ZERO_SHOT_LATER = (
    ("arms up, as high as they go", "arms overhead"),
    ("sink down until your thighs are level", "squat"),
    ("make yourself as wide as an airplane", "T pose"),
    ("push your palms out ahead at chest height", "arms forward"),
    ("lie down and look at the ceiling", "lying on the back"),
    ("go down onto both knees", "kneeling"),
    ("fold your upper body down toward your toes", "bowing"),
    ("stand like a flamingo with one knee lifted", "knee up"),
    ("plant your bottom on the ground", "sitting"),
    ("stand still with your arms by your sides", "standing"),
)


# Written before humanoid-captioner/3 added the idioms that set "first" was seen to lack ("over the
# head", "get down low", "on your heels"), and before any model was trained on them; not changed
# afterwards. Set "first" is no longer blind for that captioner; this set is.
ZERO_SHOT_THIRD = (
    ("throw your hands up high in victory", "arms overhead"),
    ("bend your knees and lower your hips as if sitting on a tiny stool", "squat"),
    ("hold both arms straight out to the left and right", "T pose"),
    ("extend both arms ahead of your chest", "arms forward"),
    ("lie on your back with your face to the sky", "lying on the back"),
    ("lower yourself onto your knees", "kneeling"),
    ("tip your chest down toward the floor", "bowing"),
    ("raise one leg with the knee bent high", "knee up"),
    ("sit down on the ground with your legs out", "sitting"),
    ("stand up straight and do nothing", "standing"),
)
ZERO_SHOT_SETS = {"first": ZERO_SHOT, "later": ZERO_SHOT_LATER, "third": ZERO_SHOT_THIRD}


def zero_shot(scorer, views: int = 8, texts=ZERO_SHOT + ZERO_SHOT_LATER + ZERO_SHOT_THIRD) -> dict:
    """For each (text, pose): over `views` camera yaws (3 m away, 1 m high, aimed at the pelvis),
    how often the text's pose scores highest among the canonical poses, and the mean margin
    (similarity to its pose minus the best other pose)."""
    from anyskill_cli.reward.humanoid_clip import poses

    names = list(CANONICAL)
    q = np.stack([poses.build(**CANONICAL[n]) for n in names])
    s = _view_similarities(scorer, q, [x for x, _ in texts], views)  # (views, poses, texts)
    rows = []
    for j, (text, want) in enumerate(texts):
        i = names.index(want)
        other = np.delete(s[:, :, j], i, axis=1)
        margin = s[:, i, j] - other.max(axis=1)
        rows.append({"text": text, "pose": want, "set": next((k for k, v in ZERO_SHOT_SETS.items() if (text, want) in v), "custom"),
                     "top1_views": float((margin > 0).mean()),
                     "margin": float(margin.mean()), "margin_min": float(margin.min()),
                     "runner_up": names[[k for k in range(len(names)) if k != i][int(np.argmax(other.mean(axis=0)))]]})
    sets = {k: float(np.mean([r["top1_views"] for r in rows if r["set"] == k])) for k in (*ZERO_SHOT_SETS, "custom")
            if any(r["set"] == k for r in rows)}
    return {"views": views, "poses": names, "texts": rows,
            "top1_views_mean": float(np.mean([r["top1_views"] for r in rows])), "top1_views_per_set": sets}


def _view_similarities(scorer, q: np.ndarray, texts: list[str], views: int) -> np.ndarray:
    """Similarities (views, poses, texts) of poses q (P, 35) rendered from `views` camera yaws
    (3 m away, 1 m high, aimed at the pelvis) to the texts."""
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.reward.humanoid_clip.model import load_before_gl

    load_before_gl()
    t = np.asarray(scorer.encode_texts(list(texts)))
    sims = []
    with BatchRenderer(scorer.image_size, scorer.image_size) as r:
        for v in range(views):
            yaw = 2 * np.pi * v / views
            cam = Camera.lookat((3.0 * np.cos(yaw), 3.0 * np.sin(yaw), 1.0))
            sims.append(_features(scorer, r.render(q, cam)) @ t.T)
    return np.stack(sims)


# The texts the state checks measure, with the canonical pose each should lead to.
PATH_TEXTS = (("raise both arms above the head", "arms overhead"), ("squat down low", "squat"))


def path_profile(scorer, texts=PATH_TEXTS, steps: int = 6, views: int = 8) -> dict:
    """What a high-level policy climbs: for each (text, pose), the similarity (mean over views)
    along the straight joint-space path from standing with the arms down to the pose. A reward
    model can rank the end poses right and still put a valley in front of the standing pose
    (moving towards the pose first lowers the reward), which keeps policies standing.
    `first_step`: the change over the first step from standing (what a standing policy feels);
    `valley`: the largest drop below the best value so far along the path."""
    from anyskill_cli.reward.humanoid_clip import poses

    ts = np.linspace(0.0, 1.0, steps)
    q = np.stack([poses.blend(t, **CANONICAL[want]) for _, want in texts for t in ts])
    s = _view_similarities(scorer, q, [text for text, _ in texts], views).mean(axis=0)  # (paths x steps, texts)
    rows = []
    for j, (text, want) in enumerate(texts):
        sim = s[j * steps:(j + 1) * steps, j]
        best = np.maximum.accumulate(sim)
        rows.append({"text": text, "pose": want, "t": [round(float(t), 3) for t in ts],
                     "similarity": [round(float(x), 4) for x in sim], "rise": float(sim[-1] - sim[0]),
                     "first_step": float(sim[1] - sim[0]), "valley": float((best - sim).max())})
    return {"views": views, "steps": steps, "paths": rows}


def format_path_profile(res: dict) -> str:
    lines = [f"similarity along the path from standing to the pose ({res['views']} views; t = 0 standing, 1 the pose)"]
    for r in res["paths"]:
        sims = " ".join(f"{x:+.3f}" for x in r["similarity"])
        lines.append(f"  {r['text'][:34]:34s} -> {r['pose']:14s} {sims}  first step {r['first_step']:+.3f}  "
                     f"rise {r['rise']:+.3f}  valley {r['valley']:.3f}")
    return "\n".join(lines)


def format_zero_shot(res: dict) -> str:
    lines = [f"{'text':46s} {'set':5s} {'pose':18s} {'top-1 views':>11s} {'margin':>7s} {'min':>7s}  runner-up"]
    for r in res["texts"]:
        lines.append(f"{r['text'][:46]:46s} {r.get('set', ''):5s} {r['pose']:18s} {r['top1_views']:11.2f} {r['margin']:7.3f} "
                     f"{r['margin_min']:7.3f}  {r['runner_up']}")
    per = "".join(f", set {k} {v:.2f}" for k, v in res.get("top1_views_per_set", {}).items())
    lines.append(f"mean top-1 over {res['views']} views: {res['top1_views_mean']:.2f}{per} (chance {1 / len(res['poses']):.2f})")
    return "\n".join(lines)
