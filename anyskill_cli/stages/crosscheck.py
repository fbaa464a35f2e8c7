"""`anyskill crosscheck`: the same motions run in MuJoCo and PyBullet, and how far they diverge.

Each clip (the first --clips of the library) starts from its first reference state in every engine
and runs for --seconds (or to its end), with the actions coming from one of two sources:
(a) PD tracking (mode "pd"): the next reference frame's DoF positions as targets, through the
    action mapping of docs/method.md section 4.
(b) `--checkpoint` (mode "policy"): a trained low-level controller acting deterministically under
    the clip's latent z_k (the normalised mean encoding of clip k's windows, as in play-llc), on
    observations from the env's own function. The env settings are the run's (from its saved
    TrainLLCConfig); the motions default to the library the run was trained on.
Per clip and engine: time until the humanoid falls (the env's termination rule) or None,
body-position error against the reference over time, root height, foot contact timing against the
reference's contact labels, and mean absolute torque; between engines: the body position
divergence. Output: OUT/crosscheck.json and OUT/<clip>.png.

The engine settings (mj_*, pb_*) are the crosscheck's in both modes; solver settings chosen with it
are documented in envs/mujoco_env.py and envs/pybullet_env.py.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError

FOOT_CONTACT_HEIGHT = 0.02  # m: a foot whose lowest point is this close to the floor is in contact

# An action source: (time of the next control step in s, body state now) -> (n, 28) actions in [-1, 1].
ActionSource = Callable[[float, Any], np.ndarray]


@dataclass
class CrosscheckConfig:
    motions: str = field("", "motion library directory (library.toml + clips/); with --checkpoint, default: the run's")
    out: str = field("crosscheck", "output directory for crosscheck.json and one PNG per clip")
    clips: int = field(0, "number of clips to check, in library order (0 = all)")
    seconds: float = field(4.0, "seconds of each clip to run (clips shorter than this run to their end)")
    checkpoint: str = field("", "a train-llc run directory or checkpoint .pt: run that policy under each clip's latent "
                                "instead of PD tracking")
    backends: list[str] = field(["mujoco", "pybullet"], "engines to compare")
    mj_solver: str = field("newton", "MuJoCo solver (see EnvConfig)")
    mj_iterations: int = field(10, "MuJoCo solver iterations")
    pb_substeps: int = field(1, "PyBullet internal substeps per physics step")
    pb_solver_iterations: int = field(50, "PyBullet solver iterations")

    def validate(self) -> None:
        if not self.motions and not self.checkpoint:
            raise AnyskillError("--motions DIR is required: a motion library made by `anyskill retarget`")
        if self.seconds <= 0:
            raise AnyskillError("--seconds must be positive")

    def engine_settings(self) -> dict[str, Any]:
        return {"mj_solver": self.mj_solver, "mj_iterations": self.mj_iterations,
                "pb_substeps": self.pb_substeps, "pb_solver_iterations": self.pb_solver_iterations}


def pd_actions(lib, ids: np.ndarray) -> ActionSource:
    """PD tracking: the reference DoF positions at the next control step, as actions."""
    from anyskill_cli.humanoid.spec import pose_action

    def act(t_next: float, st) -> np.ndarray:
        return pose_action(lib.state(ids, np.full(len(ids), t_next)).dof_pos)

    return act


def policy_actions(policy, z) -> ActionSource:
    """A low-level controller's deterministic actions under latents z (n, Z), from the env's observations."""
    from anyskill_cli.envs import observations as O

    def act(t_next: float, st) -> np.ndarray:
        return policy.act(O.frames_from_body_state(st)[0], z)

    return act


def _track(ecfg, lib, ids: np.ndarray, steps: int, act: ActionSource) -> dict[str, np.ndarray]:
    """Run clips `ids` from their first reference state for `steps` control steps in the engine of
    `ecfg`, actions from `act`; time series (steps + 1, n, ...)."""
    from anyskill_cli.envs import make_env
    from anyskill_cli.envs import observations as O
    from anyskill_cli.envs.base import fallen, termination_heights

    env = make_env(ecfg, lib)
    try:
        backend = env.backend
        dt = ecfg.control_dt
        qpos, qvel = O.qpos_qvel_from_state(lib.state(ids, np.zeros(len(ids))))
        backend.set_state(np.arange(len(ids)), qpos, qvel)
        heights = termination_heights(ecfg)
        pos, foot, fell, tau = [], [], [], []

        def record(torque: np.ndarray):
            st = backend.body_state()
            low = O.lowest_points(st.body_pos, st.body_rot)
            pos.append(st.body_pos.copy())
            foot.append(low[:, list(_foot_ids())] < FOOT_CONTACT_HEIGHT)
            fell.append(fallen(st, heights, ecfg.contact_tolerance))
            tau.append(torque)
            return st

        st = record(np.zeros((len(ids), 28)))
        for k in range(steps):
            a = np.clip(np.asarray(act((k + 1) * dt, st), dtype=np.float64), -1.0, 1.0)
            backend.step(env.action_offset + env.action_scale * a, ecfg.substeps)
            st = record(np.abs(backend.torques()))
        return {"body_pos": np.array(pos), "foot_contact": np.array(foot), "fallen": np.array(fell), "abs_torque": np.array(tau)}
    finally:
        env.close()


def _foot_ids() -> tuple[int, int]:
    from anyskill_cli.humanoid import spec

    return spec.FOOT_IDS


def _first_true(x: np.ndarray, dt: float, skip: int = 2) -> float | None:
    hits = np.flatnonzero(x[skip:])
    return None if len(hits) == 0 else round(float((hits[0] + skip) * dt), 4)


@dataclass
class _Setup:
    """What a run needs besides the config: library, env settings, the action source and labels."""

    lib: Any
    motions: str
    env: Any  # EnvConfig (backend filled in per engine)
    act: ActionSource
    mode: str
    checkpoint: dict[str, Any] | None
    title: str


def _clip_ids(lib, clips: int) -> np.ndarray:
    return np.arange(lib.num_clips if clips <= 0 else min(clips, lib.num_clips))


def _pd_setup(cfg: CrosscheckConfig) -> tuple[_Setup, np.ndarray]:
    from anyskill_cli.envs import EnvConfig
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(cfg.motions)
    ids = _clip_ids(lib, cfg.clips)
    env = EnvConfig(num_envs=len(ids), num_threads=1, init_ref_prob=1.0, init_fall_prob=0.0, **cfg.engine_settings())
    return _Setup(lib, cfg.motions, env, pd_actions(lib, ids), "pd", None, "PD tracking"), ids


def load_checkpoint_policy(path: str):
    """(policy, .pt path) for --checkpoint, checked against the env's observation and action sizes."""
    from anyskill_cli.envs.interface import AMP_DIM, ENC_FRAMES, NUM_ACTIONS, OBS_DIM
    from anyskill_cli.llc.policy import FrozenLLC, resolve_llc

    try:
        ckpt = resolve_llc(path)
    except AnyskillError as exc:
        raise AnyskillError(f"--checkpoint: {exc}") from None
    # Sizes are checked from the description before any weights are loaded into networks.
    desc = ckpt.with_suffix(".json")
    arch = json.loads(desc.read_text()).get("arch", {}) if desc.is_file() else {}
    if arch:
        actor, enc = arch.get("actor", {}), arch.get("encoder", {})
        got = (actor.get("obs_dim"), actor.get("num_actions"), enc.get("amp_dim"), enc.get("frames"))
        want = (OBS_DIM, NUM_ACTIONS, AMP_DIM, ENC_FRAMES)
        if got != want:
            raise AnyskillError(
                f"--checkpoint {ckpt}: its policy takes {got[0]}-d observations, gives {got[1]} actions and encodes "
                f"{got[3]} x {got[2]} windows, but the env has {want[0]}, {want[1]} and {want[3]} x {want[2]}; "
                "pass a checkpoint trained by this version of `anyskill train-llc`"
            )
    try:
        policy = FrozenLLC.load(ckpt)
    except AnyskillError as exc:
        raise AnyskillError(f"--checkpoint: {exc}") from None
    return policy, ckpt


def _policy_setup(cfg: CrosscheckConfig) -> tuple[_Setup, np.ndarray]:
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.evaluation import clip_encodings, clip_latents
    from anyskill_cli.llc.setup import build_demo_table, llc_env_config
    from anyskill_cli.stages.play_llc import PlayLLCConfig
    from anyskill_cli.motion.library import MotionLibrary

    policy, ckpt = load_checkpoint_policy(cfg.checkpoint)
    saved = policy.meta["config"]
    motions = cfg.motions or policy.motions  # an export's (`default`'s) library lies beside its checkpoint
    if not motions:
        raise AnyskillError(f"--motions DIR is required: the run of {ckpt} does not name its motion library")
    lib = MotionLibrary.load(motions)
    ids = _clip_ids(lib, cfg.clips)
    # The run's env, every env starting from its clip's first frame.
    env = llc_env_config(TrainLLCConfig.from_saved(saved), len(ids), num_threads=1, init_ref_prob=1.0,
                         init_fall_prob=0.0, **cfg.engine_settings())
    table = build_demo_table(lib, env.control_dt)
    z = clip_latents(clip_encodings(policy, table, PlayLLCConfig().stride))[ids]
    update = policy.meta.get("counters", {}).get("update")
    info = {"path": str(ckpt), "update": update}
    title = f"policy {ckpt.parent.parent.name}/{ckpt.name}" + (f" (update {update})" if update is not None else "")
    return _Setup(lib, motions, env, policy_actions(policy, z), "policy", info, title), ids


def run(cfg: CrosscheckConfig) -> dict:
    """Run the clips in every engine; write OUT/crosscheck.json and OUT/<clip>.png; return the report."""
    cfg.validate()
    from anyskill_cli.envs.plots import plot_clip

    setup, ids = (_policy_setup if cfg.checkpoint else _pd_setup)(cfg)
    lib, n = setup.lib, len(ids)
    dt = setup.env.control_dt
    steps = int(round(min(cfg.seconds, float(lib.durations[ids].max())) / dt))
    series = {b: _track(dataclasses.replace(setup.env, backend=b), lib, ids, steps, setup.act) for b in cfg.backends}
    times = np.arange(steps + 1) * dt
    ref = lib.state(np.repeat(ids, steps + 1), np.tile(times, n))
    ref_pos = ref.body_pos.reshape(n, steps + 1, -1, 3).transpose(1, 0, 2, 3)
    ref_contact = ref.contacts.reshape(n, steps + 1, 2).transpose(1, 0, 2)
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    clips = []
    for c in ids:
        valid = times <= lib.durations[c] + 1e-9
        entry: dict = {"name": lib.names[c], "duration_s": round(float(lib.durations[c]), 3), "tracked_s": round(float(times[valid][-1]), 3), "engines": {}}
        curves: dict[str, dict[str, np.ndarray]] = {}
        for b, s in series.items():
            err = np.linalg.norm(s["body_pos"][valid, c] - ref_pos[valid, c], axis=-1).mean(-1)
            contact = s["foot_contact"][valid, c]
            entry["engines"][b] = {
                "fall_time_s": _first_true(s["fallen"][valid, c], dt),
                "body_pos_error_m": {"mean": round(float(err.mean()), 4), "max": round(float(err.max()), 4), "final": round(float(err[-1]), 4)},
                "root_height_m": {"mean": round(float(s["body_pos"][valid, c, 0, 2].mean()), 4), "min": round(float(s["body_pos"][valid, c, 0, 2].min()), 4)},
                "foot_contact_agreement": round(float((contact == ref_contact[valid, c]).mean()), 4),
                "foot_contact_fraction": [round(float(v), 4) for v in contact.mean(0)],
                "mean_abs_torque_nm": round(float(s["abs_torque"][valid, c][1:].mean()), 3),
            }
            curves[b] = {"error": err, "root_height": s["body_pos"][valid, c, 0, 2], "contact": contact}
        if len(series) >= 2:
            a, b = list(series)[:2]
            div = np.linalg.norm(series[a]["body_pos"][valid, c] - series[b]["body_pos"][valid, c], axis=-1).mean(-1)
            agree = (series[a]["foot_contact"][valid, c] == series[b]["foot_contact"][valid, c]).mean()
            entry["divergence"] = {
                "engines": [a, b],
                "body_pos_m": {"mean": round(float(div.mean()), 4), "max": round(float(div.max()), 4), "final": round(float(div[-1]), 4)},
                "foot_contact_agreement": round(float(agree), 4),
            }
        entry["series"] = {"t": [round(float(t), 4) for t in times[valid]], **{f"{b}_error": [round(float(v), 4) for v in cv["error"]] for b, cv in curves.items()}}
        png = out / f"{lib.names[c]}.png"
        plot_clip(png, f"{lib.names[c]}  -  {setup.title}", times[valid], curves, ref_pos[valid, c, 0, 2], ref_contact[valid, c])
        entry["plot"] = str(png)
        clips.append(entry)
    env = {k: v for k, v in asdict(setup.env).items() if k not in ("backend", "num_envs", "seed")}
    report = {"schema": "anyskill.crosscheck/1", "mode": setup.mode, "checkpoint": setup.checkpoint,
              "motions": str(setup.motions), "config": asdict(cfg), "env": env, "control_dt": dt, "clips": clips,
              "summary": _summary(clips, list(series))}
    _write_json(out / "crosscheck.json", report)
    return report


def _summary(clips: list[dict], engines: list[str]) -> dict:
    out: dict = {}
    for b in engines:
        errs = [c["engines"][b]["body_pos_error_m"]["mean"] for c in clips]
        out[b] = {"falls": sum(c["engines"][b]["fall_time_s"] is not None for c in clips), "mean_body_pos_error_m": round(float(np.mean(errs)), 4)}
    if len(engines) >= 2:
        out["mean_divergence_m"] = round(float(np.mean([c["divergence"]["body_pos_m"]["mean"] for c in clips])), 4)
    return out


def _write_json(path: Path, data: dict) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(data, fh, indent=1)
    os.replace(tmp, path)
