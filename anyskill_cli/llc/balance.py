"""The balance teacher's law (`actor_init = "teacher"`, llc/teacher.py): PD targets that follow a
clip frame while keeping the body over its feet, and the checks of which clips and windows it performs.

Held by the PD servos alone, most clip frames fall within 1-2 s: the joints sag under gravity
and nothing moves the centre of mass back over the feet (measured on the bundled squat and
raise_arms: 3 of 8 and 5 of 8 frames stood for 10 s; a replay of the clip's targets, 2 and 1 of
8). The teacher adds the simplest balance feedback people use, the ankle strategy: the ankles'
pitch and roll targets move in proportion to how far the centre of mass is from the middle of
the soles that touch the floor, and to how fast it moves, in the heading frame (humanoid/ankle.py,
which an env can also apply itself: `feedback_kp`). With gains of
6 rad/m and 1 rad/(m/s) every one of those frames stood for 10 s, held or replayed.
`height_targets` (`teacher_kh`) adds a height strategy to the ankle strategy: held joints sag
under the body's weight, so a squat otherwise goes deeper than the clip's.
`ankle.support_weights` (`teacher_sole_band`) lets a foot's share of the support fade in and out as it
lifts and lands, instead of switching, so a walk's labels change smoothly.

Which clips it performs: `teacher_falls` follows clips from given frames; `clip_falls` counts its
falls from starts spread over each clip (train-llc reports them before a fit); `unbalanced_clips`
marks the clips it falls on from half the starts or more, which `teacher_sampling = "auto"` gives
to the sampling teacher (llc/mpc.py); `balanced_windows` finds the 2-s windows it performs from
their reference states (`teacher_windows = "balanced"`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import BodyState, qpos_qvel_from_state
from anyskill_cli.humanoid import spec
from anyskill_cli.humanoid.ankle import ankle_feedback

LEG_PITCH = [spec.DOF_NAMES.index(f"{s}_{j}") for s in ("right", "left") for j in ("hip_y", "knee_y", "ankle_y")]


@dataclass
class BalanceGains:
    kp: float = 6.0  # rad of ankle target per m of centre-of-mass offset
    kd: float = 1.0  # rad per m/s of centre-of-mass velocity
    kh: float = 0.0  # per m of pelvis height below the clip's: the legs' pitch targets scaled toward straight
    band: float = 0.0  # m over which a foot's support weight fades around ankle.SOLE_CONTACT_M (0: on or off)


def height_targets(dof: np.ndarray, pelvis: np.ndarray, ref_pelvis: np.ndarray, kh: float) -> np.ndarray:
    """PD targets (n, 28) with the legs' pitch angles (hips, knees, ankles) scaled by
    1 - kh * (how far the pelvis is below the clip's, m; 0 when it is not), so a body that sinks
    under gravity further than the clip straightens its legs toward standing. One-sided: a pelvis
    above the clip's (a squat begun from standing) is left to the clip's targets, which bring it
    down at the clip's pace (bending further there tipped 4-5 of 8 squat windows over)."""
    out = dof.copy()
    if kh:
        below = np.maximum(np.asarray(ref_pelvis) - np.asarray(pelvis), 0.0)
        out[:, LEG_PITCH] *= np.clip(1.0 - kh * below, 0.0, 1.0)[:, None]
    return out


def balance_targets(dof: np.ndarray, st: BodyState, gains: BalanceGains) -> np.ndarray:
    """PD targets (n, 28): `dof` with the ankle strategy (humanoid/ankle.py) at the teacher's gains
    added, in range."""
    return np.clip(dof + ankle_feedback(st, gains.kp, gains.kd, gains.band), spec.DOF_LOWER, spec.DOF_UPPER)


def teacher_targets(dof: np.ndarray, st: BodyState, ref_pelvis: np.ndarray, gains: BalanceGains) -> np.ndarray:
    """The balance teacher's PD targets (n, 28) following clip pose `dof` (n, 28) with pelvis height
    `ref_pelvis` (n,) from simulator states `st`: the height strategy, then the ankle strategy."""
    return balance_targets(height_targets(dof, st.body_pos[:, 0, 2], ref_pelvis, gains.kh), st, gains)


def teacher_falls(env: Any, lib: Any, dt: float, gains: BalanceGains, pairs: np.ndarray, steps: int = ENC_FRAMES,
                  from_standing: bool = False) -> np.ndarray:
    """(P,) bool: whether the balance teacher falls following clip c from frame f (each of `pairs`
    (P, 2)) for `steps` steps (the clip's end held), from the reference state there or, with
    `from_standing`, from the env's own start (standing, as play and a high-level policy start);
    `env.num_envs` at a time. `env`: a non-terminating env over `lib` with standing starts (its
    states are left where the rollouts end)."""
    n = env.num_envs
    out = np.zeros(len(pairs), dtype=bool)
    ids = np.arange(n)
    for lo in range(0, len(pairs), n):
        chunk = np.asarray(pairs[lo:lo + n], dtype=np.int64)
        m = len(chunk)
        clip = np.zeros(n, dtype=np.int64)
        frame = np.zeros(n, dtype=np.int64)
        clip[:m], frame[:m] = chunk[:, 0], chunk[:, 1]
        if from_standing:
            env.reset_idx(ids)
        else:
            env.set_states(ids, *qpos_qvel_from_state(lib.state(clip, frame * dt)), restart=True)
        fell = np.zeros(n, dtype=bool)
        for _ in range(steps):
            ref = lib.state(clip, np.minimum((frame + 1) * dt, lib.durations[clip]))
            now = env.body_states
            fell |= env.step(env.action_for(teacher_targets(ref.dof_pos, now, ref.root_pos[:, 2], gains), now))[3]["fallen"]
            frame += 1
        out[lo:lo + m] = fell[:m]
    return out


def clip_falls(env: Any, lib: Any, dt: float, gains: BalanceGains, per: int = 4, steps: int = ENC_FRAMES) -> np.ndarray:
    """(K,) int: of `per` starts spread over each clip, how many the balance teacher falls from
    following the clip for `steps` steps from the reference state there (`teacher_falls`)."""
    pairs = np.array([(k, round((j + 0.5) / per * (int(lib.num_frames[k]) - 1)))
                      for k in range(lib.num_clips) for j in range(per)], dtype=np.int64)
    out = np.zeros(lib.num_clips, dtype=np.int64)
    np.add.at(out, pairs[:, 0], teacher_falls(env, lib, dt, gains, pairs, steps).astype(np.int64))
    return out


def unbalanced_clips(env: Any, lib: Any, dt: float, gains: BalanceGains, per: int = 4, seconds: float = 3.0) -> np.ndarray:
    """(K,) bool: the clips the balance teacher cannot perform: following the clip for `seconds` it
    falls from at least half of `per` starts spread over the clip (`clip_falls`).
    train-llc names them before a fit, and `teacher_sampling = "auto"` gives them to the sampling
    teacher (llc/mpc.py)."""
    return 2 * clip_falls(env, lib, dt, gains, per, max(1, round(seconds / dt))) >= per


@dataclass
class Windows:
    """A subset of the library's 2-s windows, by first frame on a grid of `stride` frames: `ok[k][i]`
    says whether the window of clip k starting at frame i * stride is in (a clip shorter than a
    window has one, at frame 0). A window starting between grid points counts as the one before."""

    stride: int
    ok: list[np.ndarray]

    def __post_init__(self) -> None:
        if not any(o.any() for o in self.ok):
            raise ValueError("no window of any clip is in the set")
        self._firsts = [np.flatnonzero(o) * self.stride for o in self.ok]  # each clip's first frames in the set
        width = max(len(o) for o in self.ok)
        self._grid = np.zeros((len(self.ok), width + 1), dtype=bool)  # a last column of False: past the grid
        for k, o in enumerate(self.ok):
            self._grid[k, :len(o)] = o

    def clip_counts(self) -> np.ndarray:
        return np.array([len(f) for f in self._firsts])

    def allows(self, clips: np.ndarray, firsts: np.ndarray) -> np.ndarray:
        i = np.minimum(np.asarray(firsts, dtype=np.int64) // self.stride, self._grid.shape[1] - 1)
        return self._grid[np.asarray(clips, dtype=np.int64), i]

    def sample(self, table: Any, n: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """(clip, end) of n windows: a clip by the table's weights among those with a window in the
        set, then one of its windows uniformly, started up to stride - 1 frames after its grid point."""
        has = torch.from_numpy(self.clip_counts() > 0)
        clips = torch.multinomial(table.weights * has, n, replacement=True, generator=gen)
        u = torch.rand((n, 2), generator=gen, dtype=torch.float64).numpy()
        ends = np.zeros(n, dtype=np.int64)
        for j, k in enumerate(clips.tolist()):
            firsts = self._firsts[k]
            n_frames = int(table.lengths[k])
            first = int(firsts[min(int(u[j, 0] * len(firsts)), len(firsts) - 1)]) + int(u[j, 1] * self.stride)
            first = min(first, max(n_frames - ENC_FRAMES, 0))
            ends[j] = min(first + ENC_FRAMES - 1, n_frames - 1)
        return clips, torch.from_numpy(ends)


def balanced_windows(env: Any, lib: Any, dt: float, gains: BalanceGains, stride: int = 10,
                     steps: int = ENC_FRAMES) -> Windows:
    """The windows (first frames every `stride`) the balance teacher performs: from the window's
    reference state it follows the clip for `steps` steps without falling (`teacher_falls`)."""
    grids = [np.arange(0, max(int(lib.num_frames[k]) - ENC_FRAMES, 0) + 1, stride) for k in range(lib.num_clips)]
    pairs = np.array([(k, f) for k, g in enumerate(grids) for f in g], dtype=np.int64)
    fell_all = teacher_falls(env, lib, dt, gains, pairs, steps)
    ok, at = [], 0
    for g in grids:
        ok.append(~fell_all[at:at + len(g)])
        at += len(g)
    return Windows(stride, ok)
