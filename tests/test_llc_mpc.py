"""The sampling teacher (teacher_sampling, llc/mpc.py): the clip placed where the body stands, the
plan search, that it walks the bundled walk where the balance teacher falls, and which clips the
fit hands to it."""

from __future__ import annotations

import numpy as np
import pytest

from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.observations import body_state, qpos_qvel_from_state
from anyskill_cli.geometry.rotations import axis_rotation, quat_to_matrix
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, mpc, teacher

DT = 1 / 30
WALK_FROM = 1.7  # s: where the bundled walk's steady gait begins (it starts and ends standing)


def test_the_anchor_puts_the_clips_root_where_the_body_stands_and_turns_it_the_way_it_faces():
    a = mpc.Anchor.identity(2)
    clip_pos = np.array([[1.0, 2.0, 0.9], [0.0, 0.0, 0.9]])
    clip_rot = np.repeat(np.eye(3)[None], 2, 0)
    body_pos = np.array([[1.0, 2.0, 0.85], [3.0, -1.0, 0.8]])
    body_rot = axis_rotation("z", np.array([0.0, np.pi / 2]))
    a.set(np.arange(2), body_pos, body_rot, clip_pos, clip_rot)
    np.testing.assert_allclose(a.rot[0], np.eye(3), atol=1e-12)  # already there: unchanged
    np.testing.assert_allclose(a.shift[0], 0.0, atol=1e-12)
    # env 1: the clip's root lands on the body's floor position (its own height kept), and a body
    # part 1 m ahead of the clip's root (+x) lands 1 m ahead of the body, which faces +y
    pts = np.array([[[0.0, 0.0, 0.9], [1.0, 0.0, 0.5]]])
    out = a.apply(np.array([1]), pts)
    np.testing.assert_allclose(out[0, 0], [3.0, -1.0, 0.9], atol=1e-12)
    np.testing.assert_allclose(out[0, 1], [3.0, 0.0, 0.5], atol=1e-12)


def test_the_tracking_cost_is_zero_on_the_clip_and_weighs_the_pelvis_height():
    ref = np.random.default_rng(0).normal(size=(1, spec.NUM_BODIES, 3))
    assert mpc.tracking_cost(ref, ref)[0] == 0.0
    up = ref.copy()
    up[:, :, 2] += 0.1  # every body 10 cm higher: 0.01 mean, plus the pelvis height's 4 x 0.01
    np.testing.assert_allclose(mpc.tracking_cost(up, ref), [0.01 + mpc.HEIGHT_WEIGHT * 0.01])
    side = ref.copy()
    side[:, :, 0] += 0.1  # sideways: no height term
    np.testing.assert_allclose(mpc.tracking_cost(side, ref), [0.01])


def test_the_pose_cost_is_the_same_wherever_the_body_stands_and_counts_its_turn_height_and_speed():
    ref = np.random.default_rng(0).normal(size=(1, spec.NUM_BODIES, 3))
    # a body facing +x: its left hip 0.2 m toward +y of its right
    ref[0, mpc.THIGHS[0]] = ref[0, 0] + [0.0, -0.1, -0.05]
    ref[0, mpc.THIGHS[1]] = ref[0, 0] + [0.0, 0.1, -0.05]
    np.testing.assert_allclose(mpc.hip_heading(ref), [0.0], atol=1e-12)
    vel = np.array([[0.8, 0.0, 0.0]])
    assert mpc.pose_cost(ref, vel, ref, vel)[0] == 0.0
    moved = ref + [1.0, -2.0, 0.0]  # 1 m and 2 m away on the floor: no cost (the world cost's 5 m^2)
    np.testing.assert_allclose(mpc.pose_cost(moved, vel, ref, vel), [0.0], atol=1e-12)
    np.testing.assert_allclose(mpc.tracking_cost(moved, ref), [5.0])
    turn = axis_rotation("z", np.array([0.5]))[0]  # turned 0.5 rad about the pelvis, walking the way it faces
    turned = (ref - ref[:, :1]) @ turn.T + ref[:, :1]
    np.testing.assert_allclose(mpc.hip_heading(turned), [0.5], atol=1e-12)
    np.testing.assert_allclose(mpc.pose_cost(turned, vel @ turn.T, ref, vel), [mpc.HEADING_WEIGHT * 0.25], atol=1e-12)
    low = ref - [0.0, 0.0, 0.1]  # 10 cm lower: the pose seen from the pelvis is the same, the height is not
    np.testing.assert_allclose(mpc.pose_cost(low, vel, ref, vel), [mpc.HEIGHT_WEIGHT * 0.01], atol=1e-12)
    np.testing.assert_allclose(mpc.pose_cost(ref, vel * 0, ref, vel), [mpc.VELOCITY_WEIGHT * 0.64], atol=1e-12)


def _walk(bundled_library):
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    return lib, list(lib.names).index("walk")


def _walk_start(bundled_library, n: int):
    """The walk, an env config of n envs, n bodies' (qpos, qvel) at WALK_FROM, and `ahead(ids, h)`:
    the walk's (dof_pos, body_pos) h + 1 steps past that frame for each of `ids`."""
    lib, k = _walk(bundled_library)
    q, v = qpos_qvel_from_state(lib.state(np.full(n, k), np.full(n, WALK_FROM)))

    def ahead(ids, h):
        s = lib.state(np.full(len(ids), k), np.full(len(ids), WALK_FROM + (1 + h) * DT))
        return s.dof_pos, s.body_pos

    return lib, k, EnvConfig(num_envs=n, num_threads=1), q, v, ahead


def test_with_no_spread_the_teacher_plays_the_clips_targets_and_carries_its_plan(bundled_library):
    lib, k = _walk(bundled_library)
    cfg = EnvConfig(num_envs=2, num_threads=1)
    t = mpc.SamplingTeacher(cfg, 2, mpc.SamplingGains(samples=4, horizon=3, sigma=0.0, iterations=2),
                            np.random.default_rng(0))
    try:
        q, v = qpos_qvel_from_state(lib.state(np.full(2, k), np.full(2, WALK_FROM)))

        def ahead(ids, h):
            s = lib.state(np.full(len(ids), k), np.full(len(ids), WALK_FROM + (1 + h) * DT))
            return s.dof_pos, s.body_pos

        out = t.targets(np.arange(2), q, v, ahead)
        want = np.clip(ahead(np.arange(2), 0)[0], spec.DOF_LOWER, spec.DOF_UPPER)
        np.testing.assert_allclose(out, want, atol=1e-12)
        assert np.abs(t.plans).max() == 0.0
        t.plans[:] = 0.05
        out = t.targets(np.arange(1), q[:1], v[:1], ahead)  # the carried plan is the starting point
        np.testing.assert_allclose(out, np.clip(want[:1] + 0.05, spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        t.forget(np.array([1]))
        assert np.abs(t.plans[1]).max() == 0.0 and np.abs(t.plans[0]).max() > 0.0
    finally:
        t.close()


def test_centred_on_frames_the_teacher_starts_from_its_frame_table_and_learns_it(bundled_library):
    """centre "frames": with no spread the targets are the clip's plus the table row of the next
    frame, nothing is carried per env, and the rows a plan covered move toward it by `rate` (the
    mean where two envs cover the same row)."""
    lib, k = _walk(bundled_library)
    cfg = EnvConfig(num_envs=2, num_threads=1)
    gains = mpc.SamplingGains(samples=4, horizon=3, sigma=0.0, iterations=1, centre="frames", rate=0.25)
    t = mpc.SamplingTeacher(cfg, 2, gains, np.random.default_rng(0), num_rows=10)
    try:
        q, v = qpos_qvel_from_state(lib.state(np.full(2, k), np.full(2, WALK_FROM)))

        def ahead(ids, h):
            s = lib.state(np.full(len(ids), k), np.full(len(ids), WALK_FROM + (1 + h) * DT))
            return s.dof_pos, s.body_pos

        with pytest.raises(ValueError, match="table rows"):
            t.targets(np.arange(2), q, v, ahead)
        t.table[:] = np.arange(10)[:, None] * 0.01
        rows = np.array([[1, 2, 3], [2, 3, 4]])
        out = t.targets(np.arange(2), q, v, ahead, rows)
        want = np.clip(ahead(np.arange(2), 0)[0] + np.array([[0.01], [0.02]]), spec.DOF_LOWER, spec.DOF_UPPER)
        np.testing.assert_allclose(out, want, atol=1e-12)
        assert np.abs(t.plans).max() == 0.0
        # the best plans were the table's own rows: row 2 saw 0.02 (env 0, h=1) and 0.02 (env 1, h=0)
        np.testing.assert_allclose(t.table[:, 0], np.arange(10) * 0.01, atol=1e-12)
        t._learn(np.array([[5, 6, 6]]), np.full((1, 3, spec.NUM_DOFS), 1.0))
        np.testing.assert_allclose(t.table[[4, 5, 6, 7], 0], [0.04, 0.05 + 0.25 * 0.95, 0.06 + 0.25 * 0.94, 0.07])
    finally:
        t.close()


@pytest.mark.parametrize("cost", ["world", "pose"])
def test_the_sampling_teacher_walks_the_bundled_walk_where_its_pd_targets_fall(bundled_library, cost):
    """From the walk's steady gait (WALK_FROM) for 2 s: the clip's targets alone fall (measured: they
    get 0.20 m of the clip's 1.58 m); the sampling teacher (16 plans of 15 steps, 2 iterations) stays
    up and keeps to the clip (measured: 9 cm mean body-position error; 8 of 8 bodies over 5 s on the
    old steady walk, docs/results/2026-12-22); scored by the pose, it keeps the pose as closely
    (6 cm from the pelvis either way) and walks on (1.48 m), lagging where the clip is (17 cm)."""
    from anyskill_cli.envs.mujoco_env import MuJoCoBackend

    lib, k = _walk(bundled_library)
    cfg = EnvConfig(num_envs=1, num_threads=1)
    heights = termination_heights(cfg)
    q, v = qpos_qvel_from_state(lib.state(np.array([k]), np.full(1, WALK_FROM)))
    steps = 60
    result = {}
    for name in ("targets", "sampling"):
        body = MuJoCoBackend(cfg)
        t = mpc.SamplingTeacher(cfg, 1, mpc.SamplingGains(16, 15, 0.15, 2, cost=cost), np.random.default_rng(0))
        body.set_state(np.arange(1), q, v)
        fell, err, pose = False, [], []
        for step in range(steps):
            def ahead(ids, h, step=step):
                s = lib.state(np.array([k]), np.array([WALK_FROM + (step + 1 + h) * DT]))
                return s.dof_pos, s.body_pos

            if name == "targets":
                tgt = np.clip(ahead(None, 0)[0], spec.DOF_LOWER, spec.DOF_UPPER)
            else:
                tgt = t.targets(np.arange(1), *body.qpos_qvel(), ahead)
            body.step(tgt, cfg.substeps)
            st = body.body_state()
            fell |= bool(fallen(st, heights, cfg.contact_tolerance)[0])
            want = ahead(None, 0)[1]
            err.append(np.linalg.norm(st.body_pos - want, axis=-1).mean())
            pose.append(np.linalg.norm((st.body_pos - st.body_pos[:, :1]) - (want - want[:, :1]), axis=-1).mean())
        t.close()
        body.close()
        result[name] = (fell, float(np.mean(err)), float(np.mean(pose)), float(st.body_pos[0, 0, 0] - q[0, 0]))
    clip_travel = float(want[0, 0, 0] - q[0, 0])
    assert result["targets"][0], result
    fell, err, pose, travel = result["sampling"]
    assert not fell and pose < 0.1 and travel > 0.8 * clip_travel, (result, clip_travel)
    if cost == "world":
        assert err < 0.15, result


def test_the_fit_hands_the_sampling_teacher_the_clips_the_balance_teacher_falls_on(bundled_library):
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    env = make_mujoco_env(EnvConfig(num_envs=8, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    try:
        out = balance.unbalanced_clips(env, lib, DT, balance.BalanceGains(kh=5.0))
    finally:
        env.close()
    got = {n for n, s in zip(lib.names, out) if s}
    assert got == {"walk", "jump"}, got


def test_the_clip_root_at_the_teacher_frame_is_what_the_anchor_takes(bundled_library):
    import torch

    from anyskill_cli.llc.setup import build_demo_table

    lib, k = _walk(bundled_library)
    src = teacher.Sources(build_demo_table(lib, DT), lib, 1, DT, torch.Generator().manual_seed(0), np.random.default_rng(0), (5, 6))
    src.clip[:] = k
    src.frame[:] = 30
    pos, rot = src.roots(np.arange(1))
    ref = lib.state(np.array([k]), np.array([1.0]))
    np.testing.assert_allclose(pos, ref.root_pos, atol=1e-12)
    np.testing.assert_allclose(rot, quat_to_matrix(ref.root_quat), atol=1e-12)
    _, body = src.ahead(np.arange(1), 2)
    np.testing.assert_allclose(body, lib.state(np.array([k]), np.array([33 * DT])).body_pos, atol=1e-12)


def test_centred_on_the_policy_the_label_is_the_controllers_own_targets_unless_a_plan_near_them_scores_better(bundled_library):
    """centre "policy": with no spread every plan is the controller's own offset from the clip, held,
    so the label is its own targets (in range); without them (a round the teacher drives) the search
    starts from the carried plan; with a spread, the label's plan scores no worse than its own."""
    lib, k, cfg, q, v, ahead = _walk_start(bundled_library, 2)

    clip = ahead(np.arange(2), 0)[0]
    own = clip + np.random.default_rng(1).normal(0.0, 0.1, clip.shape)
    t = mpc.SamplingTeacher(cfg, 2, mpc.SamplingGains(samples=4, horizon=3, sigma=0.0, iterations=1, centre="policy"),
                            np.random.default_rng(0))
    try:
        np.testing.assert_allclose(t.targets(np.arange(2), q, v, ahead, own=own),
                                   np.clip(own, spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        t.plans[:] = 0.05
        np.testing.assert_allclose(t.targets(np.arange(2), q, v, ahead),
                                   np.clip(clip + 0.05, spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
    finally:
        t.close()
    gains = mpc.SamplingGains(samples=8, horizon=5, sigma=0.15, iterations=2, centre="policy", cost="pose")
    t = mpc.SamplingTeacher(cfg, 2, gains, np.random.default_rng(0))
    try:
        label = t.targets(np.arange(2), q, v, ahead, own=own)
        best = t.plans.copy()  # the winning plan (offsets held: the carried copy is the same plan)
        np.testing.assert_allclose(label, np.clip(clip + best[:, 0], spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        s = gains.samples  # _rollouts scores `samples` plans per body: the same plan in each
        refs = [(np.repeat(d, s, 0), np.repeat(p, s, 0)) for d, p in (ahead(np.arange(2), h) for h in range(-1, gains.horizon + 1))]

        def score(plan):  # (2, H, 28) -> (2,)
            return t._rollouts(2, q, v, np.repeat(plan[:, None], s, 1), refs)[::s]

        mine, won = score(np.repeat((own - clip)[:, None], gains.horizon, 1)), score(best)
        assert np.all(won <= mine * (1 + 1e-6)) and np.any(won < mine * 0.99)
    finally:
        t.close()


def test_the_joint_mask_names_the_legs_and_plans_move_no_other_joint(bundled_library):
    """joints "legs": the mask is the 14 hip, knee and ankle angles ("lower": and the 3 abdomen ones);
    with a spread the carried plans and the label leave every other joint at the clip's target."""
    legs, lower = mpc.offset_mask("legs"), mpc.offset_mask("lower")
    assert legs.sum() == 14 and lower.sum() == 17 and mpc.offset_mask("all").sum() == spec.NUM_DOFS
    assert legs[spec.DOF_NAMES.index("left_knee_y")] == 1 and legs[spec.DOF_NAMES.index("abdomen_x")] == 0
    assert lower[spec.DOF_NAMES.index("abdomen_x")] == 1 and lower[spec.DOF_NAMES.index("right_elbow_y")] == 0
    with pytest.raises(ValueError, match="joints must be one of all, lower, legs"):
        mpc.offset_mask("arms")
    lib, k, cfg, q, v, ahead = _walk_start(bundled_library, 2)

    gains = mpc.SamplingGains(samples=8, horizon=5, sigma=0.15, iterations=2, cost="pose", joints="legs")
    t = mpc.SamplingTeacher(cfg, 2, gains, np.random.default_rng(0))
    try:
        label = t.targets(np.arange(2), q, v, ahead)
        clip = np.clip(ahead(np.arange(2), 0)[0], spec.DOF_LOWER, spec.DOF_UPPER)
        rest = legs == 0
        assert np.abs(t.plans[..., rest]).max() == 0.0 and np.abs(t.plans[..., ~rest]).max() > 0.01
        np.testing.assert_allclose(label[:, rest], clip[:, rest], atol=1e-12)
    finally:
        t.close()


class _FixedDraws:
    """An rng whose normal draws are the given array (the same on every call)."""

    def __init__(self, draws):
        self.draws = draws

    def standard_normal(self, shape):
        return np.broadcast_to(self.draws, shape).copy()


def test_picking_the_mean_labels_the_mean_of_the_last_rounds_best_quarter(monkeypatch, bundled_library):
    """pick "mean": with 8 plans a round (plan 0 the centre) and costs that rank plans 3 and 5 first,
    the label is the clip's targets plus the mean of those two plans' offsets, and that mean is the
    carried plan; pick "best" labels plan 3 alone."""
    lib, k, cfg, q, v, ahead = _walk_start(bundled_library, 1)

    draws = np.linspace(-1.0, 1.0, 8)[None, :, None, None] * np.ones(spec.NUM_DOFS)  # plan j's offset: draws[j] * 0.1
    cost = np.array([5.0, 4.0, 3.0, 0.5, 2.0, 1.0, 6.0, 7.0])
    clip = ahead(np.arange(1), 0)[0]
    labels = {}
    for pick in ("best", "mean"):
        gains = mpc.SamplingGains(samples=8, horizon=3, sigma=0.1, iterations=1, pick=pick)
        t = mpc.SamplingTeacher(cfg, 1, gains, _FixedDraws(draws))
        monkeypatch.setattr(t, "_rollouts", lambda *a, **kw: cost.copy())
        try:
            labels[pick] = t.targets(np.arange(1), q, v, ahead)
            np.testing.assert_allclose(t.plans[0, 0], labels[pick][0] - clip[0], atol=1e-12)
        finally:
            t.close()
    offset = draws[0, :, 0, 0] * 0.1
    np.testing.assert_allclose(labels["best"], np.clip(clip + offset[3], spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
    mean = np.clip(clip + (offset[3] + offset[5]) / 2, spec.DOF_LOWER, spec.DOF_UPPER)
    np.testing.assert_allclose(labels["mean"], mean, atol=1e-12)


def test_the_samplers_state_brings_back_its_draws_and_table(bundled_library):
    """state_dict / load_state_dict: after loading a saved state the sampler draws the plans it drew
    after saving it (same labels from the same state) and has the frame table it had."""
    lib, k, cfg, q, v, ahead = _walk_start(bundled_library, 1)

    t = mpc.SamplingTeacher(cfg, 1, mpc.SamplingGains(samples=8, horizon=5, sigma=0.15, iterations=2, cost="pose"),
                            np.random.default_rng(0), num_rows=5)
    try:
        t.table[2] = 0.3
        saved = t.state_dict()
        first = t.targets(np.arange(1), q, v, ahead)
        assert np.abs(first - ahead(np.arange(1), 0)[0]).max() > 1e-3  # a drawn plan won, not plan 0
        t.forget(np.arange(1))
        t.table[:] = 0.0
        t.load_state_dict(saved)
        assert t.table[2, 0] == 0.3 and t.table[1, 0] == 0.0
        np.testing.assert_array_equal(t.targets(np.arange(1), q, v, ahead), first)
    finally:
        t.close()


def test_with_feedback_the_controller_runs_in_every_plan_and_the_label_is_its_action_plus_the_best_offset(bundled_library):
    """centre "feedback": the policy is asked for every plan's body at every step (its env's id with it),
    the plans' offsets go on its targets; with no spread the label is the controller's own targets,
    and with a spread the winning offset's closed-loop rollout scores no worse than the controller's."""
    lib, k = _walk(bundled_library)
    cfg = EnvConfig(num_envs=2, num_threads=1)
    q, v = qpos_qvel_from_state(lib.state(np.full(2, k), np.full(2, WALK_FROM)))
    ids = np.array([3, 5])

    def ahead(env_ids, h):
        s = lib.state(np.full(len(env_ids), k), np.full(len(env_ids), WALK_FROM + (1 + h) * DT))
        return s.dof_pos, s.body_pos

    rest = lib.state(np.array([k]), np.full(1, WALK_FROM)).dof_pos[0]
    asked = []

    def policy(env_ids, st, ref_dof, ref_pos):  # hold the pose at WALK_FROM, pulling the pelvis up when it sinks
        asked.append(np.array(env_ids))
        return rest + 0.5 * (0.9 - st.body_pos[:, :1, 2]) * np.ones(spec.NUM_DOFS)

    own = policy(ids, body_state(q, v), None, None)
    asked.clear()
    gains = mpc.SamplingGains(samples=4, horizon=3, sigma=0.0, iterations=2, centre="feedback")
    t = mpc.SamplingTeacher(cfg, 6, gains, np.random.default_rng(0))
    try:
        out = t.targets(ids, q, v, ahead, own=own, policy=policy)
        np.testing.assert_allclose(out, np.clip(own, spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        assert len(asked) == gains.horizon * gains.iterations
        assert all(np.array_equal(a, np.repeat(ids, 4)) for a in asked)
    finally:
        t.close()
    gains = mpc.SamplingGains(samples=8, horizon=5, sigma=0.15, iterations=2, centre="feedback", cost="pose")
    t = mpc.SamplingTeacher(cfg, 6, gains, np.random.default_rng(0))
    try:
        label = t.targets(ids, q, v, ahead, own=own, policy=policy)
        best = t.plans[ids].copy()
        np.testing.assert_allclose(label, np.clip(own + best[:, 0], spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        s = gains.samples
        refs = [(np.repeat(d, s, 0), np.repeat(p, s, 0)) for d, p in (ahead(ids, h) for h in range(-1, gains.horizon + 1))]

        def score(plan):  # (2, H, 28) offsets on the policy -> (2,)
            return t._rollouts(2, q, v, np.repeat(plan[:, None], s, 1), refs, (policy, np.repeat(ids, s)))[::s]

        mine, won = score(np.zeros_like(best)), score(best)
        assert np.all(won <= mine * (1 + 1e-6)) and np.any(won < mine * 0.99)
    finally:
        t.close()


class _ConstantSampler:
    """A stand-in sampling teacher: the rest pose for every env it is asked about."""

    def __init__(self, n: int, centre: str = "carried"):
        self.anchor = mpc.Anchor.identity(n)
        self.gains = mpc.SamplingGains(horizon=3, centre=centre)
        self.rows: list[np.ndarray] = []
        self.asked: list[np.ndarray] = []
        self.forgotten: list[np.ndarray] = []
        self.own: list[np.ndarray | None] = []
        self.mismatch: list[float] = []

    def forget(self, ids):
        self.forgotten.append(np.array(ids))

    def targets(self, ids, qpos, qvel, ahead, rows=None, own=None, policy=None):
        self.asked.append(np.array(ids))
        self.rows.append(rows)
        self.own.append(own)
        dof, pos = ahead(ids, 0)
        if policy is not None and own is not None:  # the feedback law at the env's own state: the targets handed
            self.mismatch.append(np.abs(policy(np.array(ids), body_state(qpos, qvel), dof, pos) - own).max())
        assert dof.shape == (len(ids), spec.NUM_DOFS) and pos.shape == (len(ids), spec.NUM_BODIES, 3)
        return np.zeros((len(ids), spec.NUM_DOFS))


def test_the_fit_labels_the_sampled_clips_envs_with_the_sampling_teacher(bundled_library, monkeypatch):
    """distil with the walk given to the sampler: every label of an env on the walk is the sampler's,
    every other env's the balance teacher's; envs that start a window are anchored afresh."""
    import torch
    from test_llc_teacher import _toy_trainer

    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    walk_clip = np.array([n == "walk" for n in lib.names])
    lib.weights = np.where(walk_clip, 0.5, 0.5 / (lib.num_clips - 1))  # half the windows on the walk, whatever the library's size
    trainer, env = _toy_trainer(lib)
    fit_env = make_mujoco_env(EnvConfig(num_envs=6, num_threads=1, terminate=False, init_ref_prob=0.0,
                                        recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
    seen = {}

    def fit_actor(trainer, opt, obs_n, clips, ends, target, steps, batch, **kw):
        seen["clips"], seen["target"] = clips.clone(), target.clone()
        return [0.0], []

    monkeypatch.setattr(teacher, "fit_actor", fit_actor)
    sampled = walk_clip
    sampler = _ConstantSampler(6)
    try:
        teacher.distil(trainer, fit_env, rounds=1, steps=12, fit_steps=1, lr=1e-3, gains=balance.BalanceGains(), batch=8,
                       hold=(3, 5), sampler=sampler, sampled_clips=sampled)
    finally:
        env.close()
        fit_env.close()
    walk = seen["clips"] == list(lib.names).index("walk")
    assert walk.any() and (~walk).any()
    rest = torch.as_tensor(spec.pose_action(np.zeros((1, spec.NUM_DOFS))), dtype=torch.float32)
    assert torch.allclose(seen["target"][walk], rest.expand(int(walk.sum()), -1))
    assert not torch.isclose(seen["target"][~walk], rest).all(-1).any()
    assert len(sampler.asked) > 0 and sum(len(a) for a in sampler.asked) == int(walk.sum())
    assert len(sampler.forgotten[0]) == 6 and len(sampler.forgotten) > 1  # the round's start, then redraws
    starts, lengths = trainer.table.starts.numpy(), trainer.table.lengths.numpy()
    k = list(lib.names).index("walk")
    for rows in sampler.rows:  # each env's next frames, as rows of the demo table, inside the walk
        assert rows.shape[1] == 3 and np.all(np.diff(rows, axis=1) >= 0)
        assert rows.min() >= starts[k] and rows.max() < starts[k] + lengths[k]


@pytest.mark.parametrize("centre", ["carried", "policy", "feedback", "balance"])
def test_the_fit_hands_the_sampling_teacher_the_actors_targets_where_the_actor_acts(bundled_library, monkeypatch, centre):
    """centres "policy" and "feedback": the sampler is given the actor's mean action as PD targets in
    the rounds where the actor acts, and nothing in round 0 (the teacher drives); "balance": the
    balance teacher's targets in every round; "carried": nothing. The feedback law it may run in its
    plans gives, at an env's own state, the targets it was handed for that env."""
    from test_llc_teacher import _toy_trainer

    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    trainer, env = _toy_trainer(lib)
    fit_env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, terminate=False, init_ref_prob=0.0,
                                        recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
    monkeypatch.setattr(teacher, "fit_actor", lambda *a, **kw: ([0.0], []))
    sampler = _ConstantSampler(4, centre)

    steps = 6
    try:
        teacher.distil(trainer, fit_env, rounds=2, steps=steps, fit_steps=1, lr=1e-3, gains=balance.BalanceGains(), batch=8,
                       hold=(3, 5), sampler=sampler, sampled_clips=np.ones(lib.num_clips, dtype=bool))
    finally:
        env.close()
        fit_env.close()
    assert len(sampler.own) == 2 * steps  # every env is on a sampled clip: one call per step
    first = 0 if centre == "balance" else steps  # the first call handed targets
    assert all(o is None for o in sampler.own[:first])
    later = sampler.own[first:]
    if centre == "carried":
        assert all(o is None for o in later)
    else:
        lo, hi = spec.action_pose(-np.ones(spec.NUM_DOFS)), spec.action_pose(np.ones(spec.NUM_DOFS))
        for o, ids in zip(later, sampler.asked[first:]):
            assert o.shape == (len(ids), spec.NUM_DOFS) and np.all(o >= lo - 1e-9) and np.all(o <= hi + 1e-9)
        assert np.ptp(np.concatenate(later), axis=0).max() > 0  # states differ: so do the actor's targets
        assert max(sampler.mismatch) < (1e-9 if centre == "balance" else 1e-4)


def test_knots_interpolate_a_plans_offset_over_the_horizon(monkeypatch, bundled_library):
    """knots: weights that hit each knot at its step, sum to 1 and move linearly between knots; with 3
    knots a plan's offset goes from its first draw at step 0 to its last at the horizon's end (the
    carried plan is the best one's), and one knot holds one draw throughout."""
    w = mpc.knot_weights(5, 3)
    np.testing.assert_allclose(w.sum(1), 1.0)
    np.testing.assert_allclose(w[[0, 2, 4]], np.eye(3))
    np.testing.assert_allclose(w[1], [0.5, 0.5, 0.0])
    np.testing.assert_array_equal(mpc.knot_weights(4, 1), np.ones((4, 1)))
    with pytest.raises(ValueError, match="knots must be >= 1"):
        mpc.knot_weights(4, 0)
    lib, k, cfg, q, v, ahead = _walk_start(bundled_library, 1)

    draws = np.zeros((1, 4, 3, spec.NUM_DOFS))
    draws[0, 2] = np.array([1.0, -1.0, 2.0])[:, None]  # plan 2: offsets 0.1, -0.1, 0.2 at the knots
    cost = np.array([3.0, 2.0, 1.0, 4.0])
    t = mpc.SamplingTeacher(cfg, 1, mpc.SamplingGains(samples=4, horizon=5, sigma=0.1, iterations=1, knots=3),
                            _FixedDraws(draws))
    monkeypatch.setattr(t, "_rollouts", lambda *a, **kw: cost.copy())
    try:
        label = t.targets(np.arange(1), q, v, ahead)
        clip = ahead(np.arange(1), 0)[0]
        np.testing.assert_allclose(label, np.clip(clip + 0.1, spec.DOF_LOWER, spec.DOF_UPPER), atol=1e-12)
        # carried: the best plan shifted by a step, its last step repeated
        np.testing.assert_allclose(t.plans[0, :, 0], [0.0, -0.1, 0.05, 0.2, 0.2], atol=1e-12)
    finally:
        t.close()
