"""The eval stage: score policies and motion files on the same table (docs/method.md section 8).

Inputs are train-hlc run folders (rolled out `episodes` times from the standing start with their
own text), train-llc run folders or exported controllers (one row per clip: `episodes` rollouts
under the clip's latent, scored against --text, with play-llc's fidelity to the clip) or motion
files (`anyskill.motion/1`, replayed as they are; their text comes from --text). A suite file
(`eval.suite`) names methods, inputs and texts instead, so a whole table is one command. Every method's frames are rendered with the evaluation camera (the training camera:
3 m in front of the start, 1 m high, aimed at the pelvis) at each scorer's size, and scored:
- CLIP_S = 100 x mean cosine between frame features and the text feature, per scorer, with its
  frame distribution and a 95% bootstrap interval (episodes resampled whole);
- text retrieval: the share of frames whose best-matching instruction, among the evaluation set's
  (the inputs' texts plus the held-out set `eval_texts`), is the method's own;
- physics and motion quality (`eval.metrics.motion_metrics`): falls, foot skating, ground and
  self penetration, joint-limit hits, jerk, torque effort (rollouts only: mean |torque| / limit);
  and the state checks of `eval.pose_checks`.
A scorer whose weights are missing is skipped and named as absent in every table. Writes
OUT/eval_info.json (config, code version, scorers with versions, every metric, videos in the
layout `eval study make` reads), OUT/summary.md and OUT/summary.csv (one row per method, the
paper's Table 1 columns that need no raters); `export_videos` writes captioned H.264 videos in a
background thread while scoring goes on.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError

MARKER = ".anyskill_eval.json"  # marks a video folder as one evaluation's


@dataclass
class EvalConfig:
    inputs: list[str] = field([], "train-hlc or train-llc run folders, exported controllers, or motion files (.npz)")
    out: str = field("", "evaluation folder to write")
    texts: list[str] = field([], "instruction for the motion-file and controller inputs (--text; one, or one per input)")
    text_file: str = field("", "prompt file (prompts/ format) whose texts are appended to --text")
    reward_models: list[str] = field(["humanoid-clip:default", "openclip:ViT-B-32/laion2b_s34b_b79k"],
                                     "scorers for CLIP_S (those whose weights are missing are reported absent)")
    eval_texts: str = field("prompts/eval.yaml", "instructions that compete with each method's own in text retrieval")
    episodes: int = field(4, "rollouts per policy (per clip for a low-level controller)")
    llc_steps: int = field(300, "control steps of a low-level controller's rollouts (10 s at 30 Hz)")
    plot: bool = field(False, "also draw OUT/summary.png: bar charts of the summary table")
    frame_stride: int = field(5, "score every this many frames")
    export_videos: str = field("", "folder for captioned H.264 videos (one evaluation's only)", metavar="DIR")
    max_videos: int = field(8, "at most this many videos in all")
    overwrite: bool = field(False, "replace an existing evaluation in --out / --export-videos")
    seed: int = field(1, "env seed of the rollouts")
    record_states: str = field("", "new folder: also record every scored frame's state and image feature there "
                               "(the collect-states format, one group per rollout) for finetune-projection; the "
                               "features are those of the first scorer of --reward-model")


@dataclass
class EvalResult:
    out: Path
    info: dict[str, Any]

    def summary(self) -> str:
        return (self.out / "summary.md").read_text() + f"\n  report: {self.out / 'eval_info.json'}"


INPUTS = "train-hlc or train-llc run folders, exported controllers, or motion files (.npz)"


def _input_kind(path: Path) -> str:
    if path.is_file() and path.suffix == ".npz":
        return "motion"
    meta = path / "checkpoints" / "latest.json" if path.is_dir() else None
    if path.is_dir() and not meta.is_file() and (path / "policy.json").is_file():
        meta = path / "policy.json"  # an exported controller (play-llc --export)
    if meta is not None and meta.is_file():
        schema = json.loads(meta.read_text()).get("schema", "")
        if schema.startswith("anyskill.hlc_checkpoint"):
            return "hlc"
        if schema.startswith("anyskill.llc_checkpoint"):
            return "llc"
        from anyskill_cli.runs.checkpoint import KINDS

        maker = next((m for s, m in KINDS.values() if s == schema), "another tool")
        raise AnyskillError(f"{path}: a run made by `{maker}`; eval takes {INPUTS}")
    raise AnyskillError(f"{path}: not one of {INPUTS}; check the path")


@dataclass
class Method:
    """One input to evaluate: its path, kind, text and the label of its rows."""

    path: Path
    kind: str
    text: str
    label: str


def _check(cfg: EvalConfig) -> list[tuple[Path, str, str]]:
    """(path, kind, text) per input, before any work; one line for each mistake."""
    if not cfg.inputs:
        raise AnyskillError(f"eval: give INPUT... ({INPUTS})")
    if not cfg.out:
        raise AnyskillError("--out DIR is required")
    kinds = [(Path(p), _input_kind(Path(p))) for p in cfg.inputs]
    if cfg.text_file:
        from anyskill_cli.prompts.format import read_prompts

        cfg = dataclasses.replace(cfg, texts=list(cfg.texts) + [p.text for p in read_prompts(cfg.text_file) if p.weight > 0])
    untexted = [(p, k) for p, k in kinds if k != "hlc"]
    if untexted and not cfg.texts:
        what = "a motion file" if untexted[0][1] == "motion" else "a low-level controller"
        raise AnyskillError(f"{untexted[0][0]}: {what} has no instruction; pass --text \"...\" for it")
    if cfg.texts and len(cfg.texts) not in (1, len(untexted)):
        raise AnyskillError(f"--text: give one text for all motion files and controllers or one per each ({len(untexted)})")
    out, m = [], 0
    for i, (p, k) in enumerate(kinds):
        if k == "hlc":
            text = json.loads((p / "checkpoints" / "latest.json").read_text())["texts"][0]
        else:
            text = cfg.texts[m if len(cfg.texts) > 1 else 0]
            m += 1
        out.append(Method(p, k, text, f"{i:02d}_{p.stem if k == 'motion' else p.name}"))
    check_folders(cfg)
    return out


def check_folders(cfg: EvalConfig) -> None:
    """--out and --export-videos must not hold another evaluation (unless --overwrite);
    --record-states must be a new folder (a state dataset is never overwritten)."""
    if cfg.record_states and Path(cfg.record_states).exists():
        raise AnyskillError(f"--record-states {cfg.record_states}: already exists; pass a new folder (state datasets "
                            "are kept, never overwritten)")
    for folder, flag in ((Path(cfg.out), "--out"), (Path(cfg.export_videos) if cfg.export_videos else None, "--export-videos")):
        if folder is None or not folder.exists():
            continue
        if not folder.is_dir():
            raise AnyskillError(f"{flag} {folder}: is a file; pass a folder")
        if (folder / "eval_info.json").exists() or (folder / MARKER).exists():
            if not cfg.overwrite:
                raise AnyskillError(f"{flag} {folder}: already holds another evaluation; pass another folder or --overwrite")


def _scorers(names: list[str]) -> tuple[list[Any], dict[str, str]]:
    from anyskill_cli.reward.base import load_scorer

    loaded, absent = [], {}
    for name in names:
        try:
            loaded.append(load_scorer(name))
        except AnyskillError as exc:
            absent[name] = str(exc)
    if not loaded:
        raise AnyskillError("--reward-model: none of the scorers could be loaded (" + "; ".join(absent.values()) + ")")
    return loaded, absent


def _llc_trajectories(path: Path, cfg: EvalConfig) -> list[tuple[str, np.ndarray, np.ndarray, float, dict]]:
    """A low-level controller under each clip's latent: (clip, qpos (T, E, 35), fallen (T, E), fps,
    play-llc's fidelity to the clip) per clip of its motion library."""
    import torch

    from anyskill_cli.eval.fidelity import clip_fidelity, clip_qpos
    from anyskill_cli.eval.rollout import latent_policy, rollout
    from anyskill_cli.llc.evaluation import clip_encodings, clip_latents
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.llc.setup import build_demo_table, make_play_env
    from anyskill_cli.motion.library import MotionLibrary

    llc = FrozenLLC.load(path)
    if not llc.motions or not Path(llc.motions, "library.toml").is_file():
        raise AnyskillError(f"{path}: its motion library {llc.motions or '(none recorded)'} is not here; "
                            "eval rolls a controller out under its clips' latents")
    lib = MotionLibrary.load(llc.motions)
    per = max(1, cfg.episodes)
    env = make_play_env(llc.config, lib, lib.num_clips * per, cfg.llc_steps, cfg.seed)
    try:
        dt = float(env.control_dt)
        z = clip_latents(clip_encodings(llc, build_demo_table(lib, dt), 10))
        traj = rollout(env, latent_policy(llc, z[torch.arange(lib.num_clips).repeat_interleave(per)]), cfg.llc_steps)
    finally:
        env.close()
    refs = clip_qpos(lib, dt)
    out = []
    for k, name in enumerate(lib.names):
        q, f = traj.qpos[:, k * per:(k + 1) * per], traj.fallen[:, k * per:(k + 1) * per]
        tau = traj.torques[:, k * per:(k + 1) * per] if traj.torques is not None else None
        out.append((name, q, f, 1.0 / dt, {"fidelity": clip_fidelity(q, refs[k], dt), "torques": tau}))
    return out


def _trajectories(m: Method, cfg: EvalConfig) -> list[tuple[str, np.ndarray, np.ndarray, float, dict]]:
    """(row label, qpos (T, E, 35), fallen (T, E), fps, extra metrics) of each row a method makes."""
    if m.kind == "llc":
        return [(f"{m.label}:{clip}", q, f, fps, fid) for clip, q, f, fps, fid in _llc_trajectories(m.path, cfg)]
    qpos, fallen, fps, torques = _trajectory(m.path, m.kind, cfg)
    return [(m.label, qpos, fallen, fps, {"torques": torques})]


def suite_methods(suite: Any) -> list[Method]:
    """The rows of a suite (`eval.suite.Suite`): each method's inputs with their texts, labelled by
    the method's name; a kind the suite names must be the input's."""
    out = []
    for m in suite.methods:
        for e in m.entries:
            kind = _input_kind(e.input)
            if m.kind and kind != m.kind:
                raise AnyskillError(f"{suite.path}: method {m.name!r}: {e.input} is a {kind} input, not {m.kind}; "
                                    "fix the method's kind or its inputs")
            out.append(Method(e.input, kind, e.text.text, m.name))
    return out


def _trajectory(path: Path, kind: str, cfg: EvalConfig) -> tuple[np.ndarray, np.ndarray, float, np.ndarray | None]:
    """qpos (T, E, 35), fallen (T, E), fps and torques (T, E, 28; None for a motion file) of a method's episodes."""
    if kind == "motion":
        from anyskill_cli.eval.metrics import fallen_frames
        from anyskill_cli.geometry.rotations import quat_to_matrix
        from anyskill_cli.motion.clipfile import load_clip
        from anyskill_cli.render.playback import clip_qpos

        clip = load_clip(path)
        fallen = fallen_frames(clip.body_pos.astype(np.float64), quat_to_matrix(clip.body_quat.astype(np.float64)))
        return clip_qpos(clip)[:, None], np.asarray(fallen)[:, None], float(clip.fps), None
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.hlc.policy import FrozenHLC
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.stages.play_hlc import rollout_hlc
    from anyskill_cli.stages.train_hlc import make_hlc_env

    hlc = FrozenHLC.load(path)
    tcfg = TrainHLCConfig.from_saved(hlc.meta["config"])
    llc = FrozenLLC.load(hlc.meta["llc"]["path"])
    env = make_hlc_env(llc, tcfg, num_envs=cfg.episodes, seed=cfg.seed)
    try:
        traj = rollout_hlc(hlc, llc, env, tcfg.episode_steps, tcfg.llc_steps, 0)
    finally:
        env.close()
    return traj.qpos, traj.fallen, 1.0 / traj.dt, traj.torques


def run(cfg: EvalConfig, methods: list[Method] | None = None) -> EvalResult:
    """Evaluate cfg.inputs, or `methods` (a suite's rows: inputs with their texts and labels)."""
    from anyskill_cli.render.gl import ensure_backend

    ensure_backend()
    from anyskill_cli.eval import metrics as M
    from anyskill_cli.eval.pose_checks import pose_checks
    from anyskill_cli.envs.observations import body_state
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.runs.rundir import code_version
    from anyskill_cli.stages.play_hlc import captioned_video
    from anyskill_cli.stages.play_llc import safe_name

    if methods is None:
        methods = _check(cfg)
    else:
        if not cfg.out:
            raise AnyskillError("--out DIR is required")
        check_folders(cfg)
    scorers, absent = _scorers(cfg.reward_models)
    pool_texts: list[str] = []
    if cfg.eval_texts and Path(cfg.eval_texts).is_file():
        from anyskill_cli.prompts.format import read_prompts

        pool_texts = [p.text for p in read_prompts(cfg.eval_texts)]
    own = list(dict.fromkeys(m.text for m in methods))
    eval_set = own + [t for t in pool_texts if t not in own]
    rows, videos, jobs = [], [], []
    video_dir = Path(cfg.export_videos) if cfg.export_videos else None
    writer = ThreadPoolExecutor(max_workers=1)  # videos are written off the scoring loop
    renderers = {s.image_size: BatchRenderer(s.image_size, s.image_size) for s in scorers}  # one GL context per size
    text_feats = {s.name: s.encode_texts(eval_set).numpy() for s in scorers}  # the same set for every method
    recorder = _open_recorder(cfg, scorers[0], eval_set) if cfg.record_states else None
    try:
        rolled: dict[tuple[str, str], list] = {}  # an input a suite scores against several texts rolls out once

        def trajectories(m: Method) -> list:
            key = (str(m.path), m.kind)
            if key not in rolled:
                rolled[key] = _trajectories(dataclasses.replace(m, label=""), cfg)
            return [(m.label + name, *rest) for name, *rest in rolled[key]]

        for method, (name, qpos, fallen, fps, extra) in ((m, r) for m in methods for r in trajectories(m)):
            path, kind, text = method.path, method.kind, method.text
            t, e = qpos.shape[:2]
            flat = qpos.reshape(t * e, 35)
            st = body_state(flat, np.zeros((t * e, 34)))
            tau = extra.get("torques")
            per_ep = [M.motion_metrics(st.body_pos.reshape(t, e, 15, 3)[:, i], st.body_rot.reshape(t, e, 15, 3, 3)[:, i],
                                       qpos[:, i, 7:], fps, torques=None if tau is None else tau[:, i],
                                       fallen=fallen[:, i]) for i in range(e)]
            row: dict[str, Any] = {"method": name, "input": str(path), "kind": kind, "text": text, "episodes": e,
                                   "frames": t, "checks": pose_checks(qpos, fallen, 1.0 / fps), "motion": {}}
            for key in per_ep[0]:
                vals = [m[key] for m in per_ep if isinstance(m[key], (int, float)) and not isinstance(m[key], bool)]
                row["motion"][key] = float(np.mean(vals)) if vals else None
            row["motion"]["fell_episodes"] = int(sum(m["fell"] for m in per_ep))
            if extra.get("fidelity"):
                row["fidelity"] = extra["fidelity"]
            sel = qpos[::cfg.frame_stride]
            groups = np.broadcast_to(np.arange(e), sel.shape[:2]).reshape(-1)
            row["scores"] = {}
            for s in scorers:
                feats = s.encode_images(renderers[s.image_size].render(sel.reshape(-1, 35), Camera.hlc())).numpy()
                if recorder is not None and s is scorers[0]:
                    frames = np.broadcast_to(np.arange(0, t, cfg.frame_stride)[:, None], sel.shape[:2]).reshape(-1)
                    recorder.add(sel.reshape(-1, 35), Camera.hlc().eye, feats,
                                 [f"{recorder.meta['run_id']}/{name}/ep{i:03d}" for i in groups],
                                 np.full(len(groups), eval_set.index(text)), frames)
                cos = M.cosines(feats, text_feats[s.name][eval_set.index(text)])
                lo, hi = M.bootstrap_ci(100.0 * cos, groups=groups, seed=cfg.seed)
                row["scores"][s.name] = {
                    "clip_s": 100.0 * float(cos.mean()), "ci95": [lo, hi], "is_random": bool(s.is_random),
                    "frame_quantiles": [100.0 * float(q) for q in np.quantile(cos, [0.05, 0.25, 0.5, 0.75, 0.95])],
                    "retrieval": M.text_retrieval(feats, text_feats[s.name], eval_set.index(text)),
                    "retrieval_chance": 1.0 / len(eval_set)}
            if video_dir is not None and len(jobs) < cfg.max_videos:
                video_dir.mkdir(parents=True, exist_ok=True)
                vpath = video_dir / f"{safe_name(name)}_{safe_name(text)[:40]}.mp4"
                jobs.append(writer.submit(captioned_video, qpos[:, 0], text, vpath, fps, 480, 360))
                videos.append({"path": str(vpath), "method": name, "text": text})
            rows.append(row)
        for j in jobs:
            j.result()
        if recorder is not None:
            recorder.close()
            Path(recorder.out).rename(cfg.record_states)  # the dataset appears whole or not at all
    finally:
        writer.shutdown(wait=True)
        for r in renderers.values():
            r.close()
        if recorder is not None and Path(recorder.out).exists():
            import shutil

            shutil.rmtree(recorder.out)
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    if video_dir is not None:
        (video_dir / MARKER).write_text(json.dumps({"eval": str(out.resolve())}))
    info = {"config": dataclasses.asdict(cfg), "code_version": code_version(),
            "scorers": [{"name": s.name, "version": s.version, "is_random": bool(s.is_random)} for s in scorers],
            "absent_scorers": absent, "eval_set": eval_set, "methods": rows, "videos": videos}
    (out / "eval_info.json").write_text(json.dumps(info, indent=2))
    _write_tables(out, rows, [s.name for s in scorers], absent)
    if cfg.plot:
        from anyskill_cli.eval.plots import summary_chart

        info["plot"] = str(summary_chart(rows, [s.name for s in scorers], out / "summary.png"))
        (out / "eval_info.json").write_text(json.dumps(info, indent=2))
    return EvalResult(out, info)


def _open_recorder(cfg: EvalConfig, scorer: Any, texts: list[str]) -> Any:
    """A state recorder writing beside --record-states, renamed to it when the evaluation ends."""
    import os

    from anyskill_cli.projection.recorder import StateRecorder
    from anyskill_cli.render.camera import Camera

    final = Path(cfg.record_states)
    final.parent.mkdir(parents=True, exist_ok=True)
    cam = Camera.hlc()
    return StateRecorder.open(final.with_name(f"{final.name}.partial-{os.getpid()}"), scorer,
                              {"kind": "hlc", "eye": list(cam.eye), "fovy": cam.fovy}, texts, "eval",
                              str(Path(cfg.out).resolve()), scorer.image_size, 1)


def _write_tables(out: Path, rows: list[dict], scorers: list[str], absent: dict[str, str]) -> None:
    cols = ["method", "text"] + [f"CLIP_S {s}" for s in scorers] + [f"retrieval {s}" for s in scorers] + \
        ["fell", "foot skating m/s", "ground pen. max m", "self pen. frames", "jerk m/s^3", "torque effort",
         "hands above head", "arms out", "arms forward", "bowed", "pelvis m"]
    table = []
    fmt = lambda v, f="{:.3f}": "-" if v is None else f.format(v)  # noqa: E731
    for r in rows:
        m, c = r["motion"], r["checks"]
        table.append([r["method"], r["text"]]
                     + [f"{r['scores'][s]['clip_s']:.2f} [{r['scores'][s]['ci95'][0]:.2f}, {r['scores'][s]['ci95'][1]:.2f}]"
                        for s in scorers]
                     + [f"{r['scores'][s]['retrieval']:.2f} (chance {r['scores'][s]['retrieval_chance']:.2f})" for s in scorers]
                     + [f"{m['fell_episodes']}/{r['episodes']}", fmt(m["foot_skating_mps"]), fmt(m["ground_penetration_max_m"]),
                        fmt(m["self_penetration_frames"]), fmt(m["mean_jerk_mps3"], "{:.1f}"), fmt(m.get("torque_effort")),
                        fmt(c["hands_above_head"], "{:.2f}"), fmt(c.get("arms_out_to_sides"), "{:.2f}"),
                        fmt(c.get("arms_forward"), "{:.2f}"), fmt(c.get("bowed"), "{:.2f}"), fmt(c["pelvis_height_m"], "{:.2f}")])
    if any(r.get("fidelity") for r in rows):  # low-level controller rows: fidelity to their clip
        cols += ["pose error m", "joint speed x"]
        for t, r in zip(table, rows):
            f = r.get("fidelity") or {}
            t += [fmt(f.get("pose_error")), fmt(f.get("joint_speed_ratio"), "{:.2f}")]
    names = [r["method"] for r in rows]
    for name in dict.fromkeys(n for n in names if names.count(n) > 1):  # a suite method over several texts
        mine = [r for r in rows if r["method"] == name]
        mean = [f"**{name}** (mean of {len(mine)})", "-"]
        mean += [f"{np.mean([r['scores'][s]['clip_s'] for r in mine]):.2f}" for s in scorers]
        mean += [f"{np.mean([r['scores'][s]['retrieval'] for r in mine]):.2f}" for s in scorers]
        mean += [f"{sum(r['motion']['fell_episodes'] for r in mine)}/{sum(r['episodes'] for r in mine)}"]
        table.append(mean + ["-"] * (len(cols) - len(mean)))
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)] + ["| " + " | ".join(t) + " |" for t in table]
    notes = [f"Absent scorer {k}: {v}" for k, v in absent.items()]
    notes += [f"{s} has RANDOM weights: its scores mean nothing (tests only)" for s in scorers if s.startswith("openclip-random")]
    (out / "summary.md").write_text("\n".join(lines + [""] + notes) + "\n")
    with (out / "summary.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        w.writerows(table)
