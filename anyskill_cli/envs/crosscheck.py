"""`anyskill crosscheck`: the same motions tracked in MuJoCo and PyBullet, and how far they diverge.

(a) Each clip of a motion library is started from its first reference state and tracked by PD alone
    (the next reference frame's DoF positions as targets, through the action mapping of DESIGN.md
    section 4). Per clip and engine: time until the humanoid falls (the env's termination rule) or
    None, body-position error against the reference over time, root height, foot contact timing
    against the reference's contact labels, and mean absolute torque; between engines: the body
    position divergence. Output: OUT/crosscheck.json and OUT/<clip>.png.
(b) `--checkpoint`: a low-level policy in both engines. Not supported yet (no LLC checkpoint format
    exists); it fails with a clear message instead of pretending.

Solver settings chosen with it are documented in envs/mujoco_env.py and envs/pybullet_env.py.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError

FOOT_CONTACT_HEIGHT = 0.02  # m: a foot whose lowest point is this close to the floor is in contact


@dataclass
class CrosscheckConfig:
    motions: str = field("", "motion library directory (library.toml + clips/)")
    out: str = field("crosscheck", "output directory for crosscheck.json and one PNG per clip")
    clips: int = field(0, "number of clips to check, in library order (0 = all)")
    seconds: float = field(4.0, "seconds of each clip to track (clips shorter than this run to their end)")
    checkpoint: str = field("", "a low-level controller checkpoint to run in both engines (not supported yet)")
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


def _track(backend_name: str, cfg: CrosscheckConfig, lib, ids: np.ndarray, steps: int) -> dict[str, np.ndarray]:
    """PD-track clips `ids` for `steps` control steps in one engine; time series (steps + 1, n, ...)."""
    from anyskill_cli.envs import EnvConfig, make_env
    from anyskill_cli.envs import observations as O
    from anyskill_cli.envs.base import termination_heights

    ecfg = EnvConfig(
        backend=backend_name, num_envs=len(ids), num_threads=1, init_ref_prob=1.0, init_fall_prob=0.0,
        mj_solver=cfg.mj_solver, mj_iterations=cfg.mj_iterations,
        pb_substeps=cfg.pb_substeps, pb_solver_iterations=cfg.pb_solver_iterations,
    )
    env = make_env(ecfg, lib)
    try:
        backend = env.backend
        dt = ecfg.control_dt
        qpos, qvel = O.qpos_qvel_from_state(lib.state(ids, np.zeros(len(ids))))
        backend.set_state(np.arange(len(ids)), qpos, qvel)
        heights = termination_heights(ecfg)
        pos, foot, fell, tau = [], [], [], []

        def record(torque: np.ndarray) -> None:
            st = backend.body_state()
            low = O.lowest_points(st.body_pos, st.body_rot)
            pos.append(st.body_pos.copy())
            foot.append(low[:, list(_foot_ids())] < FOOT_CONTACT_HEIGHT)
            touching = low < ecfg.contact_tolerance
            fell.append(np.any(touching & (st.body_pos[..., 2] < heights), axis=-1))
            tau.append(torque)

        record(np.zeros((len(ids), 28)))
        for k in range(steps):
            target = lib.state(ids, np.full(len(ids), (k + 1) * dt)).dof_pos
            a = np.clip((target - env.action_offset) / env.action_scale, -1.0, 1.0)
            backend.step(env.action_offset + env.action_scale * a, ecfg.substeps)
            record(np.abs(backend.torques()))
        return {"body_pos": np.array(pos), "foot_contact": np.array(foot), "fallen": np.array(fell), "abs_torque": np.array(tau)}
    finally:
        env.close()


def _foot_ids() -> tuple[int, int]:
    from anyskill_cli.humanoid import spec

    return spec.FOOT_IDS


def _first_true(x: np.ndarray, dt: float, skip: int = 2) -> float | None:
    hits = np.flatnonzero(x[skip:])
    return None if len(hits) == 0 else round(float((hits[0] + skip) * dt), 4)


def run(cfg: CrosscheckConfig) -> dict:
    """Track the clips in every engine; write OUT/crosscheck.json and OUT/<clip>.png; return the report."""
    cfg.validate()
    if cfg.checkpoint:
        # TODO(llc): load the LLC checkpoint (networks + config JSON), drive both engines with its
        # actions under a fixed latent per clip, and report the same figures as for PD tracking.
        raise AnyskillError(
            f"--checkpoint {cfg.checkpoint}: policy cross-checks are not supported yet (no low-level controller "
            "checkpoint format exists); run without --checkpoint to cross-check PD tracking of a motion library"
        )
    from anyskill_cli.envs.plots import plot_clip
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(cfg.motions)
    n = lib.num_clips if cfg.clips <= 0 else min(cfg.clips, lib.num_clips)
    ids = np.arange(n)
    from anyskill_cli.envs import EnvConfig

    dt = EnvConfig().control_dt
    steps = int(round(min(cfg.seconds, float(lib.durations[:n].max())) / dt))
    series = {b: _track(b, cfg, lib, ids, steps) for b in cfg.backends}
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
        plot_clip(png, lib.names[c], times[valid], curves, ref_pos[valid, c, 0, 2], ref_contact[valid, c])
        entry["plot"] = str(png)
        clips.append(entry)
    report = {"schema": "anyskill.crosscheck/1", "config": asdict(cfg), "control_dt": dt, "clips": clips, "summary": _summary(clips, list(series))}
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
