"""The balance teacher's law (llc/balance.py, humanoid/ankle.py): its feedback, that it holds clips
in physics where the PD servos alone do not, the env applying it (`feedback_kp`), and the checks of
which clips and windows it performs."""

from __future__ import annotations

import numpy as np
import pytest

from anyskill_cli.envs.observations import body_state, qpos_qvel_from_state
from anyskill_cli.errors import AnyskillError
from anyskill_cli.humanoid import ankle, spec
from anyskill_cli.llc import balance

def _standing(shift_x: float = 0.0, lift: float = 0.0, vx: float = 0.0):
    """The rest pose on the floor; every body but the feet moved `shift_x` forward (a lean)."""
    qpos = np.zeros((1, 35))
    qpos[0, 2], qpos[0, 3] = spec.SPAWN_HEIGHT - 0.0085 + lift, 1.0
    qvel = np.zeros((1, 34))
    qvel[0, 0] = vx
    st = body_state(qpos, qvel)
    feet = list(spec.FOOT_IDS)
    others = [b for b in range(spec.NUM_BODIES) if b not in feet]
    st.body_pos[0, others, 0] += shift_x
    return st


def test_ankle_feedback_pushes_the_centre_of_mass_back_over_the_soles():
    g = balance.BalanceGains(kp=6.0, kd=1.0)
    base = np.zeros((1, spec.NUM_DOFS))
    still = balance.balance_targets(base, _standing(), g)
    ahead = balance.balance_targets(base, _standing(shift_x=0.05), g)
    moving = balance.balance_targets(base, _standing(vx=0.2), g)
    p = ankle.ANKLE_PITCH
    # the rest pose's centre of mass is 4.5 cm behind the soles' middle: toes up a little
    assert (still[0, p] < 0).all()
    # 5 cm further forward (all but the feet: the centre of mass moves by that share of the mass):
    # toes down by 6 rad/m times that (pitch is positive toes down)
    share = 1.0 - spec.MASSES[list(spec.FOOT_IDS)].sum() / spec.TOTAL_MASS
    np.testing.assert_allclose(ahead[0, p] - still[0, p], 6.0 * 0.05 * share, atol=1e-6)
    np.testing.assert_allclose(moving[0, p] - still[0, p], 0.2, atol=1e-6)
    np.testing.assert_allclose(still[0, ankle.ANKLE_ROLL], 0.0, atol=1e-6)  # centred sideways
    others = [i for i in range(spec.NUM_DOFS) if i not in p + ankle.ANKLE_ROLL]
    assert (ahead[0, others] == 0).all()
    flight = balance.balance_targets(base, _standing(lift=0.2, shift_x=0.05), g)
    assert (flight == 0).all()  # no foot on the floor: nothing to push with
    far = balance.balance_targets(base, _standing(shift_x=1.0), g)
    assert (far[0, p] == spec.DOF_UPPER[p]).all()  # kept in range


def test_a_support_band_lets_the_ankle_targets_follow_a_lifting_foot_without_a_jump():
    """A foot raised 1 mm at a time from the floor: with hard contact the support centre moves to
    the other sole in one millimetre, and the ankle targets jump with it; with a 4-cm band they
    move by a small step each millimetre and end where hard contact puts them."""
    base = np.zeros((1, spec.NUM_DOFS))
    foot = spec.FOOT_IDS[1]
    lifts = np.arange(0.0, 0.1, 0.001)
    ankles = ankle.ANKLE_PITCH + ankle.ANKLE_ROLL
    paths = {}
    for band in (0.0, 0.04):
        g = balance.BalanceGains(kp=6.0, kd=1.0, band=band)
        rows = []
        for h in lifts:
            st = _standing(shift_x=0.03)
            st.body_pos[0, foot, 2] += h
            rows.append(balance.balance_targets(base, st, g)[0, ankles])
        paths[band] = np.array(rows)
    hard, soft = (np.abs(np.diff(paths[b], axis=0)).max() for b in (0.0, 0.04))
    assert hard > 0.3  # half the feet's spacing at 6 rad/m, in one millimetre
    assert soft < hard / 10  # at most twice the jump spread evenly over the band's 40 mm
    np.testing.assert_allclose(paths[0.04][[0, -1]], paths[0.0][[0, -1]], atol=1e-9)  # flat, and clear of the floor
    w = ankle.support_weights(np.array([0.0, ankle.SOLE_CONTACT_M, 0.06]), 0.04)
    np.testing.assert_allclose(w, [1.0, 0.5, 0.0])
    assert (ankle.support_weights(np.array([0.029, 0.031]), 0.0) == [1.0, 0.0]).all()


def test_the_teacher_holds_squat_frames_that_the_servos_alone_drop(bundled_library):
    """Frames of the bundled squat, held 5 s from rest: with PD targets alone some fall; with the
    ankle feedback every one stands (measured: 3 of 8 and 8 of 8 over 10 s)."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    k = list(lib.names).index("squat")
    frames = np.linspace(0, int(lib.durations[k] * 30) - 1, 8).astype(int)
    env = make_mujoco_env(EnvConfig(num_envs=8, num_threads=1, terminate=False, init_ref_prob=0.0,
                                    init_fall_prob=0.0, recovery_episode_prob=0.0), lib)
    pose = lib.state(np.full(8, k), frames / 30.0)
    qpos, qvel = qpos_qvel_from_state(pose)
    up = {}
    try:
        for name, gains in (("servos", None), ("teacher", balance.BalanceGains())):
            env.reset()
            env.set_states(np.arange(8), qpos, np.zeros_like(qvel))
            fell = np.zeros(8, bool)
            for _ in range(150):
                dof = pose.dof_pos if gains is None else balance.balance_targets(pose.dof_pos, env.body_states, gains)
                fell |= env.step(spec.pose_action(dof))[3]["fallen"]
            up[name] = int((~fell).sum())
    finally:
        env.close()
    assert up["teacher"] == 8 and up["servos"] <= 6, up


def test_an_env_with_feedback_adds_the_ankle_law_and_the_teacher_in_its_terms_moves_the_same(bundled_library):
    """`feedback_kp`/`feedback_kd`: the env adds the ankle strategy to every action's PD targets,
    so a controller's actions are the targets before it. The balance teacher's targets converted
    to such actions (`action_for`) move the body exactly as they do in a plain env, over 2 s of the
    squat; the same actions in a plain env (the law left out) go elsewhere."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    k = list(lib.names).index("squat")
    frames = np.linspace(0, int(lib.durations[k] * 30) - 1, 4).astype(int)
    gains = balance.BalanceGains(kp=6.0, kd=1.0, band=0.04)
    base = dict(num_envs=4, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0, recovery_episode_prob=0.0)
    plain = make_mujoco_env(EnvConfig(**base), lib)
    fed = make_mujoco_env(EnvConfig(**base, feedback_kp=6.0, feedback_kd=1.0, feedback_band=0.04), lib)
    unfed = make_mujoco_env(EnvConfig(**base), lib)
    qpos, qvel = qpos_qvel_from_state(lib.state(np.full(4, k), frames / 30.0))
    ids = np.arange(4)
    try:
        for env in (plain, fed, unfed):
            env.reset()
            env.set_states(ids, qpos, qvel)
        st = fed.body_states
        law = ankle.ankle_feedback(st, 6.0, 1.0, 0.04)
        assert np.abs(law[:, ankle.ANKLES]).max() > 0.05  # the law is at work in these states
        a = np.zeros((4, spec.NUM_DOFS))
        np.testing.assert_allclose(fed.targets_of(a) - plain.targets_of(a), np.clip(
            spec.action_pose(a) + law, spec.DOF_LOWER, spec.DOF_UPPER) - spec.action_pose(a), atol=1e-12)
        for t in range(60):
            ref = lib.state(np.full(4, k), (frames + t + 1) / 30.0)
            plain.step(spec.pose_action(balance.teacher_targets(ref.dof_pos, plain.body_states, ref.root_pos[:, 2], gains)))
            act = fed.action_for(balance.teacher_targets(ref.dof_pos, fed.body_states, ref.root_pos[:, 2], gains))
            fed.step(act)
            unfed.step(act)
        np.testing.assert_allclose(fed.qpos(), plain.qpos(), atol=1e-6)
        assert np.abs(unfed.qpos()[:, 7:] - plain.qpos()[:, 7:]).max() > 0.05
    finally:
        for env in (plain, fed, unfed):
            env.close()
    with pytest.raises(AnyskillError, match="feedback_band"):
        EnvConfig(feedback_band=-0.1).validate()


def test_height_feedback_straightens_the_legs_of_a_body_that_sinks_below_the_clip():
    """teacher_kh: leg pitch targets scale toward straight by 1 - kh x (pelvis below the clip's);
    a pelvis at or above the clip's keeps the clip's targets; no other joint moves."""
    dof = np.full((3, spec.NUM_DOFS), 0.8)
    out = balance.height_targets(dof, np.array([0.30, 0.40, 0.50]), np.array([0.40, 0.40, 0.40]), kh=5.0)
    legs = balance.LEG_PITCH
    assert np.allclose(out[0, legs], 0.8 * 0.5) and np.allclose(out[1:, legs], 0.8)
    others = [i for i in range(spec.NUM_DOFS) if i not in legs]
    assert np.allclose(out[:, others], 0.8) and np.allclose(balance.height_targets(dof, out[:, 0], dof[:, 0] + 1, 0.0), dof)


def test_balanced_windows_keep_the_standing_clips_and_leave_out_the_walk(bundled_library):
    """teacher_windows 'balanced': from each window's reference state the teacher (teacher_kh 5, as in
    llc_cpu.toml) performs every window of the clips that stand and none of the walk's once it is
    under way (measured: the first, standing 0.6 s and then stepping off, is kept)."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    env = make_mujoco_env(EnvConfig(num_envs=48, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    try:
        w = balance.balanced_windows(env, lib, 1 / 30, balance.BalanceGains(kh=5.0), stride=10)
    finally:
        env.close()
    by = dict(zip(lib.names, w.ok))
    n_frames = dict(zip(lib.names, lib.num_frames))
    assert len(by["idle"]) == (n_frames["idle"] - 60) // 10 + 1  # first frames 0, 10, ... inside the clip
    for name in ("idle", "raise_arms", "squat", "wave"):
        assert by[name].all(), (name, by[name])
    assert not by["walk"][1:].any(), by["walk"]


def test_the_teacher_follows_the_standing_clips_for_3_s_and_falls_on_the_walk_and_the_jump(bundled_library):
    """clip_falls (train-llc's line on what the fit can teach): of 4 starts per bundled clip, 3 s
    each, at most one of each standing clip's falls (measured: raise_arms from frame 94, near its
    end, whose last frame is then held), half or more of the jump's and of the walk's (measured: 2;
    before each start was made a new episode, an episode's timeout could stand a body up mid-check)."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    env = make_mujoco_env(EnvConfig(num_envs=24, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    try:
        falls = dict(zip(lib.names, balance.clip_falls(env, lib, 1 / 30, balance.BalanceGains(kh=5.0), 4, 90)))
    finally:
        env.close()
    assert all(falls[n] <= 1 for n in ("idle", "raise_arms", "squat", "wave")) and falls["idle"] == 0, falls
    assert falls["jump"] >= 2 and falls["walk"] >= 2, falls


def test_teacher_falls_do_not_depend_on_what_the_env_ran_before(bundled_library):
    """Each start is a new episode: after the env has run past its episode length (300 steps) the
    same starts fall the same way (its timeout once reset bodies to standing in mid-check, so the
    walk's count depended on how many clips came before it in the library)."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    walk, idle = lib.names.index("walk"), lib.names.index("idle")
    pairs = np.array([[walk, round((j + 0.5) / 4 * (int(lib.num_frames[walk]) - 1))] for j in range(4)])
    env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    gains = balance.BalanceGains(kh=5.0)
    try:
        first = balance.teacher_falls(env, lib, 1 / 30, gains, pairs, 90)
        balance.teacher_falls(env, lib, 1 / 30, gains, np.array([[idle, 0]] * 4), 160)  # the next check crosses step 300
        again = balance.teacher_falls(env, lib, 1 / 30, gains, pairs, 90)
    finally:
        env.close()
    assert first.any() and (first == again).all(), (first, again)


def test_teacher_falls_from_standing_starts_at_the_standing_pose_not_the_window(bundled_library):
    """teacher_falls(from_standing=True): one step into the squat's deepest window the pelvis is
    still at standing height (the env's own start), while from the reference state it is down."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    squat = lib.names.index("squat")
    env = make_mujoco_env(EnvConfig(num_envs=2, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    try:
        pairs = np.array([[squat, 55], [squat, 55]])
        heights = {}
        for standing in (False, True):
            assert not balance.teacher_falls(env, lib, 1 / 30, balance.BalanceGains(kh=5.0), pairs, steps=1,
                                             from_standing=standing).any()
            heights[standing] = env.body_states.body_pos[:, 0, 2].copy()
    finally:
        env.close()
    assert (heights[False] < 0.55).all() and (heights[True] > 0.8).all(), heights
